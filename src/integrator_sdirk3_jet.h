// Alexander's SDIRK3 (coefficients in src/integrator_sdirk3.h) on a system whose scalar
// is double or a dual number (ceres::Jet: members .a and .v), so that forward
// sensitivities with respect to the parameters seeded in the duals come out of the
// implicit scheme with large, stiffness-free steps. The double instantiation runs the
// very same iteration and grid, so that residual-only and Jacobian evaluations of a fit
// see the same discrete model.
//
// Each stage K_i = f(t_i, z_i + h gamma K_i), z_i = y + h sum_{j<i} a_ij K_j, is solved
// by simplified Newton on the dual-valued K with one real matrix M = I - h gamma J
// (J = df/dy in double from the paired double system, refreshed every few steps):
//   K <- K - M^-1 (K - f(t_i, z_i + h gamma K)),
// M^-1 applied to the value and to every dual column. At convergence the residual is zero
// in the duals too, which is the implicit-function theorem for the stage: the duals are
// the exact sensitivities of the discrete scheme (model.md §4.3), while M, which only
// steers the iteration, can be old. Steps: after t0 and after every breakpoint (an
// impulsive release, the start of a ramp) a graded start h/16, h/8, h/4, h/2, then equal
// steps of at most h = step_s (default 1e-3 s): a grid fixed by the case alone, so that
// the residuals are smooth in the parameters. Stiffly accurate, so y_{n+1} = z_3 +
// h gamma K_3 and f_{n+1} = K_3 feed the cubic Hermite dense output. A stage whose
// simplified Newton fails is retried with a fresh M, then by full Newton (M at every
// iterate: a slack line's sharp tension corner stalls the simplified iteration); only
// then is the step halved (down to 1/64), which moves the grid with the coefficients and
// makes the residuals jump, so it should stay rare (stats.rejected_steps counts it).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "src/error.h"
#include "src/integrator_common.h"
#include "src/integrator_sdirk3.h"
#include "src/ode.h"

namespace cablefit {

namespace internal {

template <typename T>
struct DualParts {
  static constexpr int kCount = decltype(T().v)::RowsAtCompileTime;
  static double& Value(T& x) { return x.a; }
  static double Value(const T& x) { return x.a; }
};
template <>
struct DualParts<double> {
  static constexpr int kCount = 0;
  static double& Value(double& x) { return x; }
  static double Value(const double& x) { return x; }
};

// The step lengths of one interval of length `length`: graded h/16 .. h/2, then equal
// steps of at most h (all equal if the interval is too short for the grading).
inline std::vector<double> GradedSteps(double length, double h) {
  std::vector<double> steps;
  double used = 0.0;
  for (double f : {1.0 / 16, 1.0 / 8, 1.0 / 4, 1.0 / 2}) {
    if (used + f * h + h > length) break;
    steps.push_back(f * h);
    used += f * h;
  }
  const long count = EqualStepCount(length - used, h);
  for (long i = 0; i < count; ++i) steps.push_back((length - used) / count);
  return steps;
}

}  // namespace internal

// JetSystem: Scalar = double, or a dual type with .a (double) and .v (Eigen vector of
// duals); DoubleSystem: the same equations on double, providing Jacobian(t, y, J).
template <class JetSystem, class DoubleSystem, class Observer>
IntegratorStats IntegrateSdirk3Jet(const JetSystem& system, const DoubleSystem& double_system, double t0,
                                   double t1, VectorX<typename JetSystem::Scalar>* y,
                                   const IntegratorOptions& options, Observer&& observer) {
  using T = typename JetSystem::Scalar;
  using Parts = internal::DualParts<T>;
  constexpr int K = Parts::kCount;
  using internal::kSdirk3A21;
  using internal::kSdirk3B1;
  using internal::kSdirk3B2;
  using internal::kSdirk3C2;
  using internal::kSdirk3Gamma;
  const Eigen::Index n = y->size();
  const double h_max = IsGiven(options.step_s) ? options.step_s : internal::kSdirk3DefaultStep;
  const int kJacobianEvery = 10;  // steps between refreshes of the iteration matrix
  const int kMaxIterations = 12;
  // Newton stops at a correction of 10% of the tolerances, as Hairer & Wanner's
  // kappa ~ 0.1 (the buoy fit's values agree to all printed digits with 1%, at 12% less
  // cost), judged on the values alone: the duals contract at the same rate (one linear
  // iteration operator), and a test that ignores them makes the iteration, and with it
  // every dual column, independent of how many duals ride along, so that a Jacobian
  // computed in chunks of directions equals the one computed at once, bit for bit.
  const double kConverged = 0.1;

  IntegratorStats stats;
  VectorX<T> yn = *y, fn(n), ynew(n), fnew(n), z(n), stage(n), f(n);
  VectorX<T> kstage[3] = {VectorX<T>(n), VectorX<T>(n), VectorX<T>(n)};
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(n, n), residual(n, K + 1), correction(n, K + 1);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::MatrixXd inverse;
  VectorX<double> values(n);
  double lu_step = -1.0;
  int steps_since_jacobian = kJacobianEvery;
  std::string last_failure;  // why the last stage solve failed, for the final error

  // with_inverse: full Newton refreshes at every iterate and uses each matrix once, for
  // which forming M^-1 (n^3) costs more than the per-column triangular solves it saves.
  bool inverse_current = false;
  auto refresh = [&](double t, const VectorX<T>& at, double h, bool with_inverse) {
    for (Eigen::Index i = 0; i < n; ++i) values[i] = Parts::Value(at[i]);
    double_system.Jacobian(t, values.data(), &jacobian);
    ++stats.jacobian_evaluations;
    lu.compute(Eigen::MatrixXd::Identity(n, n) - h * kSdirk3Gamma * jacobian);
    ++stats.lu_factorizations;
    // The explicit inverse, because every Newton iteration applies M^-1 to K + 1 columns
    // and n is small (4N + 4): a matrix-vector product per column (Eigen's GEMV) beats
    // the blocked triangular solves of lu.solve on the n x (K + 1) block (several times),
    // the coefficient-wise lazyProduct (anchor-last fit 4.6 -> 3.5 s) and per-column
    // triangular solves (buoy 1.4 -> 1.15 s). Column by column, so that each dual column's
    // arithmetic does not depend on how many ride along.
    inverse_current = with_inverse;
    if (with_inverse) inverse = lu.inverse();
    lu_step = h;
    steps_since_jacobian = 0;
  };
  auto rhs = [&](double t, const VectorX<T>& at, VectorX<T>* out) {
    system.Rhs(t, at.data(), out->data());
    ++stats.rhs_evaluations;
  };
  // Solves stage i in place of kstage[i] (guess on entry). Returns false if Newton fails.
  auto solve_stage = [&](double t, double h, int i, bool full_newton) {
    VectorX<T>& k = kstage[i];
    double previous = INFINITY;
    for (int iter = 0; iter < (full_newton ? 2 * kMaxIterations : kMaxIterations); ++iter) {
      stage = z + (h * kSdirk3Gamma) * k;
      // An iterate that wanders out of the model's domain (the RHS, or the Jacobian of
      // full Newton, throws on an unphysical stretch) is a failed Newton iteration, which
      // the caller answers with a fresh matrix or a halved step; only a state the step
      // accepts is checked as such.
      try {
        rhs(t, stage, &f);
        if (full_newton) refresh(t, stage, h, false);
      } catch (const NumericalError& e) {
        last_failure = e.what();
        return false;
      }
      ++stats.newton_iterations;
      for (Eigen::Index r = 0; r < n; ++r) {
        const T g = k[r] - f[r];
        residual(r, 0) = Parts::Value(g);
        if constexpr (K > 0) residual.row(r).tail(K) = g.v.transpose();
      }
      for (Eigen::Index c = 0; c <= K; ++c) {
        if (inverse_current)
          correction.col(c).noalias() = inverse * residual.col(c);
        else
          correction.col(c) = lu.solve(residual.col(c));
      }
      // Convergence is judged on the values (below), so a non-finite dual is caught here.
      if (!correction.allFinite()) {
        last_failure = "a Newton correction is not finite";
        return false;
      }
      double change = 0.0;
      for (Eigen::Index r = 0; r < n; ++r) {
        Parts::Value(k[r]) -= correction(r, 0);
        if constexpr (K > 0) k[r].v -= correction.row(r).tail(K).transpose();
        const double scale = options.atol + options.rtol * std::fabs(Parts::Value(yn[r]));
        change = std::max(change, h * kSdirk3Gamma * std::fabs(correction(r, 0)) / scale);
      }
      if (!std::isfinite(change)) return false;
      // Converged when the last correction is below kConverged of the tolerances, or when
      // it has stopped shrinking below them (the round-off floor).
      if (change < kConverged || (iter >= 2 && change < 1.0 && change >= 0.9 * previous)) return true;
      previous = change;
    }
    return false;
  };

  // One step from t to t_new; false if the stage equations do not converge even with a
  // fresh iteration matrix.
  auto try_step = [&](double t, double t_new) {
    const double h = t_new - t;
    // Attempts: the current iteration matrix; a fresh one at y_n; full Newton (the matrix
    // at every iterate), which converges through the sharp corners of a line going slack
    // where the simplified iteration stalls, so that the grid rarely needs halving (a
    // halving depends on the coefficients and makes the residuals jump).
    for (int attempt = 0; attempt < 3; ++attempt) {
      const bool full_newton = attempt == 2;
      if (attempt == 1 || steps_since_jacobian >= kJacobianEvery || std::fabs(h - lu_step) > 1e-10 * h)
        refresh(t, yn, h, true);
      kstage[0] = fn;
      z = yn;
      if (!solve_stage(t + kSdirk3Gamma * h, h, 0, full_newton)) continue;
      kstage[1] = kstage[0];
      z = yn + (h * kSdirk3A21) * kstage[0];
      if (!solve_stage(t + kSdirk3C2 * h, h, 1, full_newton)) continue;
      kstage[2] = kstage[1];
      z = yn + (h * kSdirk3B1) * kstage[0] + (h * kSdirk3B2) * kstage[1];
      if (!solve_stage(t_new, h, 2, full_newton)) continue;
      return true;
    }
    return false;
  };
  // Advances to t_new, halving the step where Newton fails (violent transients such as an
  // instant release), down to 1/64 of it.
  std::function<void(double, double, int)> advance = [&](double t, double t_new, int depth) {
    const double h = t_new - t;
    if (!try_step(t, t_new)) {
      ++stats.rejected_steps;
      if (depth >= 6)
        throw NumericalError("integration failed at t = " + FormatNumber(t) + " s: the sdirk3 stage equations do "
                             "not converge even at step " + FormatNumber(h) + " s; reduce numerics.step_s" +
                             (last_failure.empty() ? std::string() : " (last failure: " + last_failure + ")"));
      const double mid = t + 0.5 * h;
      advance(t, mid, depth + 1);
      advance(mid, t_new, depth + 1);
      return;
    }
    ynew = z + (h * kSdirk3Gamma) * kstage[2];
    fnew = kstage[2];
    internal::CheckState(system, t_new, ynew, h, IntegratorKind::kSdirk3);
    ++stats.steps;
    ++steps_since_jacobian;
    stats.min_step_s = stats.steps == 1 ? h : std::min(stats.min_step_s, h);
    stats.max_step_s = std::max(stats.max_step_s, h);
    observer(DenseStep<T>{t, t_new, &yn, &fn, &ynew, &fnew});
    std::swap(yn, ynew);
    std::swap(fn, fnew);
  };

  internal::CheckState(system, t0, yn, 0.0, IntegratorKind::kSdirk3);
  rhs(t0, yn, &fn);
  double t = t0;
  for (double b : internal::SegmentEnds(system.Breakpoints(), t0, t1)) {
    const std::vector<double> steps = internal::GradedSteps(b - t, h_max);
    for (size_t s = 0; s < steps.size(); ++s) {
      if (stats.steps >= options.max_steps) internal::ThrowMaxSteps(options.max_steps, t, t0, t1, h_max, IntegratorKind::kSdirk3);
      const double t_new = (s + 1 == steps.size()) ? b : t + steps[s];
      advance(t, t_new, 0);
      t = t_new;
    }
  }
  *y = yn;
  return stats;
}

}  // namespace cablefit
