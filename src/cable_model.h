// The semi-discrete cable equations: LGL collocation in sigma = s / lambda(t) of
// (model.md §1.3, §2)
//   m r_tt = d/ds(Te(e) t) + (rho a - m) g j + f_h,            0 < s < lambda(t)  (E1)
//   r(lambda, t) = U(t)                                                           (E2)
//   Mx r_tt = Te t + (rho Vs - M) g j + CLm rho Vs dC/dt + kd |u| u   at s = 0    (E3)
// with f_h = m_a[(dC/dt - r_tt).n - (dt/dt . n) u_t] n + Cn rho sqrt(a e/pi)|u_n| u_n n
//          + Ct rho sqrt(pi a e)|u_t| u_t t,  u = C - r_t.
// Discretised by GLL spectral elements in sigma (src/spectral_mesh.h: K elements of
// degree p, C0, lumped mass; K = 1 is the single-element collocation of model.md §3).
// State (src/state_layout.h): P_j, V_j at the nodes that carry state, all but the top
// (node n, prescribed) and, when the s = 0 end is an anchor, node 0 (fixed, at rest);
// lambda is a state only when the winch gives the stretched rate (lambda_dot = l_dot/e_n).
// The RHS follows model.md §2 steps 1-7 per element: Q = D_e P / lambda; V_n = dU/dt -
// lambda_dot Q_n; divergence form d/ds F = D_e(Te t) / lambda inside an element and, at an
// interface node i between elements l and r, the assembled weak form
//   W_i d/ds F = [J_l w_p (D_l F^l)_p + J_r w_0 (D_r F^r)_0 + F^r_0 - F^l_p] / lambda
// (one-sided fluxes; the loads there use the tangent of the weight-averaged Q); the
// distributed loads f_h and the weight as a list of terms (src/distributed_loads.h); the
// node inertia m along t and m + m_a along n; the ends as objects (src/end_conditions.h:
// the prescribed top, an anchor, or the weak (SEM) sphere node
// [(Mx + w0 m) I + w0 m_a n n^T] A_0 = f_s + w0 f_0, w0 = lambda W_0);
// dV_j/dt = A_j + sigma_j lambda_dot / lambda (D V)_j, dP_j/dt = V_j + sigma_j lambda_dot Q_j.
// Per-node physics is written on fixed-size spatial vectors (src/spatial_vector.h); the
// spatial operators D_e act on one array per axis (the workspace), as a matrix product.
//
// Templated on the scalar T of the coefficients and state (double or ceres::Jet, which
// arrives only through the parameter). A model holds scratch space: use one per thread.
// The member definitions are in src/cable_model_impl.h: CableModel<double> is compiled
// once (src/cable_model.cc) and every other file links to it; a file that needs another
// scalar (the fit's Jets) includes the definitions itself.
#pragma once

#include <Eigen/Core>
#include <string>
#include <type_traits>
#include <vector>

#include "src/cable_system.h"
#include "src/ode.h"
#include "src/spectral_mesh.h"
#include "src/state_layout.h"

namespace cablefit {

// Per-node quantities of one evaluation, kept for outputs. Nodal vectors run over the
// global nodes j = 0..n; at an interface node Q, D V, Te and F are the weight-averaged
// one-sided values of its two elements (mooring.md §1), and e, 1/e and t those of the
// averaged Q; dfx, dfy are the assembled divergence. The element-local vectors (index
// e (p + 1) + l) hold the one-sided values themselves.
template <typename S>
struct CableWorkspace {
  std::vector<S> px, py, qx, qy, e, tx, ty, vx, vy, dvx, dvy, te, fx, fy, dfx, dfy, inv_e;
  std::vector<S> lqx, lqy, le, ltx, lty, ldvx, ldvy, lte, lfx, lfy, linv_e;
  S lambda, lambda_dot;
  void Resize(int nodes, int local) {
    for (auto* v : {&px, &py, &qx, &qy, &e, &tx, &ty, &vx, &vy, &dvx, &dvy, &te, &fx, &fy, &dfx, &dfy, &inv_e})
      v->assign(nodes, S(0.0));
    for (auto* v : {&lqx, &lqy, &le, &ltx, &lty, &ldvx, &ldvy, &lte, &lfx, &lfy, &linv_e}) v->assign(local, S(0.0));
  }
};

template <typename T>
class CableModel {
 public:
  using Scalar = T;

  // lambda0: the unstretched length at t = 0 (the schedule's displacement is added to it,
  // or it is the initial value of the lambda state).
  CableModel(const CableSystem& system, const Coefficients<T>& coefficients, const SpectralMesh& mesh,
             double lambda0);

  int num_nodes() const { return mesh_.num_nodes(); }
  int Size() const { return layout_.size(); }
  bool has_length_state() const { return stretched_speed_; }
  const SpectralMesh& mesh() const { return mesh_; }
  const StateLayout& layout() const { return layout_; }
  const CableSystem& system() const { return sys_; }
  const Coefficients<T>& coefficients() const { return c_; }
  double lambda0() const { return lambda0_; }

  void Rhs(double t, const T* y, T* dydt) const;

  // Evaluates the RHS and leaves the per-node quantities (tensions, stretches, positions
  // including the prescribed and anchored nodes) in the returned workspace.
  const CableWorkspace<T>& Evaluate(double t, const T* y, T* dydt) const;

  // The times where the winch or the top motion has a kink or a jump, sorted.
  std::vector<double> Breakpoints() const;

  // "node 3 velocity y": names state component i for messages.
  std::string DescribeComponent(int i) const;

  // Estimate of the spectral radius of the Jacobian (model.md §4.1): the fastest axial
  // mode, omega ~ c kappa / lambda with c = sqrt(K/m) at the stiffest node, plus the rate
  // of the Kelvin–Voigt damping on that wavenumber, c_v k^2 / m. kappa: on one element
  // ending on a sphere, model.md's 1.2 / sigma_1 (within 0.1% of the Jacobian's spectral
  // radius on the bundled cases, and the step every earlier result was computed with);
  // otherwise the mesh's held-ends wavenumber (src/spectral_mesh.h), which an anchor
  // makes exact and interfaces need (twice 1.2 / (J sigma_1)).
  double MaxFrequency(double t, const T* y) const;

  // df/dy by forward-mode differentiation (Eigen's AutoDiffScalar, 8 directions a pass).
  void Jacobian(double t, const double* y, Eigen::MatrixXd* jacobian) const
    requires std::is_same_v<T, double>;

  // The discrete energy of model.md §3.3 (fixed lambda and top, no current), double only:
  // kinetic and gravity energy on the lumped nodal weights, strain energy by each element's
  // quadrature of its own (one-sided) stretch, and the seabed contact's spring energy
  // (mooring.md §7 f). Conserved (no drag, undamped contact) for a wholly submerged line
  // with the thinning cross-section: with a water surface or a constant diameter the added
  // mass varies along a path and this is not the conserved quantity.
  double Energy(double t, const double* y) const
    requires std::is_same_v<T, double>;

 private:
  struct NodeLocal {
    int element = 0, point = 0, k = 0;  // the (first) element holding the node, its local point, e (p+1) + l
    int k_left = -1;                    // interface only: the left element's last point
    double share_left = 0.0, share_right = 0.0;  // J w / W of the left and right element
  };

  template <typename S>
  S Gather(const S* local, int j) const;
  // sink(l, (D_el x)_l, (D_el y)_l) for the rows l_begin <= l < l_end of element el, in
  // order; each entry summed over the columns in ascending order (so a Jet's value part
  // is rounded as the double's).
  template <typename S, class Sink>
  void ForEachElementRow(int el, const S* x, const S* y, int l_begin, int l_end, Sink&& sink) const;
  Vec2 NodePositionValue(int j, const T* y) const;
  template <typename S>
  void Tangent(double t, int node, const S& qx, const S& qy, S* e, S* inverse_e, S* tx, S* ty) const;
  // Step 1 of the double kernel on element el: Q = D P / lambda, the stretch e = |Q|, 1/e
  // and the unit tangent at its points, as array operations (pairs of SSE2 lanes: the
  // square root and the division are the kernel's slowest instructions). The same
  // operations as Tangent, point by point, so the same bits as a Jet's value part.
  void ElementTangents(double t, int el, const double* px, const double* py, double inv_lambda, double* qx,
                       double* qy, double* e, double* inverse_e, double* tx, double* ty) const;
  template <typename S>
  void Kernel(double t, const S* y, S* dydt, CableWorkspace<S>& w) const;
  [[noreturn]] void ThrowUnphysicalStretch(double t, int node, double e) const;
  [[noreturn]] void ThrowCableUsedUp(double t, double lambda) const;

  static constexpr double kMaxStretch = 100.0;
  // The stretch's floor: a node with no tangent (|Q| ~ 0) keeps a finite 1/e (Tangent and
  // ElementTangents, which must floor alike).
  static constexpr double kMinStretch = 1e-8;

  CableSystem sys_;
  Coefficients<T> c_;
  SpectralMesh mesh_;
  double lambda0_;
  bool stretched_speed_;
  StateLayout layout_;
  std::vector<NodeLocal> local_;
  std::vector<std::vector<double>> d_columns_;  // D_e column-major: [m (p+1) + l] = (D_e)_lm
  mutable CableWorkspace<T> ws_;
  mutable std::vector<double> frequency_x_, frequency_y_;  // MaxFrequency's node positions
};

// Compiled once, in src/cable_model.cc.
extern template class CableModel<double>;

}  // namespace cablefit
