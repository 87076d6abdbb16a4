// The one choice of time integrator that every run of the model goes through: `simulate`,
// the fit's residuals and Jacobians (src/model_sampler.h), fit.h5 and the report's runs.
// A fixed-step SDIRK3 run (numerics.step_s given) takes the graded fixed grid of
// src/integrator_sdirk3.h with the double model's Jacobian, on double as with Jets, so
// that a fitted curve and its re-simulation are the same numbers; every other scheme
// (including SDIRK3's adaptive driver, without step_s) goes through Integrate.
#pragma once

#include "src/integrate.h"
#include "src/integrator_sdirk3.h"
#include "src/ode.h"

namespace cablefit {

inline IntegratorOptions IntegratorOptionsFor(const NumericsSpec& numerics) {
  IntegratorOptions o;
  o.kind = numerics.integrator;
  o.step_s = numerics.step_s;
  o.safety = numerics.safety;
  o.rtol = numerics.rtol;
  o.atol = numerics.atol;
  return o;
}

// Integrates `model` (scalar double or a Jet) from t0 to t1, `value_model` being the same
// equations on double (the implicit scheme's iteration matrix). Calls observer(DenseStep)
// after every accepted step.
template <class Model, class ValueModel, class Observer>
IntegratorStats IntegrateModel(const Model& model, const ValueModel& value_model, double t0, double t1,
                               VectorX<typename Model::Scalar>* y, const IntegratorOptions& options,
                               Observer&& observer) {
  if (options.kind == IntegratorKind::kSdirk3 && IsGiven(options.step_s))
    return IntegrateSdirk3Grid(model, value_model, t0, t1, y, options, observer);
  return Integrate(model, t0, t1, y, options, observer);
}

}  // namespace cablefit
