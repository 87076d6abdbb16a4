// The fit's goodness-of-fit checks (fit/goodness_of_fit.h, fit/chi_square.h):
//   * the chi-square tails against closed forms (nu = 1: erf; nu = 2: exp) to round-off,
//     and against the printed table of A&S Table 26.8 / the NIST e-Handbook (1.3.6.7.4) to
//     its digits;
//   * the lag-1 autocorrelation of white noise and of AR(1) noise;
//   * on fits of data the model itself made (the rubber payout, tests/payout_experiment.h):
//     a correct fit warns of nothing, and each misfit of issue 13 gives its warning: a
//     wrong fixed time shift (residuals too large), a sigma 1000 times the noise (too
//     small, naming the unit), three samples for five free coefficients.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "fit/chi_square.h"
#include "fit/fit.h"
#include "fit/fit_output.h"
#include "fit/goodness_of_fit.h"
#include "tests/payout_experiment.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace goodness_of_fit_test {

using testing::PayoutExperiment;

TEST(ChiSquare, TailsMatchTheClosedFormsForOneAndTwoDegreesOfFreedom) {
  for (double x : {1e-6, 0.1, 1.0, 3.0, 10.0, 40.0}) {
    // nu = 2: P(X <= x) = 1 - exp(-x/2); nu = 1: P(X <= x) = erf(sqrt(x/2)).
    EXPECT_NEAR(ChiSquareLowerTail(x, 2), -std::expm1(-x / 2), 1e-14) << x;
    EXPECT_NEAR(ChiSquareUpperTail(x, 2) / std::exp(-x / 2), 1.0, 1e-13) << x;
    EXPECT_NEAR(ChiSquareLowerTail(x, 1), std::erf(std::sqrt(x / 2)), 1e-14) << x;
    EXPECT_NEAR(ChiSquareUpperTail(x, 1) / std::erfc(std::sqrt(x / 2)), 1.0, 1e-12) << x;
  }
  // A far tail is computed directly, not as 1 - P: exp(-500) = 7.1e-218.
  EXPECT_NEAR(ChiSquareUpperTail(1000, 2) / std::exp(-500.0), 1.0, 1e-12);
  EXPECT_EQ(ChiSquareLowerTail(0, 3), 0.0);
  EXPECT_EQ(ChiSquareUpperTail(0, 3), 1.0);
}

TEST(ChiSquare, TailsMatchThePrintedCriticalValues) {
  // Critical values to 3 decimals (NIST e-Handbook 1.3.6.7.4): rounding moves x by up
  // to 0.0005, the tail by up to pdf(x) * 0.0005; allowed: twice that.
  struct Row {
    double nu, x, lower;
  } rows[] = {{1, 3.841, 0.95}, {10, 18.307, 0.95}, {10, 2.558, 0.01}, {100, 149.449, 0.999}, {100, 61.918, 0.001}};
  for (const Row& r : rows) {
    const double rounding = 0.0005;
    const double twice = ChiSquareLowerTail(r.x + rounding, r.nu) - ChiSquareLowerTail(r.x - rounding, r.nu);
    EXPECT_NEAR(ChiSquareLowerTail(r.x, r.nu), r.lower, twice) << r.nu << " " << r.x;
    EXPECT_NEAR(ChiSquareLowerTail(r.x, r.nu) + ChiSquareUpperTail(r.x, r.nu), 1.0, 1e-14);
  }
  EXPECT_THROW(ChiSquareLowerTail(1, 0), std::invalid_argument);
  EXPECT_THROW(ChiSquareUpperTail(-1, 3), std::invalid_argument);
  EXPECT_THROW(ChiSquareUpperTail(NAN, 3), std::invalid_argument);
}

TEST(Autocorrelation, WhiteNoiseNearZeroAndAr1NearItsCoefficient) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 4000;
  std::vector<double> white(n), ar1(n);
  double previous = 0;
  for (int i = 0; i < n; ++i) {
    white[i] = normal(rng);
    previous = 0.9 * previous + std::sqrt(1 - 0.81) * normal(rng);
    ar1[i] = previous;
  }
  // The estimate's standard deviation: 1/sqrt(n) for white noise, sqrt((1 - phi^2)/n)
  // (0.007) for AR(1); 4 of them.
  EXPECT_LT(std::fabs(AssessHistory(white, n - 1.0, true).lag1_autocorrelation), 4 / std::sqrt(n));
  EXPECT_NEAR(AssessHistory(ar1, n - 1.0, true).lag1_autocorrelation, 0.9, 4 * std::sqrt(0.19 / n));
  // An estimated sigma is not tested; the autocorrelation still is.
  const HistoryGoodness estimated = AssessHistory(white, n - 1.0, false);
  EXPECT_FALSE(estimated.tested);
  EXPECT_TRUE(std::isnan(estimated.chi_square));
  EXPECT_FALSE(std::isnan(estimated.lag1_autocorrelation));
}

// The payout's truth; fits free EA, Ct, CD (Cn and Cm are not identifiable in a vertical
// test, CLm fixed by default).
const Coefficients<double> kTruth = {9.0, 1.35, 0.0, 1.0, 0.5, 0.5};

FitResult FitPayout(const Experiment& e) {
  FitSettings settings;
  settings.threads = 1;
  settings.free = {true, false, true, false, true, false};
  return Fit({e}, settings);
}

bool Warns(const FitResult& r, const std::string& text) {
  for (const std::string& w : r.warnings)
    if (w.find("goodness of fit: ") == 0 && w.find(text) != std::string::npos) return true;
  return false;
}

std::string AllWarnings(const FitResult& r) {
  std::string all;
  for (const std::string& w : r.warnings) all += w + "\n";
  return all;
}

TEST(GoodnessOfFit, ACorrectFitWarnsOfNothing) {
  std::mt19937 rng(11);
  const FitResult r = FitPayout(PayoutExperiment(kTruth, 0.02, &rng));
  EXPECT_TRUE(r.goodness.Passed()) << AllWarnings(r);
  ASSERT_EQ(r.goodness.tested_histories, 1);
  EXPECT_NEAR(r.goodness.dof, 120 - 3, 1e-12);  // 120 samples, 3 free parameters
  EXPECT_GT(r.goodness.upper_tail, kGoodnessTail);
  EXPECT_GT(r.goodness.lower_tail, kGoodnessTail);
  EXPECT_EQ(r.goodness.warnings.size(), 0u);
}

TEST(GoodnessOfFit, AWrongFixedTimeShiftLeavesResidualsTooLarge) {
  std::mt19937 rng(12);
  // The data's clock runs 0.05 s ahead; the fit holds the shift at 0. With noise of
  // 0.005 N the misfit dominates the residuals, which makes them autocorrelated too (at
  // 0.02 N the same shift leaves 1.25 sigma RMS, lag-1 correlation ~0.36: the chi-square
  // test still fails, at P = 5e-5).
  const FitResult r = FitPayout(PayoutExperiment(kTruth, 0.005, &rng, 0.05));
  EXPECT_TRUE(Warns(r, "far more than noise of the stated sigma 0.005 N")) << AllWarnings(r);
  EXPECT_TRUE(Warns(r, "strongly autocorrelated")) << AllWarnings(r);
  EXPECT_FALSE(r.goodness.Passed());
  EXPECT_LT(r.goodness.upper_tail, kGoodnessTail);
}

TEST(GoodnessOfFit, ASigmaFarAboveTheNoiseNamesTheUnit) {
  std::mt19937 rng(13);
  Experiment e = PayoutExperiment(kTruth, 0.02, &rng);
  e.histories[0].sigma = 20.0;  // 0.02 N written as if it were in mN
  const FitResult r = FitPayout(e);
  EXPECT_TRUE(Warns(r, "far less than noise of the stated sigma 20 N")) << AllWarnings(r);
  EXPECT_TRUE(Warns(r, "was it given in another unit?")) << AllWarnings(r);
  EXPECT_LT(r.goodness.lower_tail, kGoodnessTail);
}

TEST(GoodnessOfFit, FewerSamplesThanFreeParameters) {
  std::mt19937 rng(14);
  Experiment e = PayoutExperiment(kTruth, 0.02, &rng);
  MeasuredHistory& h = e.histories[0];
  h.time_s = {h.time_s[30], h.time_s[60], h.time_s[90]};
  h.value = {h.value[30], h.value[60], h.value[90]};
  FitSettings settings;
  settings.threads = 1;
  settings.free = {true, false, true, true, true, true};
  const FitResult r = Fit({e}, settings);
  EXPECT_TRUE(Warns(r, "3 samples for 5 free parameters")) << AllWarnings(r);
  EXPECT_EQ(r.goodness.tested_histories, 0);  // no degree of freedom left to test
}

// The printed table gives the autocorrelation-allowing error where the fit formed one
// (marked *), and the independent-noise one below it: a 1 kHz record's would otherwise be
// printed as if its samples were independent (reference: the values put in).
TEST(FitSummary, PrintsTheErrorsThatAllowForAutocorrelation) {
  FitResult r;
  FittedParameter p;
  p.name = "Cn [chain]";
  p.coefficient = "Cn";
  p.unit = "1";
  p.free = true;
  p.start = 2.5;
  p.value = 2.25;
  p.std_error = 0.0042;
  p.ci95_low = 2.242;
  p.ci95_high = 2.258;
  p.std_error_autocorrelated = 0.15;
  p.ci95_autocorrelated_low = 1.95;
  p.ci95_autocorrelated_high = 2.55;
  r.parameters.push_back(p);
  const std::string text = FormatFitSummary(r);
  EXPECT_NE(text.find("0.15*"), std::string::npos) << text;
  EXPECT_NE(text.find("[1.95, 2.55]*"), std::string::npos) << text;
  EXPECT_NE(text.find("assuming independent noise instead:\n      Cn [chain]: std error 0.0042, 95% interval [2.242, 2.258]\n"),
            std::string::npos)
      << text;
  r.parameters[0].std_error_autocorrelated = kNotGiven;
  const std::string plain = FormatFitSummary(r);
  EXPECT_NE(plain.find("[2.242, 2.258]"), std::string::npos) << plain;
  EXPECT_EQ(plain.find('*'), std::string::npos) << plain;
}

}  // namespace goodness_of_fit_test
}  // namespace cablefit
