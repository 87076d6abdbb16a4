// The model of one experiment sampled at the data times, on a scalar T (double for
// residuals, ceres::Jet<double, K> for residuals and their derivatives with respect to
// up to K of the seven coefficients EA, Cn, Ct, Cm, CD, CLm, friction, as seeded in the Jets). It is
// the simulator's (the fit brings only the Jets): ModelCase is the case it integrates and
// IntegrateModel (src/model_integration.h) the scheme, both also those of `Simulate`, so
// that Simulate(ModelCase(...)) is the fitted curve.
//
// y(t; c) is simulated from the case's initial state, whose own dependence on c enters
// the Jets through the implicit-function sensitivity dy0/dc (src/initial_state.h); the
// explicit integrators carry the Jets, with step sizes from the values only, so the
// derivatives are exact for the discrete scheme. Each sample is the cubic Hermite dense
// output at the requested time; its time derivative (for per-history time shifts) is the
// central difference of the same cubic, which is exact up to O(delta^2 y''') = 1e-8
// relative with delta = 1e-4 of the step.
//
// The definition of SampleModel is in src/model_sampler_impl.h: the double instantiation
// is compiled once (src/model_sampler.cc); the fit's Jet passes include the definition.
#pragma once

#include <vector>

#include "src/cable_system.h"
#include "src/case_spec.h"
#include "src/ode.h"
#include "src/quantity.h"

namespace cablefit {

struct SampleRequest {
  Quantity quantity;
  double time_s;  // model time (data time minus the history's shift)
};

template <typename T>
struct ModelSamples {
  std::vector<T> value;                // one per request, in request order
  std::vector<double> time_derivative;  // d value / dt (of the value part)
  IntegratorStats stats;                // of the run that produced them
};

// The case with the coefficient values c written into it (so that every derived
// quantity and check sees them).
CaseSpec WithCoefficients(CaseSpec spec, const Coefficients<double>& c);

// The case the model of a fit integrates for coefficients c up to model time
// `last_time_s`: the coefficients written in; the smooth compression law's automatic delta
// held at the case's value (it scales with 1/EA, a numerical regularisation that must not
// move with the fitted EA: the Jets hold it, and a moving delta made the residuals
// disagree with them in slack phases); the duration reaching the last sample; and an
// SDIRK3 run on its fixed grid, with the grid's default step written out (1e-3 s). It is
// what fit.json records, so that the fitted curve can be re-simulated from it.
CaseSpec ModelCase(const CaseSpec& spec_in, const Coefficients<double>& c, double last_time_s);

// Whether SampleModel also gives each sample's time derivative: two more model evaluations
// per sample (a fifth of a Lindahl simulation's), which only a time shift's derivative needs.
enum class TimeDerivatives { kWith, kWithout };

// Simulates spec with coefficients c up to the last request and samples every request
// (ModelSamples::time_derivative all 0 without them). T is double or a ceres::Jet whose
// derivative components the caller seeded in the coefficients (fit/experiment_cost.cc: up
// to six at once, or chunks of two or three). Throws InputError / NumericalError as
// Simulate does.
template <typename T>
ModelSamples<T> SampleModel(const CaseSpec& spec_in, const Coefficients<T>& c,
                            const std::vector<SampleRequest>& requests,
                            TimeDerivatives time_derivatives = TimeDerivatives::kWith);

extern template ModelSamples<double> SampleModel(const CaseSpec&, const Coefficients<double>&,
                                                 const std::vector<SampleRequest>&, TimeDerivatives);

}  // namespace cablefit
