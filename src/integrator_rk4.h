// Classical fourth-order Runge–Kutta (Kutta 1901; Hairer, Norsett & Wanner, Solving
// ODEs I, Table II.1.2, "the" Runge–Kutta method), fixed step:
//   k1 = f(t, y)                 k2 = f(t + h/2, y + h/2 k1)
//   k3 = f(t + h/2, y + h/2 k2)  k4 = f(t + h, y + h k3)
//   y1 = y + h/6 (k1 + 2 k2 + 2 k3 + k4)
// Its stability region reaches the imaginary axis up to |h omega| = 2 sqrt(2) = 2.828
// (model.md §4.1), so without step_s the step is h = safety * 2.828 / omega_max, with
// omega_max = system.MaxFrequency(t, y) re-estimated every reestimate_every steps; each
// interval between breakpoints then ends with one or two steps of at most h. With step_s
// each interval is split into equal steps no longer than step_s (and max_step_s).
// The slope at the end of a step, needed by the dense output, is the next step's k1, so
// the dense output costs one Rhs in the whole run (at t1): 4 Rhs per step + 1.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <utility>

#include "src/error.h"
#include "src/integrator_common.h"
#include "src/ode.h"

namespace cablefit {
namespace internal {

inline constexpr double kRk4StabilityLimit = 2.828;  // |h omega| on the imaginary axis

// Work vectors of one RK4 step, allocated once per run.
template <typename T>
struct Rk4Work {
  explicit Rk4Work(Eigen::Index n) : k2(n), k3(n), k4(n), y_stage(n) {}
  VectorX<T> k2, k3, k4, y_stage;
};

// One RK4 step from (t, y) with k1 = f(t, y) to t_new = t + h (t_new passed separately so
// a step that lands on a breakpoint lands exactly): writes y_new and f_new = f(t_new, y_new).
// Throws NumericalError if y_new or f_new is bad.
template <class System, typename T>
void Rk4Step(const System& system, double t, double t_new, const VectorX<T>& y,
             const VectorX<T>& k1, VectorX<T>* y_new, VectorX<T>* f_new, Rk4Work<T>* w,
             IntegratorKind kind, IntegratorStats* stats) {
  const double h = t_new - t;
  const double half = 0.5 * h;
  w->y_stage.noalias() = y + half * k1;
  EvaluateRhs(system, t + half, w->y_stage, &w->k2, stats);
  w->y_stage.noalias() = y + half * w->k2;
  EvaluateRhs(system, t + half, w->y_stage, &w->k3, stats);
  w->y_stage.noalias() = y + h * w->k3;
  EvaluateRhs(system, t_new, w->y_stage, &w->k4, stats);
  const double sixth = h / 6.0, third = h / 3.0;
  y_new->noalias() = y + sixth * (k1 + w->k4) + third * (w->k2 + w->k3);
  CheckState(system, t_new, *y_new, h, kind);
  EvaluateRhs(system, t_new, *y_new, f_new, stats);
  CheckSlope(system, t_new, *f_new, h, kind);
}

template <class System, class Observer>
IntegratorStats IntegrateRk4(const System& system, double t0, double t1,
                             VectorX<typename System::Scalar>* y, const IntegratorOptions& options,
                             Observer& observer) {
  using T = typename System::Scalar;
  constexpr IntegratorKind kKind = IntegratorKind::kRk4;
  IntegratorStats stats;
  const Eigen::Index n = y->size();
  VectorX<T> ya = *y, yb(n), fa(n), fb(n);
  VectorX<T>*y_cur = &ya, *y_next = &yb, *f_cur = &fa, *f_next = &fb;
  Rk4Work<T> work(n);

  const double h_user_max =
      IsGiven(options.max_step_s) ? options.max_step_s : std::numeric_limits<double>::infinity();
  CheckState(system, t0, *y_cur, 0.0, kKind);
  EvaluateRhs(system, t0, *y_cur, f_cur, &stats);
  CheckSlope(system, t0, *f_cur, 0.0, kKind);

  auto take_step = [&](double t, double t_new) {
    if (stats.steps + stats.rejected_steps >= options.max_steps) {
      ThrowMaxSteps(options.max_steps, t, t0, t1, t_new - t, kKind);
    }
    Rk4Step(system, t, t_new, *y_cur, *f_cur, y_next, f_next, &work, kKind, &stats);
    RecordStep(t_new - t, &stats);
    observer(DenseStep<T>{t, t_new, y_cur, f_cur, y_next, f_next});
    std::swap(y_cur, y_next);
    std::swap(f_cur, f_next);
  };

  double t = t0;
  if (IsGiven(options.step_s)) {
    const double h_max = std::min(options.step_s, h_user_max);
    for (double b : SegmentEnds(system.Breakpoints(), t0, t1)) {
      const double a = t;
      const long count = EqualStepCount(b - a, h_max);
      for (long i = 1; i <= count; ++i) {
        const double t_new = (i == count) ? b : a + (b - a) * (static_cast<double>(i) / count);
        take_step(t, t_new);
        t = t_new;
      }
    }
  } else {
    double h_stable = 0;
    long since_estimate = options.reestimate_every;  // estimate before the first step
    for (double b : SegmentEnds(system.Breakpoints(), t0, t1)) {
      while (t < b) {
        if (since_estimate >= options.reestimate_every) {
          h_stable = StabilityStep(system, t, *y_cur, kRk4StabilityLimit, options.safety);
          since_estimate = 0;
        }
        const double h = StepTowards(t, b, std::min(h_stable, h_user_max));
        const double t_new = Advance(t, h, b);
        take_step(t, t_new);
        t = t_new;
        ++since_estimate;
      }
    }
  }
  *y = *y_cur;
  return stats;
}

}  // namespace internal
}  // namespace cablefit
