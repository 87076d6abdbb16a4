// The paper's fourth-order Adams–Bashforth–Moulton predictor–corrector in PECE mode
// (Migliore & McReynolds 1982; coefficients from Hairer, Norsett & Wanner, Solving
// ODEs I, §III.1, Tables 1.1 and 1.2), fixed step h, f_k = f(t_k, y_k):
//   P: y* = y_n + h/24 (55 f_n - 59 f_{n-1} + 37 f_{n-2} - 9 f_{n-3})   (AB4)
//   E: f* = f(t_{n+1}, y*)
//   C: y_{n+1} = y_n + h/24 (9 f* + 19 f_n - 5 f_{n-1} + f_{n-2})      (AM4, 3-step)
//   E: f_{n+1} = f(t_{n+1}, y_{n+1})
// 2 Rhs per step. The history is started (at t0, at every breakpoint and whenever the
// step changes) by 3 classical RK4 steps of the same h (src/integrator_rk4.h).
//
// Stability: contrary to the paper, ABM4-PECE is weakly UNSTABLE on the imaginary axis
// (model.md §4.1): an undamped mode of frequency omega grows by a factor of about
// 1 + 0.16 (h omega)^6 per step. Without step_s the default is
//   h omega_max = 0.25 * safety   (= 0.2 at the default safety 0.8),
// a growth of 1e-5 per step, i.e. less than 2x over 7e4 steps. model.md §4.1's table
// lists, per case, the h omega that keeps the growth below 2x over 5 s; runs needing more
// than ~7e4 steps (nylon cases) should pass a smaller step_s from that table. Every
// interval between breakpoints is split into equal steps no longer than the target, and
// omega_max is re-estimated every reestimate_every steps; if the target falls below the
// current step (or rises above 1.25 times it) the rest of the interval is re-split, with
// steps of 0.95 times the new target after a shrink, and the history restarted.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <limits>
#include <utility>

#include "src/error.h"
#include "src/integrator_common.h"
#include "src/integrator_rk4.h"
#include "src/ode.h"

namespace cablefit {
namespace internal {

// h omega_max / safety for ABM4 without step_s (see above).
inline constexpr double kAbm4StepTimesOmegaPerSafety = 0.25;

template <class System, class Observer>
IntegratorStats IntegrateAbm4(const System& system, double t0, double t1,
                              VectorX<typename System::Scalar>* y, const IntegratorOptions& options,
                              Observer& observer) {
  using T = typename System::Scalar;
  constexpr IntegratorKind kKind = IntegratorKind::kAbm4;
  IntegratorStats stats;
  const Eigen::Index n = y->size();
  VectorX<T> ya = *y, yb(n), y_predicted(n);
  VectorX<T>*y_cur = &ya, *y_next = &yb;
  // Slopes: history[0] = f_n (newest) ... history[3] = f_{n-3}; history[4] is free and
  // receives f_{n+1}. Rotated by pointer after every step.
  std::array<VectorX<T>, 5> slope_storage;
  std::array<VectorX<T>*, 5> history;
  for (int i = 0; i < 5; ++i) {
    slope_storage[i].resize(n);
    history[i] = &slope_storage[i];
  }
  Rk4Work<T> work(n);
  auto rotate = [&history]() {
    VectorX<T>* newest = history[4];
    for (int i = 4; i > 0; --i) history[i] = history[i - 1];
    history[0] = newest;
  };

  const double h_user_max =
      IsGiven(options.max_step_s) ? options.max_step_s : std::numeric_limits<double>::infinity();
  const bool fixed = IsGiven(options.step_s);
  const double beta = kAbm4StepTimesOmegaPerSafety;

  CheckState(system, t0, *y_cur, 0.0, kKind);
  EvaluateRhs(system, t0, *y_cur, history[0], &stats);
  CheckSlope(system, t0, *history[0], 0.0, kKind);

  double t = t0;
  long since_estimate = 0;
  double h_target =
      fixed ? std::min(options.step_s, h_user_max)
            : std::min(StabilityStep(system, t0, *y_cur, beta, options.safety), h_user_max);
  for (double b : SegmentEnds(system.Breakpoints(), t0, t1)) {
    // A run of equal steps of length h from t_start: restarted at every breakpoint.
    double t_start = t;
    long count = EqualStepCount(b - t_start, h_target);
    double h = (b - t_start) / count;
    long index = 0;     // steps taken since t_start
    int available = 1;  // slopes in the history on this run's grid, f_n included
    while (index < count) {
      if (stats.steps + stats.rejected_steps >= options.max_steps) {
        ThrowMaxSteps(options.max_steps, t, t0, t1, h, kKind);
      }
      if (!fixed && since_estimate >= options.reestimate_every) {
        since_estimate = 0;
        h_target = std::min(StabilityStep(system, t, *y_cur, beta, options.safety), h_user_max);
        const bool must_shrink = h_target < h * (1 - 1e-9);
        if (must_shrink || h_target > 1.25 * h) {
          // A forced shrink takes 5% margin so that a slowly rising omega_max does not
          // restart the history at every re-estimate.
          if (must_shrink) h_target *= 0.95;
          t_start = t;
          count = EqualStepCount(b - t_start, h_target);
          h = (b - t_start) / count;
          index = 0;
          available = 1;
        }
      }
      const double t_new = (index + 1 == count)
                               ? b
                               : t_start + (b - t_start) * (static_cast<double>(index + 1) / count);
      const VectorX<T>& f0 = *history[0];
      if (available < 4) {
        Rk4Step(system, t, t_new, *y_cur, f0, y_next, history[4], &work, kKind, &stats);
        ++available;
      } else {
        const double hp = h / 24.0;
        const VectorX<T>& f1 = *history[1];
        const VectorX<T>& f2 = *history[2];
        const VectorX<T>& f3 = *history[3];
        y_predicted.noalias() =
            *y_cur + (55 * hp) * f0 - (59 * hp) * f1 + (37 * hp) * f2 - (9 * hp) * f3;
        EvaluateRhs(system, t_new, y_predicted, history[4], &stats);  // f* in the free slot
        y_next->noalias() =
            *y_cur + (9 * hp) * (*history[4]) + (19 * hp) * f0 - (5 * hp) * f1 + hp * f2;
        CheckState(system, t_new, *y_next, h, kKind);
        EvaluateRhs(system, t_new, *y_next, history[4], &stats);
        CheckSlope(system, t_new, *history[4], h, kKind);
      }
      RecordStep(t_new - t, &stats);
      observer(DenseStep<T>{t, t_new, y_cur, history[0], y_next, history[4]});
      std::swap(y_cur, y_next);
      rotate();
      t = t_new;
      ++index;
      ++since_estimate;
    }
  }
  *y = *y_cur;
  return stats;
}

}  // namespace internal
}  // namespace cablefit
