// The autocorrelation-adjusted intervals (fit/fit.h std_error_autocorrelated): over 40
// draws of AR(1) noise (lag-1 correlation 0.8 between samples, marginal sd 0.02 N) on the
// rubber payout's top tension (tests/payout_experiment.h, the model's own data), the 95%
// interval of EA that assumes independent noise covers the truth far less often than 95%,
// the adjusted one at about 95%. Reference: the coverage a correct 95% interval has, 0.95,
// with the binomial spread of 40 draws, sqrt(0.95 * 0.05 / 40) = 3.4%; allowed: 3 of them.
// When written: 16 of 40 independent-noise intervals covered EA, 36 of 40 adjusted ones.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fit/fit.h"
#include "tests/payout_experiment.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace fit_coverage_test {

using testing::PayoutExperiment;

TEST(AutocorrelatedNoise, AdjustedIntervalsCoverTheTruthAtTheStatedRate) {
  const Coefficients<double> truth = {9.0, 1.35, 0.0, 1.0, 0.5, 0.5};
  constexpr int kDraws = 40;
  constexpr double kRho = 0.8, kSd = 0.02;
  std::mt19937 rng(31);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Experiment clean = PayoutExperiment(truth, 0.0, &rng);
  int naive = 0, adjusted = 0;
  for (int draw = 0; draw < kDraws; ++draw) {
    Experiment e = clean;
    MeasuredHistory& h = e.histories[0];
    double noise = kSd * normal(rng);
    for (double& v : h.value) {
      v += noise;
      noise = kRho * noise + kSd * std::sqrt(1 - kRho * kRho) * normal(rng);
    }
    h.sigma = kSd;
    FitSettings settings;
    settings.threads = 1;
    settings.free = {true, false, false, false, true, false};  // EA and CD
    const FitResult r = Fit({e}, settings);
    const FittedParameter& ea = r.parameters[0];
    ASSERT_EQ(ea.coefficient, "EA");
    ASSERT_TRUE(IsGiven(ea.std_error_autocorrelated)) << "draw " << draw;
    EXPECT_GT(ea.std_error_autocorrelated, ea.std_error);
    naive += ea.ci95_low <= truth.EA && truth.EA <= ea.ci95_high;
    adjusted += ea.ci95_autocorrelated_low <= truth.EA && truth.EA <= ea.ci95_autocorrelated_high;
  }
  const double spread = std::sqrt(0.95 * 0.05 / kDraws);
  EXPECT_GE(adjusted / double(kDraws), 0.95 - 3 * spread) << adjusted << " of " << kDraws;
  EXPECT_LT(naive / double(kDraws), 0.95 - 3 * spread) << naive << " of " << kDraws;
}

}  // namespace fit_coverage_test
}  // namespace cablefit
