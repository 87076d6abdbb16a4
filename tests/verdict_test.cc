// The verdict against a tolerance (reports/verdict.h) and the overview's handbook relation
// (reports/report_overview.h). References: the formulas of verdict.h worked by hand for
// chosen e, n and N; and a seeded Monte Carlo of white noise around a known model error,
// where the verdict must be wrong no more often than its 95% bounds allow.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "reports/report_overview.h"
#include "reports/tolerance.h"
#include "reports/verdict.h"
#include "src/error.h"

namespace cablefit {
namespace {

VerdictInputs Inputs(double rms, double sigma, size_t samples, bool estimated = false) {
  VerdictInputs in;
  in.rms_at_samples = rms;
  in.amplitude_reference = 1.0;
  in.reference_name = "data's range 1 N";
  in.sigma = sigma;
  in.sigma_estimated = estimated;
  in.samples = samples;
  return in;
}

// Spread of the mean square, verdict.h: s = 1.96 sqrt((2 n^4 + 4 b^2 n^2) / N_eff).
double Spread(double n, double b, double samples) {
  return 1.96 * std::sqrt((2 * std::pow(n, 4) + 4 * b * b * n * n) / samples);
}

// A model error b with noise n = 0.1 gives e = sqrt(b^2 + n^2). By hand, tolerance 0.05:
// N = 10000: b = 0.03 has s = 3.3e-4 and b_hi = sqrt(9e-4 + s) = 0.0351 (within), b = 0.08
// has b_lo = 0.0779 (outside); N = 100: b = 0.03 has s = 3.3e-3, b_lo = 0, b_hi = 0.064
// (undetermined).
TEST(Verdict, TheNoiseIsTakenOffWithItsOwnUncertainty) {
  const double n = 0.1;
  auto e = [&](double b) { return std::sqrt(b * b + n * n); };
  const Verdict small = JudgeHistory(Inputs(e(0.03), n, 10000), 0.05);
  EXPECT_EQ(small.kind, VerdictKind::kWithin) << small.reason;
  EXPECT_NEAR(small.beyond_noise, 0.03, 1e-12);
  EXPECT_NEAR(small.beyond_noise_high, std::sqrt(9e-4 + Spread(n, 0.03, 10000)), 1e-12);
  EXPECT_NEAR(small.noise, 0.1, 1e-15);
  const Verdict large = JudgeHistory(Inputs(e(0.08), n, 10000), 0.05);
  EXPECT_EQ(large.kind, VerdictKind::kOutside) << large.reason;
  EXPECT_NEAR(large.beyond_noise_low, std::sqrt(6.4e-3 - Spread(n, 0.08, 10000)), 1e-12);
  const Verdict few = JudgeHistory(Inputs(e(0.03), n, 100), 0.05);
  EXPECT_EQ(few.kind, VerdictKind::kUndetermined) << few.reason;
  EXPECT_EQ(few.beyond_noise_low, 0.0);
  EXPECT_NEAR(few.beyond_noise_high, std::sqrt(9e-4 + Spread(n, 0.03, 100)), 1e-12);
  EXPECT_NE(few.reason.find("cannot tell"), std::string::npos) << few.reason;
  // Autocorrelated noise has fewer independent samples: rho 0.98 leaves N_eff = 10000 x
  // 0.02 / 1.98 = 101 of 10000, and the small error is undetermined again.
  VerdictInputs correlated = Inputs(e(0.03), n, 10000);
  correlated.noise_autocorrelation = 0.98;
  EXPECT_EQ(JudgeHistory(correlated, 0.05).kind, VerdictKind::kUndetermined);
}

// A fitted model's residuals keep nu_h / N of the noise's variance (its free parameters took
// the rest). With n = 0.1, b = 0.05 and 20 of 100 degrees of freedom taken, e^2 = b^2 + 0.8
// n^2 = 0.0105: taking n^2 off whole would leave b = sqrt(0.0005) = 0.0224, less than half
// the model's error; taking off 0.8 n^2 gives b back exactly.
TEST(Verdict, AFittedModelsResidualsKeepOnlyTheirDegreesOfFreedomOfTheNoise) {
  VerdictInputs in = Inputs(std::sqrt(0.0105), 0.1, 100);
  EXPECT_NEAR(JudgeHistory(in, 0.05).beyond_noise, std::sqrt(0.0005), 1e-12);
  in.noise_share = 0.8;
  EXPECT_NEAR(JudgeHistory(in, 0.05).beyond_noise, 0.05, 1e-12);
}

TEST(Verdict, WithoutAGivenSigmaTheErrorIsJudgedAsItIs) {
  EXPECT_EQ(JudgeHistory(Inputs(0.04, NAN, 100), 0.05).kind, VerdictKind::kWithin);
  const Verdict none = JudgeHistory(Inputs(0.06, NAN, 100), 0.05);
  EXPECT_EQ(none.kind, VerdictKind::kOutside);
  EXPECT_NE(none.reason.find("No sigma is given"), std::string::npos) << none.reason;
  EXPECT_TRUE(std::isnan(none.beyond_noise));
  // An estimated sigma came from these residuals: not taken off them.
  const Verdict estimated = JudgeHistory(Inputs(0.06, 0.06, 100, /*estimated=*/true), 0.05);
  EXPECT_EQ(estimated.kind, VerdictKind::kOutside);
  EXPECT_TRUE(std::isnan(estimated.noise));
  EXPECT_NE(estimated.reason.find("estimated from these residuals"), std::string::npos) << estimated.reason;
  // No RMS error, or no amplitude reference: no verdict.
  EXPECT_EQ(JudgeHistory(Inputs(NAN, 0.1, 100), 0.05).kind, VerdictKind::kNone);
  VerdictInputs no_reference = Inputs(0.01, 0.1, 100);
  no_reference.amplitude_reference = 0.0;
  EXPECT_EQ(JudgeHistory(no_reference, 0.05).kind, VerdictKind::kNone);
  EXPECT_THROW(JudgeHistory(Inputs(0.01, 0.1, 100), 0.0), InputError);
  EXPECT_THROW(JudgeHistory(Inputs(0.01, 0.1, 100), 1.0), InputError);
}

// Seeded Monte Carlo: N samples of white noise n = 0.1 (twice the tolerance 0.05) around a
// model error b(t) = b sqrt(2) sin(2 pi t) (RMS b). "outside" is wrong for b <= 0.05 and
// "within" for b > 0.05; each has a one-sided 2.5% bound by construction (to the normal
// approximation of the mean square, slightly skewed at N = 200). The cases nearest the
// tolerance (b = 0.04, 0.06) are where the bounds are tested; in 2000 trials ~50 wrong are
// the most expected, and the test allows 100 (7 binomial standard deviations above 50: it
// fails only if a bound is really broken). With N = 20000 the noise is known well enough
// that a perfect model is always within.
TEST(Verdict, WrongVerdictsAreAsRareAsTheBoundsSay) {
  std::mt19937_64 rng(20261223);
  std::normal_distribution<double> noise(0.0, 0.1);
  auto trial = [&](double b, int n) {
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const double r = b * std::sqrt(2.0) * std::sin(2.0 * M_PI * i / n) + noise(rng);
      sum += r * r;
    }
    return JudgeHistory(Inputs(std::sqrt(sum / n), 0.1, static_cast<size_t>(n)), 0.05).kind;
  };
  for (const double b : {0.0, 0.04, 0.06, 0.1}) {
    int wrong = 0;
    for (int k = 0; k < 2000; ++k) {
      const VerdictKind v = trial(b, 200);
      wrong += b <= 0.05 ? v == VerdictKind::kOutside : v == VerdictKind::kWithin;
    }
    EXPECT_LT(wrong, 100) << "b = " << b;
  }
  int within = 0;
  for (int k = 0; k < 100; ++k) within += trial(0.0, 20000) == VerdictKind::kWithin;
  EXPECT_EQ(within, 100);
}

TEST(Verdict, ToleranceAsUsersWriteIt) {
  EXPECT_DOUBLE_EQ(ParseTolerance("5%"), 0.05);
  EXPECT_DOUBLE_EQ(ParseTolerance("5 %"), 0.05);
  EXPECT_DOUBLE_EQ(ParseTolerance("0.05"), 0.05);
  EXPECT_DOUBLE_EQ(ParseTolerance("12.5%"), 0.125);
  for (const char* bad : {"", "abc", "5%x", "0", "0%", "100%", "1", "-1%", "nan", "inf"}) {
    try {
      ParseTolerance(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("'" + std::string(bad) + "' ", 0), 0u) << e.what();
    }
  }
}

// The overview's fitted-vs-handbook column: the 95% interval against the range of the
// handbook values (reference: the intervals chosen to meet, lie above and lie below it).
TEST(ReportOverview, FittedAgainstTheHandbookRange) {
  CoefficientRow c;
  c.free = true;
  c.value = 1.3;
  c.ci95_low = 1.25;
  c.ci95_high = 1.35;
  EXPECT_EQ(HandbookRelation(c), "") << "no handbook entry";
  HandbookComparison white, paper;
  white.value = 1.2;
  white.low = white.high = 1.2;
  paper.value = 1.0;
  paper.low = 1.0;
  paper.high = 1.1;
  c.handbook = {white, paper};
  double lo = 0, hi = 0;
  ASSERT_TRUE(HandbookRange(c, &lo, &hi));
  EXPECT_EQ(lo, 1.0);
  EXPECT_EQ(hi, 1.2);
  EXPECT_EQ(HandbookRelation(c), "above");
  c.ci95_low = 1.15;
  EXPECT_EQ(HandbookRelation(c), "consistent");
  c.value = 0.8;
  c.ci95_low = 0.7;
  c.ci95_high = 0.9;
  EXPECT_EQ(HandbookRelation(c), "below");
  // The autocorrelation-allowing interval, where given, is the one compared.
  c.ci95_autocorrelated_low = 0.5;
  c.ci95_autocorrelated_high = 1.05;
  EXPECT_EQ(HandbookRelation(c), "consistent");
  // A coefficient the data did not determine says nothing against the handbook.
  c.identifiable = false;
  EXPECT_EQ(HandbookRelation(c), "");
}

}  // namespace
}  // namespace cablefit
