// A fit whose cost is multimodal in a coefficient (issue 13): the Meggitt buoy's anchor
// tension rings in axial modes whose frequency goes as sqrt(EA) (tests/ringing_buoy.h:
// made by the model itself with the case's coefficients, with noise), so a local solve
// started at 3 times the true EA locks onto a wrong phase. The reference is those
// coefficients. One start from EA = 3000 N ends in a local minimum
// the goodness-of-fit check rejects; eight starts find the truth within 3 standard errors,
// list the wrong minimum among the distinct ones, and pass the check. With a sigma that
// makes the two minima statistically alike, the fit warns of the second.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fit/fit.h"
#include "tests/ringing_buoy.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace multi_start_fit_test {

// The ringing buoy (tests/ringing_buoy.h) on the model's clock, EA started at `start_ea`.
Experiment RingingBuoy(double start_ea) {
  Experiment e = testing::RingingBuoy(0.0, 5);
  e.spec.cable.EA_N = start_ea;
  return e;
}

const FittedParameter& Find(const FitResult& r, const std::string& coefficient) {
  for (const FittedParameter& p : r.parameters)
    if (p.coefficient == coefficient) return p;
  throw std::runtime_error("no parameter " + coefficient);
}

TEST(MultiStartFit, FindsTheMinimumOneStartMisses) {
  const double true_ea = testing::RingingBuoy(0.0, 5).spec.cable.EA_N;  // the case file's
  const Experiment e = RingingBuoy(3000.0);
  FitSettings settings;
  settings.free = {true, false, false, false, true, false};  // EA and CD
  settings.threads = 2;
  const FitResult one = Fit({e}, settings);
  EXPECT_GT(std::fabs(Find(one, "EA").value - true_ea), 100.0) << Find(one, "EA").value;
  EXPECT_FALSE(one.goodness.Passed());

  settings.starts = 8;
  const FitResult eight = Fit({e}, settings);
  const FittedParameter& ea = Find(eight, "EA");
  EXPECT_NEAR(ea.value, true_ea, 3 * ea.std_error) << ea.std_error;
  EXPECT_TRUE(eight.goodness.Passed());
  EXPECT_LT(eight.final_cost, one.final_cost / 5);
  // The one start's minimum is among the distinct ones, above the best.
  ASSERT_GE(eight.minima.size(), 2u);
  bool listed = false;
  for (const LocalMinimum& m : eight.minima)
    for (int s : m.starts) listed = listed || (s == 1 && m.negative_log_likelihood > eight.minima[0].negative_log_likelihood);
  EXPECT_TRUE(listed) << "start 1 (the case file's values) should end in a worse minimum";
}

// The same data with a stated sigma 30 times the noise's: the wrong phase's minimum is then
// within chi-square 3.84 of the truth's (the costs scale as 1 / sigma^2), and the fit says
// that the data do not single out one set of coefficients.
TEST(MultiStartFit, WarnsWhenASecondMinimumFitsAlmostAsWell) {
  Experiment e = RingingBuoy(3000.0);
  e.histories[0].sigma *= 30;
  FitSettings settings;
  settings.free = {true, false, false, false, true, false};  // EA and CD
  settings.threads = 2;
  settings.starts = 4;
  const FitResult r = Fit({e}, settings);
  ASSERT_GE(r.minima.size(), 2u);
  const double delta = 2 * (r.minima[1].negative_log_likelihood - r.minima[0].negative_log_likelihood);
  EXPECT_LT(delta, 3.84);
  int warned = 0;
  for (const std::string& w : r.warnings) warned += w.find("a second minimum, reached from start") != std::string::npos;
  EXPECT_GE(warned, 1);
}

}  // namespace multi_start_fit_test
}  // namespace cablefit
