// A record of a periodic steady state (fit/experiment.h SteadyState, ModelTime) and the check
// that its model is periodic where it is compared (fit/steady_state_check.h), on the mooring
// template's chain (data/templates/mooring/: Lindahl's chain at a quarter scale, its top on
// a circle of period T = 1.75 s after a one-period ramp). Reference: the model itself. Its
// first period after the ramp is a transient (the chain's mean catenary still settling);
// five periods later it repeats, and the check must tell the two apart, with the tolerance
// kSteadyStateTolerance (0.5% of the data's range) between them. The case simulated to
// 12.25 s at its 0.01 s output, period against period before, RMS over the template
// record's 6.2 N range: 15.7% from 1.75 s, 1.4% from 3.5 s, 0.027% from 5.25 s, 0.0023%
// from 10.5 s. The bounds below (above 1%, below 0.25%) sit well clear of both sides.
#include "fit/steady_state_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fit/experiment.h"
#include "src/cable_system.h"
#include "src/model_sampler.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace steady_state_test {

struct Checked {
  std::vector<SteadyStateCheck> checks;
  std::vector<std::string> warnings;
};

// The template's record compared with the model's period from `from_s` on.
Checked CheckFrom(double from_s) {
  Experiment e = ReadExperimentFile(testing::DataPath("data/templates/mooring/experiment.toml"));
  e.steady_state = SteadyState{e.spec.top.period_s, from_s};
  e.spec.numerics.duration_s = from_s + e.spec.top.period_s;  // as the reader sets it
  const Coefficients<double> c = CaseCoefficients(e.spec);
  std::vector<SampleRequest> requests;
  for (const MeasuredHistory& h : e.histories)
    for (double t : h.time_s) requests.push_back({h.quantity, ModelTime(e.steady_state, t, 0.0)});
  const std::vector<double> model = SampleModel(e.spec, c, requests).value;
  Checked out;
  out.checks = CheckSteadyState(e, c, requests, model);
  out.warnings = SteadyStateWarnings(e, out.checks);
  return out;
}

TEST(SteadyState, TheCheckTellsATransientFromThePeriodicState) {
  const double period = 1.75;
  const Checked transient = CheckFrom(period);  // the period right after the ramp
  ASSERT_EQ(transient.checks.size(), 1u);
  EXPECT_GT(transient.checks[0].rms_change, 2.0 * kSteadyStateTolerance);
  ASSERT_EQ(transient.warnings.size(), 1u);
  EXPECT_NE(transient.warnings[0].find("fairlead tension: the model is not yet periodic at steady_state_from_s = 1.75 s"),
            std::string::npos)
      << transient.warnings[0];

  const Checked settled = CheckFrom(6.0 * period);
  ASSERT_EQ(settled.checks.size(), 1u);
  EXPECT_LT(settled.checks[0].rms_change, 0.5 * kSteadyStateTolerance);
  EXPECT_TRUE(settled.warnings.empty());
}

// Within the first period nothing earlier was simulated: not checked, and said so.
TEST(SteadyState, APeriodWithinTheFirstIsNotChecked) {
  const Checked early = CheckFrom(0.5);
  ASSERT_EQ(early.checks.size(), 1u);
  EXPECT_TRUE(std::isnan(early.checks[0].rms_change));
  ASSERT_EQ(early.warnings.size(), 1u);
  EXPECT_NE(early.warnings[0].find("is within the first period (1.75 s): whether the model is periodic there was not checked"),
            std::string::npos)
      << early.warnings[0];
}

}  // namespace steady_state_test
}  // namespace cablefit
