// The semi-discrete cable equations: LGL collocation in sigma = s / lambda(t) of
// (model.md §1.3, §2)
//   m r_tt = d/ds(Te(e) t) + (rho a - m) g j + f_h,            0 < s < lambda(t)  (E1)
//   r(lambda, t) = U(t)                                                           (E2)
//   Mx r_tt = Te t + (rho Vs - M) g j + CLm rho Vs dC/dt + kd |u| u   at s = 0    (E3)
// with f_h = m_a[(dC/dt - r_tt).n - (dt/dt . n) u_t] n + Cn rho sqrt(a e/pi)|u_n| u_n n
//          + Ct rho sqrt(pi a e)|u_t| u_t t,  u = C - r_t.
// State: P_j, V_j at nodes j = 0..n-1 (node n, the top, is prescribed), laid out as
//   y = [P_0x, P_0y, ..., P_{n-1}y, V_0x, V_0y, ..., V_{n-1}y (, lambda)],
// lambda being a state only when the winch gives the stretched rate (lambda_dot = l_dot/e_n).
// The RHS follows model.md §2 steps 1-7: Q = D P / lambda; V_n = dU/dt - lambda_dot Q_n;
// divergence form d/ds F = D(Te t) / lambda; explicit 2x2 added-mass solve; weak (SEM)
// sphere node [(Mx + w0 m) I + w0 m_a n n^T] A_0 = f_s + w0 f_0, w0 = lambda w_0;
// dV_j/dt = A_j + sigma_j lambda_dot / lambda (D V)_j, dP_j/dt = V_j + sigma_j lambda_dot Q_j.
//
// Templated on the scalar T of the coefficients and state (double or ceres::Jet, which
// arrives only through the parameter). A model holds scratch space: use one per thread.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "src/cable_system.h"
#include "src/collocation.h"
#include "src/constitutive.h"
#include "src/error.h"
#include "src/ode.h"

namespace cablefit {

// Per-node quantities of one evaluation, kept for outputs.
template <typename S>
struct CableWorkspace {
  std::vector<S> px, py, qx, qy, e, tx, ty, vx, vy, dvx, dvy, te, fx, fy, dfx, dfy;
  S lambda, lambda_dot;
  void Resize(int nodes) {
    for (auto* v : {&px, &py, &qx, &qy, &e, &tx, &ty, &vx, &vy, &dvx, &dvy, &te, &fx, &fy, &dfx, &dfy})
      v->assign(nodes, S(0.0));
  }
};

template <typename T>
class CableModel {
 public:
  using Scalar = T;

  // lambda0: the unstretched length at t = 0 (the schedule's displacement is added to it,
  // or it is the initial value of the lambda state).
  CableModel(const CableSystem& system, const Coefficients<T>& coefficients,
             const Collocation& collocation, double lambda0)
      : sys_(system), c_(coefficients), col_(collocation), lambda0_(lambda0),
        stretched_speed_(system.speed_reference == LengthReference::kStretched) {
    ws_.Resize(col_.num_nodes());
  }

  int num_nodes() const { return col_.num_nodes(); }
  int Size() const { return 4 * col_.n + (stretched_speed_ ? 1 : 0); }
  bool has_length_state() const { return stretched_speed_; }
  const Collocation& collocation() const { return col_; }
  const CableSystem& system() const { return sys_; }
  const Coefficients<T>& coefficients() const { return c_; }
  double lambda0() const { return lambda0_; }

  static int PositionIndex(int node, int axis) { return 2 * node + axis; }
  int VelocityIndex(int node, int axis) const { return 2 * col_.n + 2 * node + axis; }

  void Rhs(double t, const T* y, T* dydt) const { Kernel<T>(t, y, dydt, ws_); }

  // Evaluates the RHS and leaves the per-node quantities (tensions, stretches, positions
  // including the top node) in the returned workspace.
  const CableWorkspace<T>& Evaluate(double t, const T* y, T* dydt) const {
    Kernel<T>(t, y, dydt, ws_);
    return ws_;
  }

  std::vector<double> Breakpoints() const {
    std::vector<double> b = sys_.winch.Breakpoints();
    const std::vector<double> top = sys_.top.Breakpoints();
    b.insert(b.end(), top.begin(), top.end());
    std::sort(b.begin(), b.end());
    return b;
  }

  std::string DescribeComponent(int i) const {
    const int n = col_.n;
    if (i >= 4 * n) return "unstretched length lambda";
    const bool velocity = i >= 2 * n;
    const int node = (i % (2 * n)) / 2;
    const std::string axis = (i % 2 == 0) ? "x" : "y";
    const std::string where = node == 0 ? "node 0 (sphere)" : "node " + std::to_string(node);
    return where + (velocity ? " velocity " : " position ") + axis;
  }

  // Estimate of the spectral radius of the Jacobian (model.md §4.1): the fastest axial
  // mode, omega ~ 1.2 c_sigma / sigma_1 with c_sigma = sqrt(K/m) / lambda, plus the rate
  // of the Kelvin–Voigt damping on that wavenumber, c_v k^2 / m.
  double MaxFrequency(double t, const T* y) const {
    const int n = col_.n;
    const Vec2 u = sys_.top.Position(t);
    const double lambda = ValueOf(stretched_speed_ ? y[4 * n] : T(lambda0_ + sys_.winch.Displacement(t)));
    double k_max = 0.0;
    for (int i = 0; i <= n; ++i) {
      double qx = 0, qy = 0;
      for (int j = 0; j <= n; ++j) {
        const double px = j < n ? ValueOf(y[2 * j]) : u[0], py = j < n ? ValueOf(y[2 * j + 1]) : u[1];
        qx += col_.D(i, j) * px;
        qy += col_.D(i, j) * py;
      }
      // A compressed node is stiff under law P (K = EA/e^2) only if compression is allowed;
      // under zero/smooth handling it carries nothing.
      const double floor = sys_.options.compression == Compression::kAllow ? 1e-3 : 1.0;
      const double e = std::max(std::hypot(qx, qy) / lambda, floor);
      k_max = std::max(k_max, AxialStiffness(e, ValueOf(c_.EA), sys_.options.law));
    }
    const double wavenumber = 1.2 / (col_.sigma[1] * lambda);
    const double c = std::sqrt(k_max / sys_.m);
    return c * wavenumber + sys_.options.axial_damping_Ns * wavenumber * wavenumber / sys_.m;
  }

  // df/dy by forward-mode differentiation (Eigen's AutoDiffScalar, 8 directions a pass).
  void Jacobian(double t, const double* y, Eigen::MatrixXd* jacobian) const
    requires std::is_same_v<T, double>
  {
    using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 8, 1>>;
    const int size = Size();
    jacobian->resize(size, size);
    CableWorkspace<Ad> ws;
    ws.Resize(num_nodes());
    std::vector<Ad> ya(size), fa(size);
    for (int start = 0; start < size; start += 8) {
      for (int i = 0; i < size; ++i) {
        ya[i] = Ad(y[i]);
        ya[i].derivatives().setZero();
        if (i >= start && i < start + 8) ya[i].derivatives()[i - start] = 1.0;
      }
      Kernel<Ad>(t, ya.data(), fa.data(), ws);
      for (int i = 0; i < size; ++i)
        for (int k = 0; k < 8 && start + k < size; ++k) (*jacobian)(i, start + k) = fa[i].derivatives()[k];
    }
  }

  // The discrete energy of model.md §3.3 (fixed lambda and top, no current), double only.
  double Energy(double t, const double* y) const
    requires std::is_same_v<T, double>
  {
    std::vector<double> f(Size());
    Kernel<double>(t, y, f.data(), ws_);
    const int n = col_.n;
    const double lambda = ws_.lambda, ma = c_.Cm * sys_.rho * sys_.a;
    const double mx = sys_.mass + c_.CLm * sys_.rho * sys_.volume;
    double sum = 0;
    for (int j = 0; j <= n; ++j) {
      const double nx = ws_.ty[j], ny = -ws_.tx[j];
      const double vn = ws_.vx[j] * nx + ws_.vy[j] * ny;
      const double kinetic = 0.5 * sys_.m * (ws_.vx[j] * ws_.vx[j] + ws_.vy[j] * ws_.vy[j]) + 0.5 * ma * vn * vn;
      const double strain = StrainEnergy(ws_.e[j], c_.EA, sys_.options.law);
      sum += col_.weight[j] * (kinetic + strain + sys_.CableWetWeight() * ws_.py[j]);
    }
    return lambda * sum + 0.5 * mx * (ws_.vx[0] * ws_.vx[0] + ws_.vy[0] * ws_.vy[0]) +
           sys_.SphereWetWeight() * ws_.py[0];
  }

 private:
  template <typename S>
  void Kernel(double t, const S* y, S* dydt, CableWorkspace<S>& w) const {
    using std::abs;
    using std::sqrt;
    const int n = col_.n, nodes = n + 1;
    const double* d = col_.d.data();
    const ModelOptions& opt = sys_.options;
    const double rho = sys_.rho, a = sys_.a, m = sys_.m;
    const Vec2 top = sys_.top.Position(t), top_velocity = sys_.top.Velocity(t);
    const double cx = sys_.current[0], cy = sys_.current[1];

    // 1. Positions, lambda, Q = D P / lambda, stretch and unit tangent.
    for (int j = 0; j < n; ++j) {
      w.px[j] = y[2 * j];
      w.py[j] = y[2 * j + 1];
    }
    w.px[n] = S(top[0]);
    w.py[n] = S(top[1]);
    w.lambda = stretched_speed_ ? y[4 * n] : S(lambda0_ + sys_.winch.Displacement(t));
    if (!(ValueOf(w.lambda) > 0.02 * lambda0_)) ThrowCableUsedUp(t, ValueOf(w.lambda));
    const S inv_lambda = 1.0 / w.lambda;
    for (int i = 0; i < nodes; ++i) {
      S qx(0.0), qy(0.0);
      const double* row = d + i * nodes;
      for (int j = 0; j < nodes; ++j) {
        qx += row[j] * w.px[j];
        qy += row[j] * w.py[j];
      }
      w.qx[i] = qx * inv_lambda;
      w.qy[i] = qy * inv_lambda;
      S e = sqrt(w.qx[i] * w.qx[i] + w.qy[i] * w.qy[i]);
      if (ValueOf(e) < 1e-8) e = S(1e-8);
      // No cable stretches a hundredfold: such a node means the integration has lost
      // stability (law P keeps Te < EA, so a blow-up stays bounded and would go unseen).
      if (!(ValueOf(e) < kMaxStretch)) ThrowUnphysicalStretch(t, i, ValueOf(e));
      w.e[i] = e;
      w.tx[i] = w.qx[i] / e;
      w.ty[i] = w.qy[i] / e;
    }
    // 2. Pay-out rate and the velocity of the material at the top.
    const double speed = sys_.winch.Speed(t);
    w.lambda_dot = stretched_speed_ ? S(speed / w.e[n]) : S(speed);
    for (int j = 0; j < n; ++j) {
      w.vx[j] = y[2 * n + 2 * j];
      w.vy[j] = y[2 * n + 2 * j + 1];
    }
    w.vx[n] = top_velocity[0] - w.lambda_dot * w.qx[n];
    w.vy[n] = top_velocity[1] - w.lambda_dot * w.qy[n];
    // 3. D V, tension (with Kelvin–Voigt damping on de/dt = t . D V / lambda), F = Te t.
    for (int i = 0; i < nodes; ++i) {
      S dvx(0.0), dvy(0.0);
      const double* row = d + i * nodes;
      for (int j = 0; j < nodes; ++j) {
        dvx += row[j] * w.vx[j];
        dvy += row[j] * w.vy[j];
      }
      w.dvx[i] = dvx;
      w.dvy[i] = dvy;
      S eps = LawStrain<S>(w.e[i], opt.law);
      if (opt.axial_damping_Ns > 0)  // Kelvin–Voigt: c_v de/dt, de/dt = t . D V / lambda
        eps += (opt.axial_damping_Ns / c_.EA) * (w.tx[i] * dvx + w.ty[i] * dvy) * inv_lambda;
      const S te = c_.EA * CompressionHandled<S>(eps, opt.compression, sys_.smooth_delta);
      w.te[i] = te;
      w.fx[i] = te * w.tx[i];
      w.fy[i] = te * w.ty[i];
    }
    for (int i = 0; i < n; ++i) {  // d/ds F at the free nodes
      S sx(0.0), sy(0.0);
      const double* row = d + i * nodes;
      for (int j = 0; j < nodes; ++j) {
        sx += row[j] * w.fx[j];
        sy += row[j] * w.fy[j];
      }
      w.dfx[i] = sx * inv_lambda;
      w.dfy[i] = sy * inv_lambda;
    }
    // 4-6. Forces and accelerations at the free nodes.
    const T ma = c_.Cm * (rho * a);
    const double buoyancy = (rho * a - m) * sys_.g;
    const double normal_drag_scale = rho * std::sqrt(a / std::numbers::pi);
    const double tangential_drag_scale = rho * std::sqrt(std::numbers::pi * a);
    for (int j = 0; j < n; ++j) {
      const S& tx = w.tx[j];
      const S& ty = w.ty[j];
      const S nx = ty, ny = -tx;
      const S ux = cx - w.vx[j], uy = cy - w.vy[j];
      const S un = ux * nx + uy * ny, ut = ux * tx + uy * ty;
      const S sqrt_e = sqrt(w.e[j]);
      S normal = (c_.Cn * normal_drag_scale) * sqrt_e * abs(un) * un;
      if (opt.rotation_term) {
        const S tdot_n = (nx * w.dvx[j] + ny * w.dvy[j]) * inv_lambda / w.e[j];
        normal -= ma * tdot_n * ut;
      }
      const S tangential = (c_.Ct * tangential_drag_scale) * sqrt_e * abs(ut) * ut;
      const S fx = w.dfx[j] + normal * nx + tangential * tx;
      const S fy = w.dfy[j] + buoyancy + normal * ny + tangential * ty;
      S ax, ay;
      if (j > 0) {
        const S ft = fx * tx + fy * ty, fn = fx * nx + fy * ny;
        const S at = ft / m, an = fn / (m + ma);
        ax = at * tx + an * nx;
        ay = at * ty + an * ny;
      } else {
        SphereAcceleration(w, fx, fy, nx, ny, ma, &ax, &ay);
      }
      // 7. Moving-coordinate transport terms.
      const S transport = col_.sigma[j] * w.lambda_dot;
      dydt[2 * j] = w.vx[j] + transport * w.qx[j];
      dydt[2 * j + 1] = w.vy[j] + transport * w.qy[j];
      dydt[2 * n + 2 * j] = ax + transport * inv_lambda * w.dvx[j];
      dydt[2 * n + 2 * j + 1] = ay + transport * inv_lambda * w.dvy[j];
    }
    if (stretched_speed_) dydt[4 * n] = w.lambda_dot;
  }

  static constexpr double kMaxStretch = 100.0;

  [[noreturn]] void ThrowUnphysicalStretch(double t, int node, double e) const {
    throw NumericalError("integration diverged at t = " + std::to_string(t) + " s: node " + std::to_string(node) +
                         " is stretched to e = " + std::to_string(e) +
                         " (unphysical: the scheme has lost stability; reduce numerics.step_s or safety)");
  }
  [[noreturn]] void ThrowCableUsedUp(double t, double lambda) const {
    throw NumericalError("at t = " + std::to_string(t) + " s the winch has reeled in all but " +
                         std::to_string(lambda) + " m of the " + std::to_string(lambda0_) +
                         " m of cable (less than 2% left): shorten numerics.duration_s or the schedule");
  }

  // Sphere node: weak form (E3) + w0 (E1), or the paper's strong form (E3) alone.
  template <typename S>
  void SphereAcceleration(const CableWorkspace<S>& w, const S& f0x, const S& f0y, const S& nx,
                          const S& ny, const T& ma, S* ax, S* ay) const {
    using std::sqrt;
    const double rho = sys_.rho, vs = sys_.volume, mass = sys_.mass;
    const T mx = mass + c_.CLm * (rho * vs);
    const T kd = 0.5 * c_.CD * rho * std::numbers::pi * sys_.radius * sys_.radius;
    const S ux = sys_.current[0] - w.vx[0], uy = sys_.current[1] - w.vy[0];
    const S uu = ux * ux + uy * uy;
    // |u| has an infinite derivative at u = 0 while |u| u does not: branch on the value.
    const S speed = ValueOf(uu) > 0.0 ? S(sqrt(uu)) : S(0.0);
    S fsx = w.fx[0] + kd * speed * ux;
    S fsy = w.fy[0] + (rho * vs - mass) * sys_.g + kd * speed * uy;
    if (sys_.options.sphere_node == SphereNode::kStrong) {
      *ax = fsx / mx;
      *ay = fsy / mx;
      return;
    }
    const S omega0 = w.lambda * col_.weight[0];
    const S alpha = mx + omega0 * sys_.m, beta = omega0 * ma;
    const S rx = fsx + omega0 * f0x, ry = fsy + omega0 * f0y;
    const S rn = (rx * nx + ry * ny) * (beta / (alpha + beta));
    *ax = (rx - rn * nx) / alpha;
    *ay = (ry - rn * ny) / alpha;
  }

  CableSystem sys_;
  Coefficients<T> c_;
  Collocation col_;
  double lambda0_;
  bool stretched_speed_;
  mutable CableWorkspace<T> ws_;
};

}  // namespace cablefit
