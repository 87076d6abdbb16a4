// The identifiability pre-check (fit/identifiability_check.h): at the case file's values of
// the rubber payout, the standard errors it predicts for EA and CD are those the fit then
// reports at its optimum, within a factor 1.5 (the reference: Fit() on the same data; the
// case file's EA 9 N and CD 0.5 are 6% and 12% from the optimum's, so the sensitivities
// differ by about that much, and the factor allows several times it); and Cn, which
// cannot matter in a payout (every motion is along the cable, the case file says), is
// named as not determined.
#include <gtest/gtest.h>

#include "fit/experiment.h"
#include "fit/fit.h"
#include "fit/identifiability_check.h"
#include "tests/test_support.h"

namespace cablefit {
namespace identifiability_check_test {

TEST(IdentifiabilityCheck, PredictsTheFitsStandardErrorsAndNamesWhatTheDataCannotSee) {
  const Experiment payout = ReadExperimentFile(testing::DataPath("data/experiments/ward_rubber_payout_synthetic.toml"));
  FitSettings settings;
  settings.free = {true, false, false, false, true, false, false};  // EA, CD
  const IdentifiabilityCheck check = CheckIdentifiability({payout}, settings);
  ASSERT_EQ(check.parameters.size(), 2u);
  const FitResult fit = Fit({payout}, settings);
  for (const PlannedParameter& p : check.parameters) {
    const int k = p.coefficient == "EA" ? 0 : 4;
    ASSERT_EQ(fit.parameters[k].coefficient, p.coefficient);
    EXPECT_TRUE(p.identifiable) << p.name;
    EXPECT_GT(p.std_error, fit.parameters[k].std_error / 1.5) << p.name;
    EXPECT_LT(p.std_error, fit.parameters[k].std_error * 1.5) << p.name;
    EXPECT_NE(p.verdict.find("well determined"), std::string::npos) << p.verdict;
  }

  settings.free = {true, true, false, false, true, false, false};  // and Cn
  const IdentifiabilityCheck with_cn = CheckIdentifiability({payout}, settings);
  ASSERT_EQ(with_cn.parameters.size(), 3u);
  EXPECT_EQ(with_cn.parameters[1].coefficient, "Cn");
  EXPECT_FALSE(with_cn.parameters[1].identifiable);
  EXPECT_EQ(with_cn.parameters[1].verdict, "not determined by these data");
  EXPECT_TRUE(with_cn.parameters[0].identifiable);
  const std::string table = FormatIdentifiabilityCheck(with_cn);
  EXPECT_NE(table.find("not determined by these data"), std::string::npos) << table;
}

// Without a sigma the errors are at 1% of the history's range, a scale the data do not
// give: the note says so and every verdict is qualified by it; with one, none is.
TEST(IdentifiabilityCheck, AVerdictAtAnAssumedSigmaSaysSo) {
  Experiment payout = ReadExperimentFile(testing::DataPath("data/experiments/ward_rubber_payout_synthetic.toml"));
  FitSettings settings;
  settings.free = {true, false, false, false, true, false, false};  // EA, CD
  for (const PlannedParameter& p : CheckIdentifiability({payout}, settings).parameters)
    EXPECT_EQ(p.verdict.find("assumed"), std::string::npos) << p.verdict;
  for (MeasuredHistory& h : payout.histories) h.sigma = kNotGiven;
  const IdentifiabilityCheck check = CheckIdentifiability({payout}, settings);
  ASSERT_EQ(check.parameters.size(), 2u);
  for (const PlannedParameter& p : check.parameters)
    EXPECT_NE(p.verdict.find("determined (+- "), std::string::npos) << p.verdict;
  for (const PlannedParameter& p : check.parameters)
    EXPECT_NE(p.verdict.find(", at the assumed sigma"), std::string::npos) << p.verdict;
  ASSERT_FALSE(check.notes.empty());
  EXPECT_NE(check.notes[0].find("taken as 1% of its range"), std::string::npos) << check.notes[0];
}

TEST(IdentifiabilityCheck, VerdictsFollowTheRelativeError) {
  PlannedParameter p;
  p.identifiable = true;
  p.std_error = 1.0;
  p.relative = 0.05;
  EXPECT_EQ(DeterminationVerdict(p), "well determined (+- 5%)");
  p.relative = 0.3;
  EXPECT_EQ(DeterminationVerdict(p), "roughly determined (+- 30%)");
  p.relative = 2.0;
  EXPECT_EQ(DeterminationVerdict(p), "poorly determined (+- 200%)");
  p.relative = 17.09;
  EXPECT_EQ(DeterminationVerdict(p), "poorly determined (+- 1709%)");
  p.at_bound = true;
  EXPECT_EQ(DeterminationVerdict(p).rfind("starts on its bound", 0), 0u);
}

}  // namespace identifiability_check_test
}  // namespace cablefit
