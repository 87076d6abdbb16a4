// The periodicity check of a steady-state record (fit/steady_state_check.h).
#include "fit/steady_state_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/error.h"
#include "src/toml_section.h"

namespace cablefit {

std::vector<SteadyStateCheck> CheckSteadyState(const Experiment& e, const Coefficients<double>& c,
                                               const std::vector<SampleRequest>& requests,
                                               const std::vector<double>& model) {
  std::vector<SteadyStateCheck> checks;
  if (!e.steady_state.given()) return checks;
  const double period = e.steady_state.period_s;
  const bool earlier_simulated = e.steady_state.from_s >= period;
  std::vector<double> before;
  if (earlier_simulated) {
    std::vector<SampleRequest> earlier = requests;
    for (SampleRequest& q : earlier) q.time_s -= period;
    CaseSpec to_from = e.spec;  // the period before ends where the compared one begins
    to_from.numerics.duration_s = e.steady_state.from_s;
    before = SampleModel(to_from, c, earlier, TimeDerivatives::kWithout).value;
  }
  size_t offset = 0;
  for (const MeasuredHistory& h : e.histories) {
    SteadyStateCheck check;
    check.label = h.label;
    check.rms_change = std::numeric_limits<double>::quiet_NaN();
    const auto [low, high] = std::minmax_element(h.value.begin(), h.value.end());
    const double range = *high - *low;
    if (earlier_simulated && range > 0) {
      double sum = 0;
      for (size_t i = 0; i < h.time_s.size(); ++i) sum += std::pow(model[offset + i] - before[offset + i], 2);
      check.rms_change = std::sqrt(sum / static_cast<double>(h.time_s.size())) / range;
    }
    offset += h.time_s.size();
    checks.push_back(check);
  }
  return checks;
}

std::vector<std::string> SteadyStateWarnings(const Experiment& e, const std::vector<SteadyStateCheck>& checks) {
  std::vector<std::string> warnings;
  if (!e.steady_state.given()) return warnings;
  const std::string from = FormatDouble(e.steady_state.from_s), period = FormatDouble(e.steady_state.period_s);
  if (e.steady_state.from_s < e.steady_state.period_s) {
    warnings.push_back(e.name + ": steady_state_from_s = " + from + " s is within the first period (" + period +
                       " s): whether the model is periodic there was not checked");
    return warnings;
  }
  for (const SteadyStateCheck& check : checks)
    if (check.rms_change > kSteadyStateTolerance)
      warnings.push_back(e.name + "/" + check.label + ": the model is not yet periodic at steady_state_from_s = " +
                         from + " s: it differs from the period before by " +
                         FormatNumber(100.0 * check.rms_change, 3) +
                         "% of the data's range (RMS); the record is compared with a transient, not the steady "
                         "state: begin the period later");
  return warnings;
}

}  // namespace cablefit
