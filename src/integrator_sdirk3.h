// Alexander's 3-stage, third-order, L-stable, stiffly accurate SDIRK method
// (R. Alexander, "Diagonally implicit Runge–Kutta methods for stiff O.D.E.'s",
// SIAM J. Numer. Anal. 14 (1977) 1006–1021, Theorem 5; model.md §4.2):
//   gamma | gamma
//   c2    | (1 - gamma)/2   gamma
//   1     | b1              b2      gamma
//   ------+-------------------------------      c2 = (1 + gamma)/2
//         | b1              b2      gamma
// gamma = 0.435866521508459 (root of x^3 - 3x^2 + 3x/2 - 1/6 in (1/6, 1/2)),
// b1 = 1.20849664917601, b2 = -0.64436317068447. Stiffly accurate: y1 = Y3.
//
// One implementation, on a scalar T that is double or a dual number (ceres::Jet: members
// .a and .v), so that forward sensitivities with respect to the parameters seeded in the
// duals come out of the implicit scheme with large, stiffness-free steps, and so that
// residual-only and Jacobian evaluations of a fit see the same discrete model.
//
// Stages (Sdirk3Stages). Each stage K_i = f(t_i, z_i + h gamma K_i), z_i = y + h sum_{j<i}
// a_ij K_j, is solved by simplified Newton on the T-valued K with one real matrix
// M = I - h gamma J (J = df/dy in double, from the paired double system's Jacobian or by
// forward differences, refreshed every 10 steps, and M refactored whenever h changes):
//   K <- K - M^-1 (K - f(t_i, z_i + h gamma K)),
// M^-1 applied to the value and to every dual column. At convergence the residual is zero
// in the duals too, which is the implicit-function theorem for the stage: the duals are
// the exact sensitivities of the discrete scheme (model.md §4.3), while M, which only
// steers the iteration, can be old. A stage whose simplified Newton fails is retried with
// a fresh M, then by full Newton (M at every iterate: a slack line's sharp tension corner
// stalls the simplified iteration). Stiffly accurate, so y_{n+1} = z_3 + h gamma K_3 and
// f_{n+1} = K_3 feed the cubic Hermite dense output.
//
// Steps, two drivers of those stages:
//  - IntegrateSdirk3Grid (any scalar; the fit's, and every run with step_s): after t0 and
//    after every breakpoint (an impulsive release, the start of a ramp) a graded start
//    h/16, h/8, h/4, h/2, then equal steps of at most h = step_s (default 1e-3 s; capped
//    by max_step_s): a grid fixed by the case alone, so that the residuals are smooth in
//    the parameters. Only a step whose stages fail even by full Newton is halved (down to
//    1/64), which moves the grid with the coefficients, so it should stay rare
//    (stats.rejected_steps counts it).
//  - the adaptive driver (double; Integrate's sdirk3 without step_s): step doubling, one
//    step of h and two of h/2 from the same point, local error of the two-half-step
//    result (y_{h/2,h/2} - y_h) / (2^3 - 1) (Hairer, Norsett & Wanner I, §II.4), the two
//    half steps accepted (observer called for each), h_new = h * 0.9 err^(-1/4) clamped
//    to [0.2, 4], kept if that factor is in [1, 1.2]. Each attempt costs 9 stage solves.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "src/error.h"
#include "src/integrator_common.h"
#include "src/ode.h"

namespace cablefit {
namespace internal {

inline constexpr double kSdirk3Gamma = 0.435866521508459;
inline constexpr double kSdirk3B1 = 1.20849664917601;
inline constexpr double kSdirk3B2 = -0.64436317068447;
inline constexpr double kSdirk3A21 = (1 - kSdirk3Gamma) / 2;
inline constexpr double kSdirk3C2 = (1 + kSdirk3Gamma) / 2;
inline constexpr double kSdirk3DefaultStep = 1e-3;  // s, without step_s and rtol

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

// The three stage solves of one step (see the file comment). System: Scalar = double or
// a dual type; DoubleSystem: the same equations on double, with Jacobian(t, y, J) or
// without (forward differences).
template <class System, class DoubleSystem>
class Sdirk3Stages {
 public:
  using T = typename System::Scalar;
  static constexpr int kDuals = DualParts<T>::kCount;

  // jacobian_with_step: J is evaluated again whenever h changes (the fixed grid, whose
  // numbers every earlier fit was computed with); otherwise only M is refactored then
  // (the adaptive driver, whose h changes at almost every step).
  Sdirk3Stages(const System& system, const DoubleSystem& double_system, double rtol, double atol,
               IntegratorStats* stats, bool jacobian_with_step = true)
      : system_(system), double_system_(double_system), rtol_(rtol), atol_(atol), stats_(stats),
        jacobian_with_step_(jacobian_with_step) {
    const Eigen::Index n = system.Size();
    for (VectorX<T>* v : {&z_, &stage_, &f_, &k_[0], &k_[1], &k_[2]}) v->resize(n);
    jacobian_.setZero(n, n);
    residual_.resize(n, kDuals + 1);
    correction_.resize(n, kDuals + 1);
    values_.resize(n);
    fd_f0_.resize(n);
    fd_f1_.resize(n);
  }

  // One step from (t, y, f = f(t, y)) to t_new: y_new and f_new = K3, or false (with
  // last_failure()) if the stages do not converge even by full Newton.
  bool Step(double t, double t_new, const VectorX<T>& y, const VectorX<T>& f, VectorX<T>* y_new,
            VectorX<T>* f_new) {
    const double h = t_new - t;
    last_failure_.clear();
    for (int attempt = 0; attempt < 3; ++attempt) {
      const bool full_newton = attempt == 2;
      const bool new_step = std::fabs(h - lu_step_) > 1e-10 * h;  // after attempt 1's refresh: no
      if (attempt == 1 || steps_since_jacobian_ >= kJacobianEvery || (new_step && jacobian_with_step_))
        Refresh(t, y, h, true);
      else if (new_step)
        Factor(h, true);
      k_[0] = f;
      z_ = y;
      if (!SolveStage(t + kSdirk3Gamma * h, h, 0, y, full_newton)) continue;
      k_[1] = k_[0];
      z_ = y + (h * kSdirk3A21) * k_[0];
      if (!SolveStage(t + kSdirk3C2 * h, h, 1, y, full_newton)) continue;
      k_[2] = k_[1];
      z_ = y + (h * kSdirk3B1) * k_[0] + (h * kSdirk3B2) * k_[1];
      if (!SolveStage(t_new, h, 2, y, full_newton)) continue;
      *y_new = z_ + (h * kSdirk3Gamma) * k_[2];
      *f_new = k_[2];
      ++steps_since_jacobian_;
      return true;
    }
    return false;
  }

  const std::string& last_failure() const { return last_failure_; }

 private:
  static constexpr int kJacobianEvery = 10;  // steps between refreshes of the iteration matrix
  static constexpr int kMaxIterations = 12;
  // Newton stops at a correction of 10% of the tolerances, as Hairer & Wanner's
  // kappa ~ 0.1 (the buoy fit's values agree to all printed digits with 1%, at 12% less
  // cost), judged on the values alone: the duals contract at the same rate (one linear
  // iteration operator), and a test that ignores them makes the iteration, and with it
  // every dual column, independent of how many duals ride along, so that a Jacobian
  // computed in chunks of directions equals the one computed at once, bit for bit.
  static constexpr double kConverged = 0.1;

  // J at (t, at) and M = I - h gamma J; with_inverse: also M^-1. Full Newton refreshes at
  // every iterate and uses each matrix once, for which forming M^-1 (n^3) costs more than
  // the per-column triangular solves it saves.
  void Refresh(double t, const VectorX<T>& at, double h, bool with_inverse) {
    const Eigen::Index n = at.size();
    for (Eigen::Index i = 0; i < n; ++i) values_[i] = DualParts<T>::Value(at[i]);
    ++stats_->jacobian_evaluations;
    if constexpr (requires { double_system_.Jacobian(t, values_.data(), &jacobian_); }) {
      double_system_.Jacobian(t, values_.data(), &jacobian_);
    } else {
      // Forward differences (Hairer's RADAU5 increment sqrt(eps max(1e-5, |y_j|))).
      const double eps = std::numeric_limits<double>::epsilon();
      double_system_.Rhs(t, values_.data(), fd_f0_.data());
      ++stats_->rhs_evaluations;
      for (Eigen::Index j = 0; j < n; ++j) {
        const double y_j = values_[j], d = std::sqrt(eps * std::max(1e-5, std::abs(y_j)));
        values_[j] = y_j + d;
        double_system_.Rhs(t, values_.data(), fd_f1_.data());
        ++stats_->rhs_evaluations;
        jacobian_.col(j) = (fd_f1_ - fd_f0_) / d;
        values_[j] = y_j;
      }
    }
    steps_since_jacobian_ = 0;
    Factor(h, with_inverse);
  }

  // M = I - h gamma J from the current J (and M^-1 if with_inverse).
  void Factor(double h, bool with_inverse) {
    const Eigen::Index n = jacobian_.rows();
    lu_.compute(Eigen::MatrixXd::Identity(n, n) - h * kSdirk3Gamma * jacobian_);
    ++stats_->lu_factorizations;
    // The explicit inverse, because every Newton iteration applies M^-1 to K + 1 columns
    // and n is small (4N + 4): a matrix-vector product per column (Eigen's GEMV) beats
    // the blocked triangular solves of lu.solve on the n x (K + 1) block (several times),
    // the coefficient-wise lazyProduct (anchor-last fit 4.6 -> 3.5 s) and per-column
    // triangular solves (buoy 1.4 -> 1.15 s). Column by column, so that each dual column's
    // arithmetic does not depend on how many ride along.
    inverse_current_ = with_inverse;
    if (with_inverse) inverse_ = lu_.inverse();
    lu_step_ = h;
  }

  // Solves stage i in place of k_[i] (guess on entry); y: the step's start, for the
  // tolerances. Returns false if Newton fails.
  bool SolveStage(double t, double h, int i, const VectorX<T>& y, bool full_newton) {
    VectorX<T>& k = k_[i];
    const Eigen::Index n = k.size();
    double previous = INFINITY;
    for (int iter = 0; iter < (full_newton ? 2 * kMaxIterations : kMaxIterations); ++iter) {
      stage_ = z_ + (h * kSdirk3Gamma) * k;
      // An iterate that wanders out of the model's domain (the RHS, or the Jacobian of
      // full Newton, throws on an unphysical stretch) is a failed Newton iteration, which
      // the caller answers with a fresh matrix or a halved step; only a state the step
      // accepts is checked as such.
      try {
        system_.Rhs(t, stage_.data(), f_.data());
        ++stats_->rhs_evaluations;
        if (full_newton) Refresh(t, stage_, h, false);
      } catch (const NumericalError& e) {
        last_failure_ = std::string("a Newton iterate left the model's domain: ") + e.what();
        return false;
      }
      ++stats_->newton_iterations;
      for (Eigen::Index r = 0; r < n; ++r) {
        const T g = k[r] - f_[r];
        residual_(r, 0) = DualParts<T>::Value(g);
        if constexpr (kDuals > 0) residual_.row(r).tail(kDuals) = g.v.transpose();
      }
      for (Eigen::Index c = 0; c <= kDuals; ++c) {
        if (inverse_current_)
          correction_.col(c).noalias() = inverse_ * residual_.col(c);
        else
          correction_.col(c) = lu_.solve(residual_.col(c));
      }
      // Convergence is judged on the values (below), so a non-finite dual is caught here.
      if (!correction_.allFinite()) {
        last_failure_ = "a Newton correction is not finite";
        return false;
      }
      double change = 0.0;
      for (Eigen::Index r = 0; r < n; ++r) {
        DualParts<T>::Value(k[r]) -= correction_(r, 0);
        if constexpr (kDuals > 0) k[r].v -= correction_.row(r).tail(kDuals).transpose();
        const double scale =
            std::max(atol_ + rtol_ * std::fabs(DualParts<T>::Value(y[r])), std::numeric_limits<double>::min());
        const double relative = h * kSdirk3Gamma * std::fabs(correction_(r, 0)) / scale;
        if (!(relative <= change)) worst_ = r;  // also a NaN
        change = std::max(change, relative);
      }
      if (!std::isfinite(change)) {
        last_failure_ = "the Newton correction of " + system_.DescribeComponent(static_cast<int>(worst_)) +
                        " is not finite";
        return false;
      }
      // Converged when the last correction is below kConverged of the tolerances, or when
      // it has stopped shrinking below them (the round-off floor).
      if (change < kConverged || (iter >= 2 && change < 1.0 && change >= 0.9 * previous)) return true;
      previous = change;
    }
    last_failure_ = "Newton did not converge in " +
                    std::to_string(full_newton ? 2 * kMaxIterations : kMaxIterations) +
                    " iterations (largest correction in " + system_.DescribeComponent(static_cast<int>(worst_)) + ")";
    return false;
  }

  const System& system_;
  const DoubleSystem& double_system_;
  const double rtol_, atol_;
  IntegratorStats* stats_;
  const bool jacobian_with_step_;
  VectorX<T> z_, stage_, f_, k_[3];
  Eigen::MatrixXd jacobian_, residual_, correction_, inverse_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  VectorX<double> values_, fd_f0_, fd_f1_;
  double lu_step_ = -1.0;
  Eigen::Index worst_ = 0;  // the component of the largest relative Newton correction
  int steps_since_jacobian_ = kJacobianEvery;
  bool inverse_current_ = false;
  std::string last_failure_;  // why the last stage solve failed, for the final error
};

// The adaptive driver (file comment), double only.
template <class System, class Observer>
IntegratorStats IntegrateSdirk3Adaptive(const System& system, double t0, double t1, VectorX<double>* y,
                                        const IntegratorOptions& options, Observer& observer) {
  constexpr IntegratorKind kKind = IntegratorKind::kSdirk3;
  constexpr int kMaxConsecutiveFailures = 12;
  IntegratorStats stats;
  const Eigen::Index n = y->size();
  const double rtol = options.rtol, atol = options.atol;
  int failures = 0;          // consecutive steps not accepted since one was
  std::string last_failure;  // why the stages of the last failed step failed
  const double span = t1 - t0;
  const double h_min = kMinRelativeStep * span;
  const double h_user_max =
      IsGiven(options.max_step_s) ? options.max_step_s : std::numeric_limits<double>::infinity();
  // One stage solver per step length of the pair (h and h/2), each keeping its matrix.
  Sdirk3Stages<System, System> full(system, system, rtol, atol, &stats, false),
      half(system, system, rtol, atol, &stats, false);

  Eigen::VectorXd y_cur = *y, f_cur(n), y_full(n), f_full(n), y_mid(n), f_mid(n), y_new(n), f_new(n);
  CheckState(system, t0, y_cur, 0.0, kKind);
  EvaluateRhs(system, t0, y_cur, &f_cur, &stats);
  CheckSlope(system, t0, f_cur, 0.0, kKind);
  double t = t0;
  auto accept = [&](double t_next, Eigen::VectorXd& y_next, Eigen::VectorXd& f_next) {
    const double h = t_next - t;
    CheckState(system, t_next, y_next, h, kKind);
    CheckSlope(system, t_next, f_next, h, kKind);
    RecordStep(h, &stats);
    observer(DenseStep<double>{t, t_next, &y_cur, &f_cur, &y_next, &f_next});
    y_cur.swap(y_next);
    f_cur.swap(f_next);
    t = t_next;
  };

  double h = std::min({InitialStep(system, t0, y_cur, f_cur, 3, rtol, atol, std::min(h_user_max, span), &y_full,
                                   &f_full, &stats),
                       h_user_max, span});
  bool last_rejected = false;
  for (double b : SegmentEnds(system.Breakpoints(), t0, t1)) {
    while (t < b) {
      const double h_try = StepTowards(t, b, std::min(h, h_user_max));
      if (stats.steps + stats.rejected_steps >= options.max_steps)
        ThrowMaxSteps(options.max_steps, t, t0, t1, h_try, kKind);
      if (h_try < h_min)
        throw NumericalError("integration step size underflow at t = " + FormatNumber(t) + " s: h = " +
                             FormatNumber(h_try) + " s < 1e-14 (t1 - t0); last: " +
                             (last_failure.empty() ? std::string("an error estimate above the tolerances") : last_failure) +
                             " (" + SchemeName(kKind) + ")");
      const double t_new = Advance(t, h_try, b);
      const double hh = t_new - t, t_mid = t + 0.5 * hh;
      const bool full_ok = full.Step(t, t_new, y_cur, f_cur, &y_full, &f_full);
      const bool ok = full_ok && half.Step(t, t_mid, y_cur, f_cur, &y_mid, &f_mid) &&
                      half.Step(t_mid, t_new, y_mid, f_mid, &y_new, &f_new);
      if (!ok) {  // the stages failed even by full Newton: a shorter step
        last_failure = full_ok ? half.last_failure() : full.last_failure();
        ++stats.rejected_steps;
        if (++failures > kMaxConsecutiveFailures)
          throw NumericalError("implicit Newton failed repeatedly at t = " + FormatNumber(t) + " s: " + last_failure +
                               " (" + std::to_string(failures) + " consecutive failures, last step " +
                               FormatNumber(hh) + " s, " + SchemeName(kKind) + ")");
        h = 0.5 * hh;
        last_rejected = true;
        continue;
      }
      const Eigen::VectorXd err = (y_new - y_full) / 7.0;
      const double e = ErrorNorm(err, y_cur, y_new, rtol, atol);
      if (e <= 1.0) {
        failures = 0;
        accept(t_mid, y_mid, f_mid);
        accept(t_new, y_new, f_new);
        const double factor = std::clamp(0.9 * std::pow(std::max(e, 1e-12), -0.25), 0.2, last_rejected ? 1.0 : 4.0);
        // A factor in [1, 1.2] keeps h (and the matrices); a shortened landing step does
        // not shrink it.
        h = (factor >= 1.0 && factor <= 1.2) ? std::max(h, hh) : hh * factor;
        last_rejected = false;
      } else {
        ++stats.rejected_steps;
        h = std::isfinite(e) ? hh * std::max(0.2, 0.9 * std::pow(e, -0.25)) : 0.25 * hh;
        last_rejected = true;
      }
    }
  }
  *y = y_cur;
  return stats;
}

}  // namespace internal

// The fixed-grid driver (file comment): system on double or a dual scalar, double_system
// the same equations on double (its Jacobian, if it has one, steers Newton).
template <class System, class DoubleSystem, class Observer>
IntegratorStats IntegrateSdirk3Grid(const System& system, const DoubleSystem& double_system, double t0, double t1,
                                    VectorX<typename System::Scalar>* y, const IntegratorOptions& options,
                                    Observer&& observer) {
  using T = typename System::Scalar;
  constexpr IntegratorKind kKind = IntegratorKind::kSdirk3;
  double h_max = IsGiven(options.step_s) ? options.step_s : internal::kSdirk3DefaultStep;
  if (IsGiven(options.max_step_s)) h_max = std::min(h_max, options.max_step_s);
  // Newton's tolerances (the grid's steps do not depend on them).
  const double rtol = IsGiven(options.rtol) ? options.rtol : 1e-6, atol = IsGiven(options.atol) ? options.atol : 1e-9;
  IntegratorStats stats;
  internal::Sdirk3Stages<System, DoubleSystem> stages(system, double_system, rtol, atol, &stats);
  const Eigen::Index n = y->size();
  VectorX<T> yn = *y, fn(n), ynew(n), fnew(n);

  // Advances to t_new, halving the step where the stages fail (violent transients such as
  // an instant release), down to 1/64 of it.
  std::function<void(double, double, int)> advance = [&](double t, double t_new, int depth) {
    const double h = t_new - t;
    if (!stages.Step(t, t_new, yn, fn, &ynew, &fnew)) {
      ++stats.rejected_steps;
      if (depth >= 6)
        throw NumericalError("integration failed at t = " + internal::FormatNumber(t) +
                             " s: the sdirk3 stage equations do not converge even at step " +
                             internal::FormatNumber(h) + " s; reduce numerics.step_s" +
                             (stages.last_failure().empty() ? std::string()
                                                            : " (last failure: " + stages.last_failure() + ")"));
      const double mid = t + 0.5 * h;
      advance(t, mid, depth + 1);
      advance(mid, t_new, depth + 1);
      return;
    }
    internal::CheckState(system, t_new, ynew, h, kKind);
    internal::RecordStep(h, &stats);
    observer(DenseStep<T>{t, t_new, &yn, &fn, &ynew, &fnew});
    std::swap(yn, ynew);
    std::swap(fn, fnew);
  };

  internal::CheckState(system, t0, yn, 0.0, kKind);
  system.Rhs(t0, yn.data(), fn.data());
  ++stats.rhs_evaluations;
  double t = t0;
  for (double b : internal::SegmentEnds(system.Breakpoints(), t0, t1)) {
    const std::vector<double> steps = internal::GradedSteps(b - t, h_max);
    for (size_t s = 0; s < steps.size(); ++s) {
      if (stats.steps >= options.max_steps) internal::ThrowMaxSteps(options.max_steps, t, t0, t1, h_max, kKind);
      const double t_new = (s + 1 == steps.size()) ? b : t + steps[s];
      advance(t, t_new, 0);
      t = t_new;
    }
  }
  *y = yn;
  return stats;
}

namespace internal {

// Integrate()'s sdirk3 (double): the fixed grid with step_s, or without step_s but with
// rtol, adaptive step doubling.
template <class System, class Observer>
IntegratorStats IntegrateSdirk3(const System& system, double t0, double t1, VectorX<double>* y,
                                const IntegratorOptions& options, Observer& observer) {
  static_assert(std::is_same_v<typename System::Scalar, double>,
                "Integrate's sdirk3 integrates double systems (IntegrateSdirk3Grid takes dual scalars)");
  if (!IsGiven(options.step_s) && IsGiven(options.rtol))
    return IntegrateSdirk3Adaptive(system, t0, t1, y, options, observer);
  return IntegrateSdirk3Grid(system, system, t0, t1, y, options, observer);
}

}  // namespace internal
}  // namespace cablefit
