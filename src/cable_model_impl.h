// The definitions of CableModel's members (src/cable_model.h, which states the equations).
// Included by src/cable_model.cc, which compiles CableModel<double> once, and by the files
// that instantiate the model on another scalar (the fit's ceres::Jet passes).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "src/cable_model.h"
#include "src/constitutive.h"
#include "src/distributed_loads.h"
#include "src/end_conditions.h"
#include "src/error.h"

namespace cablefit {

template <typename T>
CableModel<T>::CableModel(const CableSystem& system, const Coefficients<T>& coefficients, const SpectralMesh& mesh,
                          double lambda0)
    : sys_(system), c_(coefficients), mesh_(mesh), lambda0_(lambda0),
      stretched_speed_(system.speed_reference == LengthReference::kStretched),
      layout_(mesh.n, system.end0 == EndKind::kSphere, stretched_speed_) {
  ws_.Resize(mesh_.num_nodes(), mesh_.elements * mesh_.points_per_element());
  frequency_positions_.resize(mesh_.num_nodes());
  // Per node: its element and local point (the first element that holds it), and at an
  // interface the two elements' shares of the lumped weight.
  const int p = mesh_.degree, points = p + 1;
  local_.resize(mesh_.num_nodes());
  for (int j = 0; j <= mesh_.n; ++j) {
    const int e = std::min(j / p, mesh_.elements - 1);
    NodeLocal& nl = local_[j];
    nl.element = e;
    nl.point = j - e * p;
    nl.k = e * points + nl.point;
    if (mesh_.IsInterface(j)) {
      nl.k_left = (e - 1) * points + p;
      nl.share_left = mesh_.element_length[e - 1] * mesh_.reference.weight[p] / mesh_.weight[j];
      nl.share_right = mesh_.element_length[e] * mesh_.reference.weight[0] / mesh_.weight[j];
    }
  }
}

template <typename T>
void CableModel<T>::Rhs(double t, const T* y, T* dydt) const {
  Kernel<T>(t, y, dydt, ws_);
}

template <typename T>
const CableWorkspace<T>& CableModel<T>::Evaluate(double t, const T* y, T* dydt) const {
  Kernel<T>(t, y, dydt, ws_);
  return ws_;
}

template <typename T>
std::vector<double> CableModel<T>::Breakpoints() const {
  std::vector<double> b = sys_.winch.Breakpoints();
  const std::vector<double> top = sys_.top.Breakpoints();
  b.insert(b.end(), top.begin(), top.end());
  std::sort(b.begin(), b.end());
  return b;
}

template <typename T>
std::string CableModel<T>::DescribeComponent(int i) const {
  return layout_.Describe(i, EndName(sys_.end0));
}

// The angle to the floor below which a node in contact does not shorten the explicit
// schemes' step (MaxFrequency). At 15 deg the estimate keeps RK4 stable on Lindahl's chain
// for contact nodes up to ~45 deg (with the 0.8 safety factor).
inline constexpr double kContactAngle = 15.0 * std::numbers::pi / 180.0;

template <typename T>
double CableModel<T>::MaxFrequency(double t, const T* y) const {
  const int points = mesh_.points_per_element();
  const Vec2 u = sys_.top.Position(t);
  const double lambda =
      ValueOf(stretched_speed_ ? y[layout_.Length()] : T(lambda0_ + sys_.winch.Displacement(t)));
  // A compressed node is stiff under law P (K = EA/e^2) only if compression is allowed;
  // under zero/smooth handling it carries nothing.
  const double floor = sys_.options.compression == Compression::kAllow ? 1e-3 : 1.0;
  // The floor's spring-damper acts along j on a node whose inertia along j is m_y,
  // 1/m_y = t_y^2/m + t_x^2/(m + m_a s_m phi) (m along the tangent, m + m_a s_m phi along
  // the normal, as in the kernel's step 6). It is taken as the larger of a node's at
  // kContactAngle to the floor and those of the nodes on the floor or within
  // kContactBand_m of it (a node falling at 1 m/s crosses that in ~40 steps). A line
  // lying on its floor has flatter nodes there (Lindahl's stay within 5.4 deg), so the
  // step is then the same at every state: a step that moved with the state would make the
  // discrete model, and with it a central-difference fit's cost, jump between
  // neighbouring coefficients. Only a steeper node shortens it. With m alone (a vertical
  // node) the contact root was 13 500 rad/s on Lindahl's chain, at 15 deg 9 300 (flat:
  // 8 300): its RK4 step 1.64e-4 s became 2.33e-4 s.
  constexpr double kContactBand_m = 0.01;
  const bool bed = sys_.seabed.present;
  const double contact_above = sys_.seabed.y + sys_.seabed.smoothing + kContactBand_m;
  const double ma = ValueOf(c_.Cm) * sys_.rho * sys_.a_added_mass;
  const double steep = std::sin(kContactAngle), flat = std::cos(kContactAngle);
  double inverse_mass_y = bed ? steep * steep / sys_.m + flat * flat / (sys_.m + ma) : 0.0;
  // Law L's stiffness is EA at every stretch: then only the floor's nodes need q. Law P's,
  // EA/e^2, is largest at the smallest stretch: the loop keeps the smallest |D P|^2 and
  // takes one root after it.
  const bool stretch_dependent = sys_.options.law == ConstitutiveLaw::kPaper;
  double k_max = stretch_dependent ? 0.0 : AxialStiffness(1.0, ValueOf(c_.EA), sys_.options.law);
  double q2_min = std::numeric_limits<double>::infinity();
  // The node positions once (the prescribed top, an anchor, the state's), not once per
  // entry of D: this estimate, made every step, was a tenth of the nylon reel-in's
  // integration time.
  std::vector<Vec2>& pos = frequency_positions_;
  for (int j = 0; j < mesh_.n; ++j) pos[j] = NodePositionValue(j, y);
  pos[mesh_.n] = u;
  for (int el = 0; el < mesh_.elements; ++el) {
    const double* d = mesh_.d[el].data();
    const Vec2* element_pos = pos.data() + mesh_.Node(el, 0);
    for (int i = 0; i < points; ++i) {
      const int node = mesh_.Node(el, i);
      const bool near_floor = bed && node != mesh_.n && layout_.HasState(node) && pos[node][1] <= contact_above;
      if (!stretch_dependent && !near_floor) continue;
      double qx = 0, qy = 0;
      for (int m = 0; m < points; ++m) {
        qx += d[i * points + m] * element_pos[m][0];
        qy += d[i * points + m] * element_pos[m][1];
      }
      const double q2 = qx * qx + qy * qy;
      q2_min = std::min(q2_min, q2);
      if (!near_floor) continue;
      const double q = std::sqrt(q2);
      const int j = node;
      if (j == 0 || !(q > 1e-8)) {  // the sphere, or no tangent: m alone bounds it
        inverse_mass_y = std::max(inverse_mass_y, 1.0 / sys_.m);
        continue;
      }
      const double tx = qx / q, ty = qy / q;
      const double s_m = sys_.thinning == Thinning::kPoisson ? 1.0 : q / lambda;
      const double rise = lambda * mesh_.weight[j] * (q / lambda) * ty;
      const double phi = SubmergedFraction(sys_, pos[j][1], std::sqrt(sys_.d0 * sys_.d0 + rise * rise));
      inverse_mass_y = std::max(inverse_mass_y, ty * ty / sys_.m + tx * tx / (sys_.m + ma * s_m * phi));
    }
  }
  if (stretch_dependent && q2_min < std::numeric_limits<double>::infinity())
    k_max = AxialStiffness(std::max(std::sqrt(q2_min) / lambda, floor), ValueOf(c_.EA), sys_.options.law);
  const bool calibrated = mesh_.elements == 1 && sys_.end0 == EndKind::kSphere;
  const double wavenumber = calibrated ? 1.2 / (mesh_.reference.sigma[1] * lambda) : mesh_.held_ends_wavenumber / lambda;
  const double c = std::sqrt(k_max / sys_.m);
  const double axial = c * wavenumber + sys_.options.axial_damping_Ns * wavenumber * wavenumber / sys_.m;
  if (!bed) return axial;
  // The fastest root of m_y s^2 + c s + k = 0 (mooring.md §4), added in quadrature to the
  // axial one.
  const double my = 1.0 / inverse_mass_y;
  const double kb = sys_.seabed.stiffness, cb = sys_.seabed.damping, disc = cb * cb - 4.0 * my * kb;
  const double contact = disc > 0.0 ? (cb + std::sqrt(disc)) / (2.0 * my) : std::sqrt(kb / my);
  return std::hypot(axial, contact);
}

template <typename T>
void CableModel<T>::Jacobian(double t, const double* y, Eigen::MatrixXd* jacobian) const
  requires std::is_same_v<T, double>
{
  using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 8, 1>>;
  const int size = Size();
  jacobian->resize(size, size);
  CableWorkspace<Ad> ws;
  ws.Resize(num_nodes(), mesh_.elements * mesh_.points_per_element());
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

template <typename T>
double CableModel<T>::Energy(double t, const double* y) const
  requires std::is_same_v<T, double>
{
  std::vector<double> f(Size());
  Kernel<double>(t, y, f.data(), ws_);
  const int n = mesh_.n, points = mesh_.points_per_element();
  const double lambda = ws_.lambda, ma = c_.Cm * sys_.rho * sys_.a_added_mass;
  const SeabedContact<double> bed{sys_.seabed, c_.friction};
  const double mx = sys_.mass + c_.CLm * sys_.rho * sys_.volume;
  double sum = 0;
  for (int j = 0; j <= n; ++j) {
    const double nx = ws_.ty[j], ny = -ws_.tx[j];
    const double vn = ws_.vx[j] * nx + ws_.vy[j] * ny;
    const double kinetic = 0.5 * sys_.m * (ws_.vx[j] * ws_.vx[j] + ws_.vy[j] * ws_.vy[j]) + 0.5 * ma * vn * vn;
    sum += mesh_.weight[j] * (kinetic + sys_.CableWetWeight() * ws_.py[j] + bed.Energy(ws_.py[j]));
  }
  for (int el = 0; el < mesh_.elements; ++el)
    for (int l = 0; l < points; ++l)
      sum += mesh_.element_length[el] * mesh_.reference.weight[l] *
             StrainEnergy((mesh_.elements == 1 ? ws_.e : ws_.le)[el * points + l], c_.EA, sys_.options.law);
  double energy = lambda * sum;
  if (sys_.end0 == EndKind::kSphere)
    energy += 0.5 * mx * (ws_.vx[0] * ws_.vx[0] + ws_.vy[0] * ws_.vy[0]) + sys_.SphereWetWeight() * ws_.py[0];
  return energy;
}

template <typename T>
template <typename S>
S CableModel<T>::Gather(const S* local, int j) const {
  const NodeLocal& nl = local_[j];
  if (nl.k_left < 0) return local[nl.k];
  return nl.share_left * local[nl.k_left] + nl.share_right * local[nl.k];
}

template <typename T>
template <typename S>
void CableModel<T>::RowTimes(const double* row, const S* x, const S* y, int count, S* sx, S* sy) {
  S a(0.0), b(0.0);
  for (int k = 0; k < count; ++k) {
    a += row[k] * x[k];
    b += row[k] * y[k];
  }
  *sx = a;
  *sy = b;
}

template <typename T>
Vec2 CableModel<T>::NodePositionValue(int j, const T* y) const {
  if (!layout_.HasState(j)) return sys_.anchor;
  return {ValueOf(y[layout_.Position(j, 0)]), ValueOf(y[layout_.Position(j, 1)])};
}

template <typename T>
template <typename S>
void CableModel<T>::Tangent(double t, int node, const S& qx, const S& qy, S* e, S* tx, S* ty) const {
  using std::sqrt;
  S stretch = sqrt(qx * qx + qy * qy);
  if (ValueOf(stretch) < 1e-8) stretch = S(1e-8);
  // No cable stretches a hundredfold: such a node means the integration has lost
  // stability (law P keeps Te < EA, so a blow-up stays bounded and would go unseen).
  if (!(ValueOf(stretch) < kMaxStretch)) ThrowUnphysicalStretch(t, node, ValueOf(stretch));
  *e = stretch;
  *tx = qx / stretch;
  *ty = qy / stretch;
}

// flatten: everything the kernel calls is inlined into it (the load terms, the end
// objects, Eigen's 2-vector operations and every ceres::Jet operator), which GCC's inliner
// otherwise stops doing in a function this large; without it the Jet6 RHS is 2.4x slower
// (rhs_bench, N = 16: 11.3 us against 2.9 us with it; double unchanged).
template <typename T>
template <typename S>
[[gnu::flatten]] void CableModel<T>::Kernel(double t, const S* y, S* dydt, CableWorkspace<S>& w) const {
  using std::sqrt;
  const int n = mesh_.n, p = mesh_.degree, points = p + 1, elements = mesh_.elements;
  const ModelOptions& opt = sys_.options;
  const double m = sys_.m;
  const PrescribedEnd top_end(sys_.top);
  const AnchorEnd anchor_end{sys_.anchor};
  const int first = layout_.first_free_node();
  const bool sphere = sys_.end0 == EndKind::kSphere;
  // One element: its local values are the nodal ones, so they are written there directly
  // (no gathering: the single-element kernel costs what it always did).
  const bool single = elements == 1;
  S* lqx = single ? w.qx.data() : w.lqx.data();
  S* lqy = single ? w.qy.data() : w.lqy.data();
  S* le = single ? w.e.data() : w.le.data();
  S* ltx = single ? w.tx.data() : w.ltx.data();
  S* lty = single ? w.ty.data() : w.lty.data();
  S* ldvx = single ? w.dvx.data() : w.ldvx.data();
  S* ldvy = single ? w.dvy.data() : w.ldvy.data();
  S* lte = single ? w.te.data() : w.lte.data();
  S* lfx = single ? w.fx.data() : w.lfx.data();
  S* lfy = single ? w.fy.data() : w.lfy.data();

  // 1. Positions, lambda; per element Q = D_e P / lambda, stretch and unit tangent.
  for (int j = first; j < n; ++j) {
    const int i = layout_.Position(j, 0);
    w.px[j] = y[i];
    w.py[j] = y[i + 1];
  }
  if (!sphere) {
    const SpatialVector<S> anchor = anchor_end.Position<S>();
    w.px[0] = anchor[0];
    w.py[0] = anchor[1];
  }
  const SpatialVector<S> top = top_end.Position<S>(t);
  w.px[n] = top[0];
  w.py[n] = top[1];
  w.lambda = stretched_speed_ ? y[layout_.Length()] : S(lambda0_ + sys_.winch.Displacement(t));
  if (!(ValueOf(w.lambda) > 0.02 * lambda0_)) ThrowCableUsedUp(t, ValueOf(w.lambda));
  const S inv_lambda = 1.0 / w.lambda;
  for (int el = 0; el < elements; ++el) {
    const double* d = mesh_.d[el].data();
    const int base = el * p;
    for (int l = 0; l < points; ++l) {
      const double* row = d + l * points;
      const int k = el * points + l;
      S qx, qy;
      RowTimes(row, &w.px[base], &w.py[base], points, &qx, &qy);
      lqx[k] = qx * inv_lambda;
      lqy[k] = qy * inv_lambda;
      Tangent(t, base + l, lqx[k], lqy[k], &le[k], &ltx[k], &lty[k]);
    }
  }
  for (int j = 0; j <= n && !single; ++j) {
    if (local_[j].k_left < 0) {
      const int k = local_[j].k;
      w.qx[j] = lqx[k];
      w.qy[j] = lqy[k];
      w.e[j] = le[k];
      w.tx[j] = ltx[k];
      w.ty[j] = lty[k];
    } else {  // interface: the tangent of the weight-averaged derivative
      w.qx[j] = Gather(lqx, j);
      w.qy[j] = Gather(lqy, j);
      Tangent(t, j, w.qx[j], w.qy[j], &w.e[j], &w.tx[j], &w.ty[j]);
    }
  }
  // 2. Pay-out rate and the velocity of the material at the ends.
  const double speed = sys_.winch.Speed(t);
  w.lambda_dot = stretched_speed_ ? S(speed / w.e[n]) : S(speed);
  for (int j = first; j < n; ++j) {
    const int i = layout_.Velocity(j, 0);
    w.vx[j] = y[i];
    w.vy[j] = y[i + 1];
  }
  if (!sphere) {  // the anchor holds the material at s = 0 (sigma_0 = 0: no transport)
    w.vx[0] = S(0.0);
    w.vy[0] = S(0.0);
  }
  const SpatialVector<S> top_material =
      top_end.MaterialVelocity(t, S(w.lambda_dot), SpatialVector<S>(w.qx[n], w.qy[n]));
  w.vx[n] = top_material[0];
  w.vy[n] = top_material[1];
  // 3. Per element D V, tension (with Kelvin–Voigt damping on de/dt = t . D V / lambda),
  //    F = Te t; their nodal values.
  for (int el = 0; el < elements; ++el) {
    const double* d = mesh_.d[el].data();
    const int base = el * p;
    for (int l = 0; l < points; ++l) {
      const double* row = d + l * points;
      S dvx, dvy;
      RowTimes(row, &w.vx[base], &w.vy[base], points, &dvx, &dvy);
      const int k = el * points + l;
      ldvx[k] = dvx;
      ldvy[k] = dvy;
      S eps = LawStrain<S>(le[k], opt.law);
      const bool damped = opt.axial_damping_Ns > 0;
      const bool damped_when_slack = damped && opt.axial_damping_when_slack;
      // Kelvin–Voigt: c_v de/dt, de/dt = t . D V / lambda; before compression handling
      // (a slack segment is undamped) unless the case asks for it also when slack.
      if (damped && !damped_when_slack)
        eps += (opt.axial_damping_Ns / c_.EA) * (ltx[k] * dvx + lty[k] * dvy) * inv_lambda;
      S te = c_.EA * CompressionHandled<S>(eps, opt.compression, sys_.smooth_delta);
      if (damped_when_slack) te += opt.axial_damping_Ns * (ltx[k] * dvx + lty[k] * dvy) * inv_lambda;
      lte[k] = te;
      lfx[k] = te * ltx[k];
      lfy[k] = te * lty[k];
    }
  }
  for (int j = 0; j <= n && !single; ++j) {
    w.dvx[j] = Gather(ldvx, j);
    w.dvy[j] = Gather(ldvy, j);
    w.te[j] = Gather(lte, j);
    w.fx[j] = Gather(lfx, j);
    w.fy[j] = Gather(lfy, j);
  }
  // d/ds F at the nodes with an equation: the strong derivative inside an element; at an
  // interface the assembled weak divergence, the weight-averaged one-sided derivatives
  // plus the jump of the flux over the lumped weight.
  for (int j = first; j < n; ++j) {
    const NodeLocal& nl = local_[j];
    // Row l of D_el times the element's local flux values.
    const auto derivative = [&](int el, int l, S* sx, S* sy) {
      RowTimes(mesh_.d[el].data() + l * points, lfx + el * points, lfy + el * points, points, sx, sy);
    };
    if (nl.k_left < 0) {
      S sx, sy;
      derivative(nl.element, nl.point, &sx, &sy);
      w.dfx[j] = sx * inv_lambda;
      w.dfy[j] = sy * inv_lambda;
    } else {
      const double inv_w = 1.0 / mesh_.weight[j];
      S lx, ly, rx, ry;
      derivative(nl.element - 1, p, &lx, &ly);
      derivative(nl.element, 0, &rx, &ry);
      w.dfx[j] = (nl.share_left * lx + nl.share_right * rx + (lfx[nl.k] - lfx[nl.k_left]) * inv_w) * inv_lambda;
      w.dfy[j] = (nl.share_left * ly + nl.share_right * ry + (lfy[nl.k] - lfy[nl.k_left]) * inv_w) * inv_lambda;
    }
  }
  // 4-6. Forces and accelerations at the nodes with state: the divergence plus the list
  //      of distributed loads, then the node's inertia (or the sphere's).
  const T ma = c_.Cm * (sys_.rho * sys_.a_added_mass);
  const bool thinning = sys_.thinning == Thinning::kPoisson;
  // Wholly submerged, thinning and no floor: s_d = sqrt(e), s_m = phi = 1, no contact:
  // today's arithmetic exactly.
  const bool plain = thinning && !sys_.has_surface && !sys_.seabed.present;
  const S ma_s(ma);
  const DistributedLoads<T> loads(sys_, c_);
  const SpatialVector<S> current = ToSpatial<S>(sys_.current);
  // The node loop is compiled twice: for plain nodes (every case before the mooring line)
  // the mooring terms' branches and factors fold away, so that their kernel costs what it
  // did before those terms existed (callgrind: 4-8% more instructions otherwise).
  const auto node_loop = [&]<bool kPlain>() {
    for (int j = first; j < n; ++j) {
      NodeKinematics<S> node;
      node.position = SpatialVector<S>(w.px[j], w.py[j]);
      node.velocity = SpatialVector<S>(w.vx[j], w.vy[j]);
      node.tangent = SpatialVector<S>(w.tx[j], w.ty[j]);
      node.normal = SpatialVector<S>(w.ty[j], -w.tx[j]);
      node.stretch = w.e[j];
      node.sqrt_stretch = sqrt(w.e[j]);
      node.plain = kPlain;
      if constexpr (!kPlain) {
        if (sys_.has_surface) {
          const S rise = (w.lambda * mesh_.weight[j]) * w.e[j] * w.ty[j];  // the share's height
          node.submerged = SubmergedFraction(sys_, node.position[1], S(sqrt(sys_.d0 * sys_.d0 + rise * rise)));
        } else {
          node.submerged = S(1.0);
        }
        node.drag_factor = (thinning ? node.sqrt_stretch : node.stretch) * node.submerged;
        node.added_mass_factor = thinning ? node.submerged : S(node.stretch * node.submerged);
      }
      node.tangent_rate_normal = node.normal.dot(SpatialVector<S>(w.dvx[j], w.dvy[j])) * inv_lambda / w.e[j];
      node.flow = current - node.velocity;
      node.flow_normal = node.flow.dot(node.normal);
      node.flow_tangential = node.flow.dot(node.tangent);
      SpatialVector<S> force(w.dfx[j], w.dfy[j]);
      loads.template Add<kPlain>(node, &force);
      // The added mass per unstretched length here: m_a s_m phi (m_a itself when wholly
      // submerged and thinning; the factors are exact 1s then).
      const auto accelerate = [&](const S& node_ma) -> SpatialVector<S> {
        if (j > 0)  // m along the tangent, m + m_a along the normal
          return (force.dot(node.tangent) / m) * node.tangent + (force.dot(node.normal) / (m + node_ma)) * node.normal;
        const SphereEnd<T> sphere_end(sys_, c_);
        return sphere_end.Acceleration(SpatialVector<S>(w.fx[0], w.fy[0]), force, node, S(w.lambda * mesh_.weight[0]),
                                       node_ma);
      };
      SpatialVector<S> acceleration;
      if constexpr (kPlain) {
        acceleration = accelerate(ma_s);
      } else {
        acceleration = accelerate(ma_s * node.added_mass_factor);
      }
      // 7. Moving-coordinate transport terms.
      const S transport = mesh_.sigma[j] * w.lambda_dot;
      const int ip = layout_.Position(j, 0), iv = layout_.Velocity(j, 0);
      dydt[ip] = w.vx[j] + transport * w.qx[j];
      dydt[ip + 1] = w.vy[j] + transport * w.qy[j];
      dydt[iv] = acceleration[0] + transport * inv_lambda * w.dvx[j];
      dydt[iv + 1] = acceleration[1] + transport * inv_lambda * w.dvy[j];
    }
  };
  if (plain) {
    node_loop.template operator()<true>();
  } else {
    node_loop.template operator()<false>();
  }
  if (stretched_speed_) dydt[layout_.Length()] = w.lambda_dot;
}

template <typename T>
void CableModel<T>::ThrowUnphysicalStretch(double t, int node, double e) const {
  throw NumericalError("integration diverged at t = " + FormatNumber(t) + " s: node " + std::to_string(node) +
                       " is stretched to e = " + FormatNumber(e) +
                       " (unphysical: the scheme has lost stability; reduce numerics.step_s or safety)");
}
template <typename T>
void CableModel<T>::ThrowCableUsedUp(double t, double lambda) const {
  throw NumericalError("at t = " + FormatNumber(t) + " s the winch has reeled in all but " +
                       FormatNumber(lambda) + " m of the " + FormatNumber(lambda0_) +
                       " m of cable (less than 2% left): shorten numerics.duration_s or the schedule");
}

}  // namespace cablefit
