// The definitions of CableModel's members (src/cable_model.h, which states the equations).
// Included by src/cable_model.cc, which compiles CableModel<double> once, and by the files
// that instantiate the model on another scalar (the fit's ceres::Jet passes).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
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
  frequency_x_.resize(mesh_.num_nodes());
  frequency_y_.resize(mesh_.num_nodes());
  // Per node: its element and local point (the first element that holds it), and at an
  // interface the two elements' shares of the lumped weight.
  const int p = mesh_.degree, points = p + 1;
  // The element products keep a row's results on the stack (ForEachElementRow);
  // MakeSpectralMesh already holds p < kMaxNodes, a mesh built by hand must too.
  if (points > kMaxNodes)
    throw InputError("a spectral element of degree " + std::to_string(p) + ": at most " +
                     std::to_string(kMaxNodes - 1) + " (numerics.degree)");
  d_columns_.assign(mesh_.elements, std::vector<double>(points * points));
  for (int e = 0; e < mesh_.elements; ++e)
    for (int l = 0; l < points; ++l)
      for (int m = 0; m < points; ++m) d_columns_[e][m * points + l] = mesh_.d[e][l * points + m];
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
  std::vector<double>& px = frequency_x_;
  std::vector<double>& py = frequency_y_;
  for (int j = 0; j < mesh_.n; ++j) {
    const Vec2 position = NodePositionValue(j, y);
    px[j] = position[0];
    py[j] = position[1];
  }
  px[mesh_.n] = u[0];
  py[mesh_.n] = u[1];
  for (int el = 0; el < mesh_.elements && (stretch_dependent || bed); ++el) {
    const int base = mesh_.Node(el, 0);
    ForEachElementRow(el, px.data() + base, py.data() + base, 0, points, [&](int i, double qx, double qy) {
      const int j = mesh_.Node(el, i);
      const bool near_floor = bed && j != mesh_.n && layout_.HasState(j) && py[j] <= contact_above;
      if (!stretch_dependent && !near_floor) return;
      const double q2 = qx * qx + qy * qy;
      q2_min = std::min(q2_min, q2);
      if (!near_floor) return;
      const double q = std::sqrt(q2);
      if (j == 0 || !(q > 1e-8)) {  // the sphere, or no tangent: m alone bounds it
        inverse_mass_y = std::max(inverse_mass_y, 1.0 / sys_.m);
        return;
      }
      const double tx = qx / q, ty = qy / q;
      const double s_m = sys_.thinning == Thinning::kPoisson ? 1.0 : q / lambda;
      const double rise = lambda * mesh_.weight[j] * (q / lambda) * ty;
      const double phi = SubmergedFraction(sys_, py[j], std::sqrt(sys_.d0 * sys_.d0 + rise * rise));
      inverse_mass_y = std::max(inverse_mass_y, ty * ty / sys_.m + tx * tx / (sys_.m + ma * s_m * phi));
    });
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

namespace internal {
// Rows l0 <= l < l0 + W of D x and D y into dx[0..W) and dy[0..W), D given column by
// column (columns[m points + l] = D_lm): each sum in a register, over m in ascending
// order. W even: the rows in pairs of GCC/Clang vector type, so that a column's pair is
// one load, one multiply and one add per axis (left to itself, GCC vectorised the loop
// over m instead, with shuffles).
template <int W>
inline void ColumnBlockTimes(const double* columns, int points, int l0, const double* x, const double* y, double* dx,
                             double* dy) {
  using Pair = double __attribute__((vector_size(16)));
  static_assert(W % 2 == 0);
  constexpr int kPairs = W / 2;
  Pair ax[kPairs] = {}, ay[kPairs] = {};
  for (int m = 0; m < points; ++m) {
    const double* column = columns + m * points + l0;
    const Pair xm = {x[m], x[m]}, ym = {y[m], y[m]};
    for (int i = 0; i < kPairs; ++i) {
      Pair c;
      std::memcpy(&c, column + 2 * i, sizeof c);
      ax[i] += c * xm;
      ay[i] += c * ym;
    }
  }
  for (int i = 0; i < kPairs; ++i) {
    std::memcpy(dx + 2 * i, &ax[i], sizeof ax[i]);
    std::memcpy(dy + 2 * i, &ay[i], sizeof ay[i]);
  }
}

// Rows l_begin <= l < l_end of D x and D y into dx[l] and dy[l], in blocks of up to twelve
// rows: six pairs per axis, twelve of SSE2's sixteen registers, so that the loop over m
// and the broadcasts of x[m], y[m] are paid once per block. A row's own dot product is a
// chain of dependent additions and, as GCC compiles it, a multiply-add costs four
// instructions; here a pair of rows costs three per column and axis.
inline void ColumnTimes(const double* columns, int points, int l_begin, int l_end, const double* x, const double* y,
                        double* dx, double* dy) {
  int l = l_begin;
  for (; l + 12 <= l_end; l += 12) ColumnBlockTimes<12>(columns, points, l, x, y, dx + l, dy + l);
  switch ((l_end - l) / 2) {
    case 5: ColumnBlockTimes<10>(columns, points, l, x, y, dx + l, dy + l); break;
    case 4: ColumnBlockTimes<8>(columns, points, l, x, y, dx + l, dy + l); break;
    case 3: ColumnBlockTimes<6>(columns, points, l, x, y, dx + l, dy + l); break;
    case 2: ColumnBlockTimes<4>(columns, points, l, x, y, dx + l, dy + l); break;
    case 1: ColumnBlockTimes<2>(columns, points, l, x, y, dx + l, dy + l); break;
    default: break;
  }
  l += 2 * ((l_end - l) / 2);
  if (l < l_end) {  // the last odd row
    double a = 0.0, b = 0.0;
    for (int m = 0; m < points; ++m) {
      a += columns[m * points + l] * x[m];
      b += columns[m * points + l] * y[m];
    }
    dx[l] = a;
    dy[l] = b;
  }
}
}  // namespace internal

template <typename T>
template <typename S, class Sink>
void CableModel<T>::ForEachElementRow(int el, const S* x, const S* y, int l_begin, int l_end, Sink&& sink) const {
  const int points = mesh_.points_per_element();
  if constexpr (std::is_same_v<S, double>) {
    // Blocks of rows, column by column (internal::ColumnTimes), then the consumer row by
    // row: interleaved, the loop body grows past the registers and the products lose what
    // the blocks gain.
    double dx[kMaxNodes], dy[kMaxNodes];
    internal::ColumnTimes(d_columns_[el].data(), points, l_begin, l_end, x, y, dx, dy);
    for (int l = l_begin; l < l_end; ++l) sink(l, dx[l], dy[l]);
  } else {
    // A Jet (or AutoDiff scalar) accumulates along a row, in registers, and goes straight
    // to its consumer: a column sweep would load and store every accumulator per column.
    const double* d = mesh_.d[el].data();
    for (int l = l_begin; l < l_end; ++l) {
      const double* row = d + l * points;
      S a(0.0), b(0.0);
      for (int m = 0; m < points; ++m) {
        a += row[m] * x[m];
        b += row[m] * y[m];
      }
      sink(l, a, b);
    }
  }
}

template <typename T>
Vec2 CableModel<T>::NodePositionValue(int j, const T* y) const {
  if (!layout_.HasState(j)) return sys_.anchor;
  return {ValueOf(y[layout_.Position(j, 0)]), ValueOf(y[layout_.Position(j, 1)])};
}

template <typename T>
template <typename S>
void CableModel<T>::Tangent(double t, int node, const S& qx, const S& qy, S* e, S* inverse_e, S* tx, S* ty) const {
  using std::sqrt;
  S stretch = sqrt(qx * qx + qy * qy);
  if (ValueOf(stretch) < kMinStretch) stretch = S(kMinStretch);
  // No cable stretches a hundredfold: such a node means the integration has lost
  // stability (law P keeps Te < EA, so a blow-up stays bounded and would go unseen).
  if (!(ValueOf(stretch) < kMaxStretch)) ThrowUnphysicalStretch(t, node, ValueOf(stretch));
  const S inverse = 1.0 / stretch;  // a local: through the pointer it is reloaded after each store
  *e = stretch;
  *inverse_e = inverse;
  *tx = qx * inverse;
  *ty = qy * inverse;
}

template <typename T>
void CableModel<T>::ElementTangents(double t, int el, const double* px, const double* py, double inv_lambda,
                                    double* qx, double* qy, double* e, double* inverse_e, double* tx,
                                    double* ty) const {
  using Array = Eigen::Map<Eigen::ArrayXd>;
  const int points = mesh_.points_per_element();
  double dx[kMaxNodes], dy[kMaxNodes];
  internal::ColumnTimes(d_columns_[el].data(), points, 0, points, px, py, dx, dy);
  Array q_x(qx, points), q_y(qy, points), stretch(e, points);
  q_x = Eigen::Map<const Eigen::ArrayXd>(dx, points) * inv_lambda;
  q_y = Eigen::Map<const Eigen::ArrayXd>(dy, points) * inv_lambda;
  stretch = (q_x * q_x + q_y * q_y).sqrt();
  for (int l = 0; l < points; ++l) {  // Tangent's floor and check
    if (e[l] < kMinStretch) e[l] = kMinStretch;
    if (!(e[l] < kMaxStretch)) ThrowUnphysicalStretch(t, mesh_.Node(el, l), e[l]);
  }
  Array inverse(inverse_e, points);
  inverse = stretch.inverse();
  Array(tx, points) = q_x * inverse;
  Array(ty, points) = q_y * inverse;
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
  S* linv_e = single ? w.inv_e.data() : w.linv_e.data();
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
    const int base = el * p;
    if constexpr (std::is_same_v<S, double>) {
      const int k = el * points;
      ElementTangents(t, el, &w.px[base], &w.py[base], inv_lambda, lqx + k, lqy + k, le + k, linv_e + k, ltx + k,
                      lty + k);
    } else {
      ForEachElementRow(el, &w.px[base], &w.py[base], 0, points, [&](int l, const S& qx, const S& qy) {
        const int k = el * points + l;
        lqx[k] = qx * inv_lambda;
        lqy[k] = qy * inv_lambda;
        Tangent(t, base + l, lqx[k], lqy[k], &le[k], &linv_e[k], &ltx[k], &lty[k]);
      });
    }
  }
  for (int j = 0; j <= n && !single; ++j) {
    if (local_[j].k_left < 0) {
      const int k = local_[j].k;
      w.qx[j] = lqx[k];
      w.qy[j] = lqy[k];
      w.e[j] = le[k];
      w.inv_e[j] = linv_e[k];
      w.tx[j] = ltx[k];
      w.ty[j] = lty[k];
    } else {  // interface: the tangent of the weight-averaged derivative
      w.qx[j] = Gather(lqx, j);
      w.qy[j] = Gather(lqy, j);
      Tangent(t, j, w.qx[j], w.qy[j], &w.e[j], &w.inv_e[j], &w.tx[j], &w.ty[j]);
    }
  }
  // 2. Pay-out rate and the velocity of the material at the ends.
  const double speed = sys_.winch.Speed(t);
  w.lambda_dot = stretched_speed_ ? S(speed * w.inv_e[n]) : S(speed);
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
    const int base = el * p;
    ForEachElementRow(el, &w.vx[base], &w.vy[base], 0, points, [&](int l, const S& dvx, const S& dvy) {
      const int k = el * points + l;
      ldvx[k] = dvx;
      ldvy[k] = dvy;
      S eps = LawStrain<S>(le[k], linv_e[k], opt.law);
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
    });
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
  // Element el's row l is node j = el p + l; the rows of the nodes with an equation (not
  // the top's, nor an anchor's). An interface node's left row comes first (the elements in
  // order) and waits in dfx until its right one.
  for (int el = 0; el < elements; ++el) {
    const int base = el * p;
    const auto flux_derivative = [&](int l, const S& sx, const S& sy) {
      const int j = base + l;
      const NodeLocal& nl = local_[j];
      if (nl.k_left < 0) {
        w.dfx[j] = sx * inv_lambda;
        w.dfy[j] = sy * inv_lambda;
      } else if (l == p) {
        w.dfx[j] = sx;
        w.dfy[j] = sy;
      } else {
        const double inv_w = 1.0 / mesh_.weight[j];
        w.dfx[j] = (nl.share_left * w.dfx[j] + nl.share_right * sx + (lfx[nl.k] - lfx[nl.k_left]) * inv_w) * inv_lambda;
        w.dfy[j] = (nl.share_left * w.dfy[j] + nl.share_right * sy + (lfy[nl.k] - lfy[nl.k_left]) * inv_w) * inv_lambda;
      }
    };
    ForEachElementRow(el, lfx + el * points, lfy + el * points, el == 0 ? first : 0, el == elements - 1 ? p : points,
                      flux_derivative);
  }
  // 4-6. Forces and accelerations at the nodes with state: the divergence plus the list
  //      of distributed loads, then the node's inertia (or the sphere's).
  const T ma = c_.Cm * (sys_.rho * sys_.a_added_mass);
  const bool thinning = sys_.thinning == Thinning::kPoisson;
  // Wholly submerged, thinning and no floor: s_d = sqrt(e), s_m = phi = 1, no contact:
  // today's arithmetic exactly.
  const bool plain = thinning && !sys_.has_surface && !sys_.seabed.present;
  const S ma_s(ma);
  // Reciprocals once, not a division per plain node: the divider is the kernel's
  // bottleneck. (Every division in the kernel is a product with a reciprocal, as a Jet
  // divides, so that a Jet's value part is the double RHS bit for bit.)
  const double inverse_m = 1.0 / m;
  const S inverse_plain_normal_mass = plain ? S(1.0 / (m + ma_s)) : S(0.0);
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
      node.tangent_rate_normal = node.normal.dot(SpatialVector<S>(w.dvx[j], w.dvy[j])) * inv_lambda * w.inv_e[j];
      node.flow = current - node.velocity;
      node.flow_normal = node.flow.dot(node.normal);
      node.flow_tangential = node.flow.dot(node.tangent);
      SpatialVector<S> force(w.dfx[j], w.dfy[j]);
      loads.template Add<kPlain>(node, &force);
      // The added mass per unstretched length here: m_a s_m phi (m_a itself when wholly
      // submerged and thinning; the factors are exact 1s then).
      const auto accelerate = [&](const S& node_ma, const S& inverse_normal_mass) -> SpatialVector<S> {
        if (j > 0)  // m along the tangent, m + m_a along the normal
          return (force.dot(node.tangent) * inverse_m) * node.tangent +
                 (force.dot(node.normal) * inverse_normal_mass) * node.normal;
        const SphereEnd<T> sphere_end(sys_, c_);
        return sphere_end.Acceleration(SpatialVector<S>(w.fx[0], w.fy[0]), force, node, S(w.lambda * mesh_.weight[0]),
                                       node_ma);
      };
      SpatialVector<S> acceleration;
      if constexpr (kPlain) {
        acceleration = accelerate(ma_s, inverse_plain_normal_mass);
      } else {
        const S node_ma = ma_s * node.added_mass_factor;
        acceleration = accelerate(node_ma, S(1.0 / (m + node_ma)));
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
