// The multi-start (fit/multi_start.h): where the starts are drawn (each free coefficient's
// search box, log-scaled where it spans a decade, the first start the case files' values,
// the same points whatever N), and fits from several starts: the best kept, the distinct
// minima listed, and the same numbers on one thread and on two.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/fit.h"
#include "fit/multi_start.h"
#include "fit/parameter_layout.h"
#include "fit/spare_threads.h"
#include "src/error.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace multi_start_test {

Parameter Coefficient(const std::string& name, double start, double lower, double upper = kNotGiven) {
  Parameter p;
  p.coefficient = name;
  p.start = start;
  p.free = true;
  p.bounds = {lower, upper};
  return p;
}

TEST(MultiStart, SearchBoxes) {
  // Both bounds given: the bounds, log-scaled across a decade or more.
  SearchBox box = SearchBoxOf(Coefficient("CD", 0.5, 0.1, 2.0));
  EXPECT_EQ(box.lower, 0.1);
  EXPECT_EQ(box.upper, 2.0);
  EXPECT_TRUE(box.log_scaled);
  box = SearchBoxOf(Coefficient("Cm", 1.0, 0.5, 2.0));
  EXPECT_FALSE(box.log_scaled);
  // An open upper bound: 4x either side of the start, inside the lower bound (16x: log).
  box = SearchBoxOf(Coefficient("EA", 1000.0, 1.0));
  EXPECT_EQ(box.lower, 250.0);
  EXPECT_EQ(box.upper, 4000.0);
  EXPECT_TRUE(box.log_scaled);
  box = SearchBoxOf(Coefficient("Cn", 1.0, 0.5));
  EXPECT_EQ(box.lower, 0.5);
  EXPECT_EQ(box.upper, 4.0);
  // A start of 0 (a drag assumed absent): [0, 0.1], linear.
  box = SearchBoxOf(Coefficient("Ct", 0.0, 0.0));
  EXPECT_EQ(box.lower, 0.0);
  EXPECT_EQ(box.upper, 0.1);
  EXPECT_FALSE(box.log_scaled);
}

TEST(MultiStart, StartsFillTheBoxesAndTheFirstIsTheCaseFiles) {
  Layout layout;
  layout.parameters = {Coefficient("EA", 1000.0, 1.0), Coefficient("Cn", 1.35, 0.0),
                       Coefficient("Ct", 0.0, 0.0), Coefficient("CLm", 0.5, 0.0)};
  layout.parameters[3].free = false;
  Parameter shift = Coefficient("time_shift", 0.02, -0.5, 0.5);
  layout.parameters.push_back(shift);
  const std::vector<Layout> starts = StartLayouts(layout, 16);
  ASSERT_EQ(starts.size(), 16u);
  for (size_t i = 0; i < layout.parameters.size(); ++i) EXPECT_EQ(starts[0].parameters[i].start, layout.parameters[i].start);
  std::set<double> ea;
  for (size_t k = 1; k < starts.size(); ++k) {
    const std::vector<Parameter>& p = starts[k].parameters;
    EXPECT_GE(p[0].start, 250.0);
    EXPECT_LE(p[0].start, 4000.0);
    EXPECT_GE(p[1].start, 1.35 / 4);
    EXPECT_LE(p[1].start, 1.35 * 4);
    EXPECT_GE(p[2].start, 0.0);
    EXPECT_LE(p[2].start, 0.1);
    EXPECT_EQ(p[3].start, 0.5);   // fixed: not sampled
    EXPECT_EQ(p[4].start, 0.02);  // a shift: scanned by each start, not sampled
    ea.insert(p[0].start);
  }
  EXPECT_EQ(ea.size(), 15u);
  // Halton in base 2 on a log scale: point 1 is the box's geometric middle.
  EXPECT_NEAR(starts[1].parameters[0].start, 1000.0, 1e-9);
  // Spread: in each half of the log box about half of the 15 points.
  int low = 0;
  for (double v : ea) low += v < 1000.0;
  EXPECT_GE(low, 6);
  EXPECT_LE(low, 9);
  // The same first points whatever N.
  const std::vector<Layout> fewer = StartLayouts(layout, 4);
  for (size_t k = 0; k < fewer.size(); ++k)
    for (size_t i = 0; i < layout.parameters.size(); ++i)
      EXPECT_EQ(fewer[k].parameters[i].start, starts[k].parameters[i].start);
}

bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// The rubber payout (its top tension; EA, CD free): four starts on one thread and on two
// give the same numbers to the bit, and the result is the best of the starts.
TEST(MultiStart, SameResultOnOneAndTwoThreads) {
  const Experiment e = ReadExperimentFile(testing::DataPath("data/experiments/ward_rubber_payout_synthetic.toml"));
  FitSettings settings;
  settings.free = {true, false, false, false, true, false};
  settings.starts = 4;
  settings.threads = 1;
  ::testing::internal::CaptureStderr();
  const FitResult one = Fit({e}, settings);
  // A failed start is the fit's to report (its warning, below), not Ceres's: no glog
  // "Terminating: Residual and Jacobian evaluation failed." on stderr.
  const std::string ceres_said = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(ceres_said.find("Terminating"), std::string::npos) << ceres_said;
  settings.threads = 2;
  const FitResult two = Fit({e}, settings);
  ASSERT_EQ(one.parameters.size(), two.parameters.size());
  for (size_t i = 0; i < one.parameters.size(); ++i) {
    EXPECT_TRUE(SameBits(one.parameters[i].value, two.parameters[i].value)) << one.parameters[i].name;
    EXPECT_TRUE(SameBits(one.parameters[i].std_error, two.parameters[i].std_error) ||
                (std::isnan(one.parameters[i].std_error) && std::isnan(two.parameters[i].std_error)));
  }
  EXPECT_TRUE(SameBits(one.final_cost, two.final_cost));
  EXPECT_EQ(one.starts, 4);
  ASSERT_EQ(one.minima.size(), two.minima.size());
  ASSERT_FALSE(one.minima.empty());
  int reached = 0;
  for (size_t m = 0; m < one.minima.size(); ++m) {
    EXPECT_EQ(one.minima[m].starts, two.minima[m].starts);
    EXPECT_TRUE(SameBits(one.minima[m].negative_log_likelihood, two.minima[m].negative_log_likelihood));
    reached += static_cast<int>(one.minima[m].starts.size());
    // The best is first: no minimum below it.
    EXPECT_GE(one.minima[m].negative_log_likelihood, one.minima[0].negative_log_likelihood);
  }
  // EA's box reaches down to a quarter of its start, where this rubber cable stretches
  // without bound and the integration diverges: such a start fails, and says so.
  int failed_warnings = 0;
  for (const std::string& w : one.warnings) failed_warnings += w.find(") failed: the model cannot be evaluated") != std::string::npos;
  EXPECT_GE(reached, 3);
  EXPECT_EQ(failed_warnings, reached < 4 ? 1 : 0);
  // Every sigma is given: L is the fit's cost.
  EXPECT_NEAR(one.minima[0].negative_log_likelihood, one.final_cost, 1e-9 * one.final_cost);
  // The minimum's values are the result's.
  for (size_t i = 0; i < one.parameters.size(); ++i) EXPECT_EQ(one.minima[0].values[i], one.parameters[i].value);
}

// Start outcomes from elsewhere (a campaign's start tasks) that do not fit the layout, e.g.
// another fit's, are refused with a message, not read past their end.
TEST(MultiStart, FitFromStartsRefusesOutcomesOfAnotherFit) {
  const Experiment e = ReadExperimentFile(testing::DataPath("data/experiments/ward_rubber_payout_synthetic.toml"));
  FitSettings settings;
  settings.free = {true, false, false, false, true, false, false};
  settings.starts = 2;
  StartOutcome other;
  other.negative_log_likelihood = 1.0;
  other.values = {9.0, 0.5};  // two values: the layout has eight parameters
  EXPECT_THROW(FitFromStarts({e}, settings, {other, other}), InputError);
  EXPECT_THROW(FitFromStarts({e}, settings, {other}), InputError);  // one outcome for two starts
}

// A finished worker's thread (fit/spare_threads.h) is lent to one solve at a time and
// comes back when the loan ends, also after the loan has moved.
TEST(SpareThreads, ALoanTakesOneThreadAndGivesItBack) {
  SpareThreads spare;
  EXPECT_FALSE(spare.Borrow());
  spare.Give();
  {
    SpareThreads::Loan first = spare.Borrow();
    EXPECT_TRUE(first);
    EXPECT_FALSE(spare.Borrow());
    SpareThreads::Loan moved = std::move(first);
    EXPECT_TRUE(moved);
    EXPECT_EQ(spare.spare(), 0);
  }
  EXPECT_EQ(spare.spare(), 1);
  spare.Reset(0);
  EXPECT_FALSE(spare.Borrow());
}

}  // namespace multi_start_test
}  // namespace cablefit
