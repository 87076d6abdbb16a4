// The non-template parts of the model sampler (src/model_sampler.h) and its double
// instantiation, compiled once for the fit's residuals, fit.h5, the report and the tests.
#include "src/model_sampler_impl.h"

#include <algorithm>

#include "src/integrator_sdirk3.h"

namespace cablefit {

// The case with the coefficient values c written into it (so that every derived
// quantity and check sees them).
CaseSpec WithCoefficients(CaseSpec spec, const Coefficients<double>& c) {
  spec.cable.EA_N = c.EA;
  spec.cable.Cn = c.Cn;
  spec.cable.Ct = c.Ct;
  spec.cable.Cm = c.Cm;
  spec.sphere.CD = c.CD;
  spec.sphere.CLm = c.CLm;
  spec.seabed.friction = c.friction;
  return spec;
}

// The case the model of a fit integrates for coefficients c up to model time
// `last_time_s`: the coefficients written in; the smooth compression law's automatic delta
// held at the case's value (it scales with 1/EA, a numerical regularisation that must not
// move with the fitted EA: the Jets hold it, and a moving delta made the residuals
// disagree with them in slack phases); the duration reaching the last sample; and an
// SDIRK3 run on its fixed grid, with the grid's default step written out (1e-3 s). It is
// what fit.json records, so that the fitted curve can be re-simulated from it.
CaseSpec ModelCase(const CaseSpec& spec_in, const Coefficients<double>& c, double last_time_s) {
  CaseSpec spec = WithCoefficients(spec_in, c);
  if (spec.model.compression == Compression::kSmooth && !IsGiven(spec.model.smooth_strain_scale))
    spec.model.smooth_strain_scale = MakeCableSystem(spec_in).smooth_delta;
  spec.numerics.duration_s = std::max(spec.numerics.duration_s, last_time_s);
  if (spec.numerics.integrator == IntegratorKind::kSdirk3 && !IsGiven(spec.numerics.step_s))
    spec.numerics.step_s = internal::kSdirk3DefaultStep;
  return spec;
}

template ModelSamples<double> SampleModel(const CaseSpec&, const Coefficients<double>&,
                                          const std::vector<SampleRequest>&, TimeDerivatives);

}  // namespace cablefit
