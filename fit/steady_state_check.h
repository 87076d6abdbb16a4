// Whether the model of a record declared in periodic steady state (fit/experiment.h,
// SteadyState) is periodic where it is compared: the model one period earlier, y(t - T) at
// every compared model time t, against y(t). For a history with values d_i the measure is
//   RMS_i (y(t_i) - y(t_i - T)) / (max d - min d),
// and above kSteadyStateTolerance the record's transient has not died out by
// steady_state_from_s (or the period is not the response's): the comparison is then with
// a model that is not the steady state the experiment says it is.
#pragma once

#include <string>
#include <vector>

#include "fit/experiment.h"
#include "src/model_sampler.h"

namespace cablefit {

// Half a percent of the data's range: the Lindahl chain's periods at T = 3.5 s differ by
// 2e-5 of it once periodic (docs/mooring.md), its first period after the ramp by ~10%.
inline constexpr double kSteadyStateTolerance = 5e-3;

struct SteadyStateCheck {
  std::string label;        // the history's
  double rms_change = 0.0;  // the measure above (NaN: not checked)
};

// The check for each history of `e` at coefficients c, from the requests and model values
// its cost gave (fit/experiment_cost.h ModelValues, in history order): one more simulation,
// to steady_state_from_s. Empty for a record without a steady state. Where from_s is less
// than a period (possible only for an experiment built in code: the reader refuses it),
// nothing earlier was simulated: NaN. Throws as SampleModel does.
std::vector<SteadyStateCheck> CheckSteadyState(const Experiment& e, const Coefficients<double>& c,
                                               const std::vector<SampleRequest>& requests,
                                               const std::vector<double>& model);

// The fit's warnings for those checks (one per history beyond the tolerance, or one for a
// steady state that begins within the first period).
std::vector<std::string> SteadyStateWarnings(const Experiment& e, const std::vector<SteadyStateCheck>& checks);

}  // namespace cablefit
