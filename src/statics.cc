// Newton solver for the static cable (see statics.h).
#include "src/statics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "src/error.h"

namespace cablefit {
namespace {

// Accelerations of the free coordinates at rest.
Eigen::VectorXd Residual(const CableModel<double>& model, double t, const VectorX<double>& y,
                         const std::vector<int>& free, VectorX<double>* f) {
  model.Rhs(t, y.data(), f->data());
  const int offset = model.layout().velocity_offset();
  Eigen::VectorXd r(free.size());
  for (size_t i = 0; i < free.size(); ++i) r[i] = (*f)[offset + free[i]];
  return r;
}

}  // namespace

std::vector<int> FreeCoordinates(const StateLayout& layout, StaticConstraint constraint) {
  std::vector<int> free;
  for (int j = layout.first_free_node(); j <= layout.last_free_node(); ++j)
    for (int axis = 0; axis < 2; ++axis) {
      // The constraints hold the sphere, node 0 (an anchored node 0 has no state at all).
      if (j == 0 && constraint == StaticConstraint::kPinned) continue;
      if (j == 0 && axis == 0 && constraint == StaticConstraint::kHeldX) continue;
      free.push_back(layout.Position(j, axis));
    }
  return free;
}

VectorX<double> StraightLineState(const CableModel<double>& model, double t, Vec2 direction,
                                  double stretch) {
  const SpectralMesh& mesh = model.mesh();
  const StateLayout& layout = model.layout();
  VectorX<double> y = VectorX<double>::Zero(model.Size());
  const Vec2 top = model.system().top.Position(t);
  const double lambda = model.lambda0() + (model.has_length_state() ? 0.0 : model.system().winch.Displacement(t));
  for (int j = layout.first_free_node(); j <= layout.last_free_node(); ++j) {
    const double along = (1.0 - mesh.sigma[j]) * lambda * stretch;
    y[layout.Position(j, 0)] = top[0] + along * direction[0];
    y[layout.Position(j, 1)] = top[1] + along * direction[1];
  }
  if (model.has_length_state()) y[layout.Length()] = lambda;
  return y;
}

namespace {

// The inextensible catenary y = c +- a cosh((x - x0)/a) through p1 and p2 with arc length
// `length`: a from sqrt(L^2 - v^2) = 2 a sinh(h / (2a)) (h, v the chord's components),
// x0 = (x1 + x2)/2 - a artanh(v / L) (for the sign of the sag). Returns false where it does
// not apply (a near-vertical chord, or a chord longer than the line).
bool CatenaryThrough(Vec2 p1, Vec2 p2, double length, bool sags_down, std::vector<Vec2>* points,
                     const std::vector<double>& fractions) {
  const double h = p2[0] - p1[0];
  const double sign = sags_down ? 1.0 : -1.0;
  const double v = sign * (p2[1] - p1[1]);  // in the frame where the curve sags down
  if (std::fabs(h) < 1e-3 * length || length * length <= h * h + v * v) return false;
  const double target = std::sqrt(length * length - v * v), half = std::fabs(h) / 2;
  // g(a) = 2 a sinh(half/a) decreases from infinity to 2 half: bisection on log a.
  double lo = std::log(half * 1e-6), hi = std::log(half * 1e6);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi), a = std::exp(mid);
    const double g = half / a > 700 ? INFINITY : 2 * a * std::sinh(half / a);
    (g > target ? lo : hi) = mid;
  }
  const double a = std::exp(0.5 * (lo + hi));
  const double dir = h > 0 ? 1.0 : -1.0;  // walk from p1 to p2 along x
  // Work in u = dir (x - x1): the curve y' = c + a cosh((u - u0)/a) from u = 0 to |h|.
  const double u0 = half - a * std::atanh(v / length);
  const double s1 = std::sinh((0.0 - u0) / a);
  points->clear();
  for (double f : fractions) {
    const double s = f * length;
    const double u = u0 + a * std::asinh(s / a + s1);
    const double yy = a * std::cosh((u - u0) / a) - a * std::cosh((0.0 - u0) / a);
    points->push_back({p1[0] + dir * u, p1[1] + sign * yy});
  }
  return true;
}

}  // namespace

VectorX<double> SaggedLineState(const CableModel<double>& model, double t, Vec2 sphere, double stretch) {
  const SpectralMesh& mesh = model.mesh();
  const StateLayout& layout = model.layout();
  const Vec2 top = model.system().top.Position(t);
  const bool sags_down = model.system().CableWetWeight() >= 0;
  // Over-stretched (twice the guessed strain): a taut guess keeps Newton away from the
  // singular Jacobian of a slack cable, and the tension only has to relax.
  const double strain = std::max(stretch - 1.0, 1e-4);
  const double length = model.lambda0() * (1.0 + 2.0 * strain);
  std::vector<Vec2> points;
  VectorX<double> y = VectorX<double>::Zero(model.Size());
  if (!CatenaryThrough(sphere, top, length, sags_down, &points, mesh.sigma)) {
    // Near-vertical chord or a line shorter than the chord: the straight line (taut).
    points.clear();
    for (double f : mesh.sigma) points.push_back({sphere[0] + f * (top[0] - sphere[0]), sphere[1] + f * (top[1] - sphere[1])});
  }
  points[0] = sphere;
  for (int j = layout.first_free_node(); j <= layout.last_free_node(); ++j) {
    y[layout.Position(j, 0)] = points[j][0];
    y[layout.Position(j, 1)] = points[j][1];
  }
  if (model.has_length_state()) y[layout.Length()] = model.lambda0();
  return y;
}

bool GroundedLineState(const CableModel<double>& model, double t, Vec2 anchor, double floor_y, VectorX<double>* y) {
  const SpectralMesh& mesh = model.mesh();
  const StateLayout& layout = model.layout();
  const Vec2 top = model.system().top.Position(t);
  const double length = model.lambda0(), span = top[0] - anchor[0], height = top[1] - floor_y;
  if (!(height > 0) || std::fabs(span) < 1e-3 * length || !(model.system().CableWetWeight() > 0)) return false;
  const double reach = std::fabs(span);
  // The suspended length and span of a catenary with parameter a whose vertex is on the
  // floor: l_s = sqrt(h^2 + 2 h a), x_s = a asinh(l_s / a); the rest lies on the floor.
  auto suspended = [&](double a) { return std::sqrt(height * height + 2.0 * height * a); };
  auto gap = [&](double a) {  // the reach of the line minus the span: increases with a
    const double ls = suspended(a);
    return length - ls + a * std::asinh(ls / a) - reach;
  };
  const double a_max = (length * length - height * height) / (2.0 * height);  // all suspended
  if (!(a_max > 0) || gap(a_max) < 0 || gap(1e-9 * length) > 0) return false;
  double lo = 1e-9 * length, hi = a_max;
  for (int it = 0; it < 200; ++it) {
    const double mid = std::sqrt(lo * hi);
    (gap(mid) > 0 ? hi : lo) = mid;
  }
  const double a = std::sqrt(lo * hi), grounded = length - suspended(a), dir = span > 0 ? 1.0 : -1.0;
  *y = VectorX<double>::Zero(model.Size());
  for (int j = layout.first_free_node(); j <= layout.last_free_node(); ++j) {
    const double s = mesh.sigma[j] * length;
    Vec2 p = {anchor[0] + dir * s, floor_y};
    if (s > grounded) {
      const double r = s - grounded;
      p = {anchor[0] + dir * (grounded + a * std::asinh(r / a)), floor_y + std::sqrt(a * a + r * r) - a};
    }
    (*y)[layout.Position(j, 0)] = p[0];
    (*y)[layout.Position(j, 1)] = p[1];
  }
  if (model.has_length_state()) (*y)[layout.Length()] = model.lambda0();
  return true;
}

StaticSolution SolveStatics(const CableModel<double>& model, double t, const VectorX<double>& guess,
                            StaticConstraint constraint) {
  const std::vector<int> free = FreeCoordinates(model.layout(), constraint);
  const int offset = model.layout().velocity_offset();
  VectorX<double> y = guess;
  y.segment(offset, offset).setZero();
  VectorX<double> f(model.Size());
  Eigen::MatrixXd jacobian;
  Eigen::MatrixXd block(free.size(), free.size());
  const double length_scale = model.lambda0();

  Eigen::VectorXd r = Residual(model, t, y, free, &f);
  StaticSolution solution;
  // Converged when a full Newton step no longer moves any node by more than 1e-11 lambda:
  // at quadratic convergence that is the round-off floor, which for accelerations (forces
  // over a small m, through D's O(N^2) entries) can be far above 1e-13 m/s^2.
  bool converged = false;
  const int kMaxIterations = 200;
  for (int iter = 1; iter <= kMaxIterations && !converged; ++iter) {
    model.Jacobian(t, y.data(), &jacobian);
    for (size_t i = 0; i < free.size(); ++i)
      for (size_t k = 0; k < free.size(); ++k) block(i, k) = jacobian(offset + free[i], free[k]);
    // Partial pivoting is blocked and fast (a 257-node mooring line's block is 512 x 512:
    // full pivoting took three quarters of its statics); full pivoting only where the
    // block is (nearly) singular and partial pivoting returns no finite step.
    Eigen::VectorXd step = block.partialPivLu().solve(-r);
    if (!step.allFinite()) step = block.fullPivLu().solve(-r);
    solution.iterations = iter;
    if (!step.allFinite()) break;
    if (step.lpNorm<Eigen::Infinity>() < 1e-11 * length_scale) {
      converged = true;
      break;
    }
    // Backtracking on the residual norm keeps Newton from leaping to a folded shape.
    double alpha = 1.0;
    const double r0 = r.norm();
    VectorX<double> trial = y;
    Eigen::VectorXd r_trial;
    bool accepted = false;
    for (int k = 0; k < 30 && !accepted; ++k) {
      trial = y;
      for (size_t i = 0; i < free.size(); ++i) trial[free[i]] += alpha * step[i];
      try {
        r_trial = Residual(model, t, trial, free, &f);
        accepted = std::isfinite(r_trial.norm()) && r_trial.norm() < (1.0 - 1e-4 * alpha) * r0;
      } catch (const NumericalError&) {  // a trial shape the model refuses (a node stretched 100x)
        accepted = false;
      }
      if (!accepted) alpha *= 0.5;
    }
    if (!accepted) break;
    y = trial;
    r = r_trial;
  }
  solution.residual = r.lpNorm<Eigen::Infinity>();
  if (!converged) {
    std::ostringstream msg;
    msg << "static solver did not converge: max node acceleration " << solution.residual
        << " m/s^2 after " << solution.iterations << " Newton iterations";
    throw NumericalError(msg.str());
  }
  // The force that holds the sphere: minus the unbalanced force of the sphere equation.
  if (constraint != StaticConstraint::kFree) {
    const CableWorkspace<double>& ws = model.Evaluate(t, y.data(), f.data());
    const CableSystem& sys = model.system();
    const double ax = f[offset], ay = f[offset + 1];
    const double mx = sys.mass + model.coefficients().CLm * sys.rho * sys.volume;
    const bool weak = sys.options.sphere_node == SphereNode::kWeak;
    const double omega0 = weak ? ws.lambda * model.mesh().weight[0] : 0.0;
    // m_a of a wholly submerged, thinning line at the sphere's node (a sphere on a chain or
    // at the surface would carry m_a s_m phi there: src/distributed_loads.h).
    const double alpha = mx + omega0 * sys.m, beta = omega0 * model.coefficients().Cm * sys.rho * sys.a_added_mass;
    const double nx = ws.ty[0], ny = -ws.tx[0], an = ax * nx + ay * ny;
    solution.holding_force_N = {-(alpha * ax + beta * an * nx), -(alpha * ay + beta * an * ny)};
    if (constraint == StaticConstraint::kHeldX) solution.holding_force_N[1] = 0.0;
  }
  solution.y = y;
  return solution;
}

}  // namespace cablefit
