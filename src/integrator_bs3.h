// Bogacki–Shampine 3(2) (P. Bogacki & L. F. Shampine, "A 3(2) pair of Runge–Kutta
// formulas", Appl. Math. Lett. 2 (1989) 321–325), FSAL, adaptive:
//   k1 = f(t, y)                       (= k4 of the previous accepted step)
//   k2 = f(t + h/2,   y + h/2 k1)
//   k3 = f(t + 3h/4,  y + 3h/4 k2)
//   y1 = y + h (2/9 k1 + 1/3 k2 + 4/9 k3)                        (order 3, propagated)
//   k4 = f(t + h, y1)
//   z1 = y + h (7/24 k1 + 1/4 k2 + 1/3 k3 + 1/8 k4)              (order 2)
//   err = y1 - z1 = h (-5/72 k1 + 1/12 k2 + 1/9 k3 - 1/8 k4)
// Error norm: RMS over components of err_i / (atol + rtol max(|y_i|, |y1_i|)), on values.
// Step control: PI controller (Gustafsson; Hairer & Wanner, Solving ODEs II, §IV.2,
// eq. 2.43c) h_new = h * 0.9 * err^(-0.7/3) * err_prev^(0.4/3), factor clamped to
// [0.2, 5] and to <= 1 right after a rejection; rejection: h *= max(0.2, 0.9 err^(-1/3)).
// Hard caps: h <= safety * sqrt(3) / omega_max (the imaginary-axis stability limit,
// model.md §4.1; omega_max re-estimated every reestimate_every accepted steps) and
// h <= max_step_s. Starting step: Hairer, Norsett & Wanner I, §II.4 (one extra Rhs).
// Step sizes and accept/reject decisions use values only (ValueOf), so with an autodiff
// scalar the derivatives are those of the discrete scheme with its steps held fixed.
// Cost: 3 Rhs per attempted step, +2 in the whole run.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "src/error.h"
#include "src/integrator_common.h"
#include "src/ode.h"

namespace cablefit {
namespace internal {

inline constexpr double kBs3StabilityLimit = 1.7320508075688772;  // sqrt(3)

template <class System, class Observer>
IntegratorStats IntegrateBs3(const System& system, double t0, double t1,
                             VectorX<typename System::Scalar>* y, const IntegratorOptions& options,
                             Observer& observer) {
  using T = typename System::Scalar;
  constexpr IntegratorKind kKind = IntegratorKind::kBs3;
  constexpr double kSafetyFactor = 0.9, kFacMin = 0.2, kFacMax = 5.0;
  constexpr double kAlpha = 0.7 / 3.0, kBeta = 0.4 / 3.0;
  IntegratorStats stats;
  const Eigen::Index n = y->size();
  VectorX<T> ya = *y, yb(n), fa(n), fb(n), k2(n), k3(n), y_stage(n);
  VectorX<T>*y_cur = &ya, *y_next = &yb, *k1 = &fa, *k4 = &fb;
  Eigen::VectorXd err = Eigen::VectorXd::Zero(n);
  *y_next = *y_cur;  // so that an underflow message before any attempt reads values

  const double rtol = IsGiven(options.rtol) ? options.rtol : 1e-6;
  const double atol = options.atol;
  const double span = t1 - t0;
  const double h_min = kMinRelativeStep * span;
  const double h_user_max =
      IsGiven(options.max_step_s) ? options.max_step_s : std::numeric_limits<double>::infinity();

  CheckState(system, t0, *y_cur, 0.0, kKind);
  EvaluateRhs(system, t0, *y_cur, k1, &stats);
  CheckSlope(system, t0, *k1, 0.0, kKind);

  double h_stable = StabilityStep(system, t0, *y_cur, kBs3StabilityLimit, options.safety);
  long since_estimate = 0;
  double h = InitialStep(system, t0, *y_cur, *k1, 3, rtol, atol,
                         std::min({h_stable, h_user_max, span}), &y_stage, &k2, &stats);
  double err_prev = 1e-4;
  bool last_rejected = false;

  double t = t0;
  for (double b : SegmentEnds(system.Breakpoints(), t0, t1)) {
    while (t < b) {
      if (stats.steps + stats.rejected_steps >= options.max_steps) {
        ThrowMaxSteps(options.max_steps, t, t0, t1, h, kKind);
      }
      if (since_estimate >= options.reestimate_every) {
        h_stable = StabilityStep(system, t, *y_cur, kBs3StabilityLimit, options.safety);
        since_estimate = 0;
      }
      const double h_try = StepTowards(t, b, std::min({h, h_stable, h_user_max}));
      if (h_try < h_min) {
        Eigen::Index worst = 0;
        const double e = ErrorNorm(err, *y_cur, *y_next, rtol, atol, &worst);
        throw NumericalError(
            "integration step size underflow at t = " + FormatNumber(t) + " s: h = " +
            FormatNumber(h_try) + " s < 1e-14 (t1 - t0); the last error norm " + FormatNumber(e) +
            " was largest in " + system.DescribeComponent(static_cast<int>(worst)) + " (value " +
            FormatNumber(ValueOf((*y_cur)[worst])) + ", " + SchemeName(kKind) + ")");
      }
      const double t_new = Advance(t, h_try, b);
      const double hh = t_new - t;

      y_stage.noalias() = *y_cur + (0.5 * hh) * (*k1);
      EvaluateRhs(system, t + 0.5 * hh, y_stage, &k2, &stats);
      y_stage.noalias() = *y_cur + (0.75 * hh) * k2;
      EvaluateRhs(system, t + 0.75 * hh, y_stage, &k3, &stats);
      y_next->noalias() =
          *y_cur + (hh * (2.0 / 9.0)) * (*k1) + (hh / 3.0) * k2 + (hh * (4.0 / 9.0)) * k3;
      EvaluateRhs(system, t_new, *y_next, k4, &stats);
      for (Eigen::Index i = 0; i < n; ++i) {
        err[i] = hh * ((-5.0 / 72.0) * ValueOf((*k1)[i]) + (1.0 / 12.0) * ValueOf(k2[i]) +
                       (1.0 / 9.0) * ValueOf(k3[i]) - 0.125 * ValueOf((*k4)[i]));
      }
      const double e = ErrorNorm(err, *y_cur, *y_next, rtol, atol);

      if (e <= 1.0) {
        CheckState(system, t_new, *y_next, hh, kKind);
        CheckSlope(system, t_new, *k4, hh, kKind);
        RecordStep(hh, &stats);
        observer(DenseStep<T>{t, t_new, y_cur, k1, y_next, k4});
        std::swap(y_cur, y_next);
        std::swap(k1, k4);  // FSAL
        t = t_new;
        ++since_estimate;
        const double e_safe = std::max(e, 1e-10);
        double factor = kSafetyFactor * std::pow(e_safe, -kAlpha) * std::pow(err_prev, kBeta);
        factor = std::clamp(factor, kFacMin, last_rejected ? 1.0 : kFacMax);
        err_prev = std::max(e, 1e-4);
        h = hh * factor;
        last_rejected = false;
      } else {
        ++stats.rejected_steps;
        const double factor =
            std::isfinite(e) ? std::max(kFacMin, kSafetyFactor * std::pow(e, -1.0 / 3.0)) : 0.25;
        h = hh * factor;
        last_rejected = true;
      }
    }
  }
  *y = *y_cur;
  return stats;
}

}  // namespace internal
}  // namespace cablefit
