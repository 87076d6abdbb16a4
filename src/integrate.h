// The entry point of the time integrators: Integrate(system, t0, t1, &y, options,
// observer) advances dy/dt = f(t, y) (a System as described in src/ode.h) from t0 to t1
// with the scheme options.kind, calling observer(const DenseStep<T>&) after every
// accepted step. Header-only and templated on the System and its scalar, so ceres::Jet
// passes through the explicit schemes (the model never includes Ceres).
//
// Schemes (model.md §4; equations, coefficients and sources at the top of each file):
//   kRk4    classical RK4, fixed step (src/integrator_rk4.h)
//   kBs3    Bogacki–Shampine 3(2), FSAL, PI-controlled adaptive (src/integrator_bs3.h);
//           with step_s given, steps of step_s (after a start-up ramp), no error control
//   kAbm4   Adams–Bashforth–Moulton 4 PECE with RK4 start (src/integrator_abm4.h)
//   kSdirk3 Alexander's L-stable SDIRK3, double only (src/integrator_sdirk3.h)
// Without step_s the explicit schemes take their steps from the imaginary-axis
// stability limits, h omega_max = safety * beta: beta = 2.828 (RK4), sqrt(3) (BS3, a
// hard cap on the controller), 0.25 (ABM4; see its file), omega_max =
// system.MaxFrequency(t, y) re-estimated every reestimate_every steps.
//
// Guarantees: observer calls are in time order and the steps cover [t0, t1] without gaps;
// every breakpoint of the system in (t0, t1) is the end of a step (exactly) and multistep
// history restarts there; max_step_s bounds every step. Errors: InputError for bad
// arguments or options (naming the value); NumericalError if the state becomes non-finite
// or exceeds 1e12 in magnitude (naming the time, system.DescribeComponent(i) of the first
// bad component, the step and the scheme), if max_steps steps are attempted, if an
// adaptive step falls below 1e-14 (t1 - t0), or if SDIRK3's Newton fails repeatedly.
// A NumericalError leaves *y at its initial value; no NaN ever reaches *y or the observer.
#pragma once

#include <algorithm>
#include <type_traits>

#include "src/error.h"
#include "src/integrator_abm4.h"
#include "src/integrator_bs3.h"
#include "src/integrator_common.h"
#include "src/integrator_rk4.h"
#include "src/integrator_sdirk3.h"
#include "src/ode.h"

namespace cablefit {

// Integrates y from t0 to t1 in place (see above). Returns the run's statistics:
// accepted and rejected steps, every Rhs call (including those of the starting-step
// estimate, of the dense output and of finite-difference Jacobians), Jacobian
// evaluations, LU factorizations and Newton iterations (SDIRK3), smallest and largest
// accepted step.
template <class System, class Observer>
IntegratorStats Integrate(const System& system, double t0, double t1,
                          VectorX<typename System::Scalar>* y, const IntegratorOptions& options,
                          Observer&& observer) {
  using T = typename System::Scalar;
  if (y == nullptr) throw InputError("Integrate: the state pointer is null");
  internal::ValidateArguments(system, t0, t1, y->size(), options);
  if (t1 == t0) return IntegratorStats{};
  switch (options.kind) {
    case IntegratorKind::kRk4:
      return internal::IntegrateRk4(system, t0, t1, y, options, observer);
    case IntegratorKind::kBs3: {
      if (!IsGiven(options.step_s)) return internal::IntegrateBs3(system, t0, t1, y, options, observer);
      // A given step makes BS3 a fixed-step scheme after a short start-up (the step grows
      // from the initial-step estimate by up to 5x a step): tolerances too loose to reject
      // anything, the step capped at step_s (and, as always, at the stability limit).
      IntegratorOptions fixed = options;
      fixed.rtol = 1e3;
      fixed.atol = 1e3;
      fixed.max_step_s = IsGiven(options.max_step_s) ? std::min(options.max_step_s, options.step_s) : options.step_s;
      return internal::IntegrateBs3(system, t0, t1, y, fixed, observer);
    }
    case IntegratorKind::kAbm4:
      return internal::IntegrateAbm4(system, t0, t1, y, options, observer);
    case IntegratorKind::kSdirk3:
      if constexpr (std::is_same_v<T, double>) {
        return internal::IntegrateSdirk3(system, t0, t1, y, options, observer);
      } else {
        throw InputError(
            "Integrate: sdirk3 needs a double system; use rk4 or bs3 with autodiff scalars");
      }
  }
  throw InputError("Integrate: unknown integrator kind " +
                   std::to_string(static_cast<int>(options.kind)));
}

}  // namespace cablefit
