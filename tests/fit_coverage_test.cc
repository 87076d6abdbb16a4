// The autocorrelation-adjusted intervals (fit/fit.h std_error_autocorrelated): over 40
// draws of AR(1) noise (lag-1 correlation 0.8 between samples, marginal sd 0.02 N) on the
// rubber payout's top tension (tests/payout_experiment.h, the model's own data), the 95%
// interval of EA that assumes independent noise covers the truth far less often than 95%,
// the adjusted one at about 95%. Reference: the coverage a correct 95% interval has, 0.95,
// with the binomial spread of 40 draws, sqrt(0.95 * 0.05 / 40) = 3.4%; allowed: 3 of them.
// When written: 16 of 40 independent-noise intervals covered EA, 36 of 40 adjusted ones.
// (The second test: independent noise, below.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "fit/experiment.h"
#include "fit/fit.h"
#include "tests/payout_experiment.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace fit_coverage_test {

using testing::PayoutExperiment;

// The payout's clean top tension plus AR(1) noise of lag-1 correlation rho and marginal
// sd `sd` (the sigma it states); rho 0: independent noise.
Experiment WithAr1Noise(const Experiment& clean, double rho, double sd, std::mt19937* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Experiment e = clean;
  MeasuredHistory& h = e.histories[0];
  double noise = sd * normal(*rng);
  for (double& v : h.value) {
    v += noise;
    noise = rho * noise + sd * std::sqrt(1 - rho * rho) * normal(*rng);
  }
  h.sigma = sd;
  return e;
}

// The payout's coefficients, and the number of noise draws of each test.
const Coefficients<double> truth = {9.0, 1.35, 0.0, 1.0, 0.5, 0.5};
constexpr int kDraws = 40;

// EA and CD free.
FitSettings EaAndCd(int threads) {
  FitSettings settings;
  settings.threads = threads;
  settings.free = {true, false, false, false, true, false};
  return settings;
}

TEST(AutocorrelatedNoise, AdjustedIntervalsCoverTheTruthAtTheStatedRate) {
  constexpr double kRho = 0.8, kSd = 0.02;
  std::mt19937 rng(31);
  const Experiment clean = PayoutExperiment(truth, 0.0, &rng);
  int naive = 0, adjusted = 0;
  for (int draw = 0; draw < kDraws; ++draw) {
    const FitResult r = Fit({WithAr1Noise(clean, kRho, kSd, &rng)}, EaAndCd(1));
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

// The moving-block bootstrap's intervals (fit/bootstrap.h) on AR(1) noise of lag-1
// correlation 0.5 (marginal sd 0.02 N, the stated sigma): over 40 draws, its 95% percentile
// interval of EA covers the truth at 95% within 3 binomial spreads (the reference as
// above), where the interval that assumes independent noise does not. 40 replicates a
// draw (1600 refits of this ~25 ms fit): the quantiles are rough, which widens the spread
// of the coverage, not its mean. At correlation 0.8 on these 120 samples (about 13
// independent stretches) the block bootstrap covered 33 of 40 (100 replicates each): the
// residuals of a fit have lost the noise's low frequencies to the fitted parameters, and
// too few blocks remain to bring them back; the AR(1)-adjusted covariance (the first test)
// is the one to use there. When written: 34 of 40 bootstrap intervals covered EA (near
// the allowed 3 spreads: the block bootstrap runs a little narrow on 120 samples), 31 of 40
// independent-noise ones.
TEST(AutocorrelatedNoise, BlockBootstrapIntervalsCoverTheTruthAtTheStatedRate) {
  constexpr double kRho = 0.5, kSd = 0.02;
  std::mt19937 rng(53);
  const Experiment clean = PayoutExperiment(truth, 0.0, &rng);
  int covered = 0, naive = 0;
  for (int draw = 0; draw < kDraws; ++draw) {
    FitSettings settings = EaAndCd(2);
    settings.bootstrap = 40;
    const FitResult r = Fit({WithAr1Noise(clean, kRho, kSd, &rng)}, settings);
    const FittedParameter& ea = r.parameters[0];
    ASSERT_TRUE(IsGiven(ea.ci95_bootstrap_low)) << "draw " << draw;
    EXPECT_LT(r.bootstrap_failed, 10);
    covered += ea.ci95_bootstrap_low <= truth.EA && truth.EA <= ea.ci95_bootstrap_high;
    naive += ea.ci95_low <= truth.EA && truth.EA <= ea.ci95_high;
  }
  const double spread = std::sqrt(0.95 * 0.05 / kDraws);
  EXPECT_GE(covered / double(kDraws), 0.95 - 3 * spread) << covered << " of " << kDraws;
  EXPECT_LT(naive / double(kDraws), 0.95 - 3 * spread) << naive << " of " << kDraws;
  std::printf("bootstrap intervals covered EA in %d of %d draws, independent-noise ones in %d\n", covered, kDraws, naive);
}

// The covariance and profile-likelihood intervals on independent noise: over 40 draws of
// white Gaussian noise (sd 0.02 N, given) on the same top tension, the 95% intervals of EA
// and CD, value +- 1.96 standard errors and the profile's (fit/profile_likelihood.h), each
// cover the truth at 95% within 3 binomial spreads (the reference as above); and since this
// cost is close to quadratic, the two kinds of interval agree to a tenth of the half-width.
TEST(IndependentNoise, CovarianceAndProfileIntervalsCoverTheTruthAtTheStatedRate) {
  constexpr double kSd = 0.02;
  std::mt19937 rng(47);
  const Experiment clean = PayoutExperiment(truth, 0.0, &rng);
  const double true_values[] = {truth.EA, truth.CD};
  int covariance[2] = {0, 0}, profile[2] = {0, 0};
  for (int draw = 0; draw < kDraws; ++draw) {
    FitSettings settings = EaAndCd(1);
    settings.profile = true;
    const FitResult r = Fit({WithAr1Noise(clean, 0.0, kSd, &rng)}, settings);
    for (int k = 0; k < 2; ++k) {
      const FittedParameter& p = r.parameters[k == 0 ? 0 : 4];
      ASSERT_TRUE(IsGiven(p.ci95_profile_low) && IsGiven(p.ci95_profile_high)) << p.name << " draw " << draw;
      const double half = 1.96 * p.std_error;
      EXPECT_NEAR(p.ci95_profile_low, p.value - half, 0.1 * half) << p.name;
      EXPECT_NEAR(p.ci95_profile_high, p.value + half, 0.1 * half) << p.name;
      covariance[k] += p.ci95_low <= true_values[k] && true_values[k] <= p.ci95_high;
      profile[k] += p.ci95_profile_low <= true_values[k] && true_values[k] <= p.ci95_profile_high;
    }
  }
  const double spread = std::sqrt(0.95 * 0.05 / kDraws);
  for (int k = 0; k < 2; ++k) {
    EXPECT_GE(covariance[k] / double(kDraws), 0.95 - 3 * spread) << covariance[k] << " of " << kDraws;
    EXPECT_GE(profile[k] / double(kDraws), 0.95 - 3 * spread) << profile[k] << " of " << kDraws;
  }
  std::printf("covariance intervals covered EA, CD in %d, %d of %d draws; profile ones in %d, %d\n", covariance[0],
              covariance[1], kDraws, profile[0], profile[1]);
}

// Without --profile, a profile-likelihood interval is formed exactly where the covariance
// one is flagged: on the bundled synthetic buoy set (its default free set) Ct's standard
// error exceeds its value and its covariance interval is cut at 0, so Ct gets one, which
// reaches down to that bound; EA and Cn, well determined, get none.
TEST(ProfileLikelihood, AutomaticWhereTheCovarianceIsFlagged) {
  const Experiment e =
      ReadExperimentFile(testing::DataPath("data/experiments/meggitt_nylon_buoy_relaxation_synthetic.toml"));
  FitSettings settings;
  settings.threads = 2;
  const FitResult r = Fit({e}, settings);
  for (const FittedParameter& p : r.parameters) {
    if (p.coefficient == "Ct") {
      ASSERT_GT(p.std_error, p.value);
      EXPECT_EQ(p.ci95_profile_low, 0.0);  // the bound
      EXPECT_GT(p.ci95_profile_high, p.value);
    } else if (p.coefficient == "EA" || p.coefficient == "Cn") {
      EXPECT_FALSE(IsGiven(p.ci95_profile_low)) << p.name;
      EXPECT_FALSE(IsGiven(p.ci95_profile_high)) << p.name;
    }
  }
}

}  // namespace fit_coverage_test
}  // namespace cablefit
