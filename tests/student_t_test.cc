// Student's t quantiles (fit/student_t.h), against closed forms and published tables:
// - dof = 1 (Cauchy): t_p = tan(pi (p - 1/2)); dof = 2: t_p = (2p - 1) / sqrt(2 p (1 - p))
//   (both exact; to 1e-12 relative: the tail is bisected directly, so what remains is the
//   continued fraction's and lgamma's ~1e-15 relative error over the density's slope);
// - dof = 5, 10, 30, 100: the two-sided 95% critical values of the NIST/SEMATECH
//   e-Handbook of Statistical Methods, table 1.3.6.7.2 (printed to 3 decimals: +-5e-4);
// - dof -> infinity: the normal quantile z_0.975 = 1.959963984540054.
// And the fit's use of them: the 95% intervals take t_{0.975, n - p} when the sigma is
// estimated from the residuals (NIST's table: 2.024 for 38 dof), the normal 1.96 when
// it is given.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "fit/fit.h"
#include "src/model_sampler.h"
#include "fit/student_t.h"
#include "src/case_file.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace student_t_test {

TEST(StudentT, ClosedFormsForOneAndTwoDegreesOfFreedom) {
  for (double p : {0.6, 0.9, 0.975, 0.995, 0.9999}) {
    const double cauchy = std::tan(std::numbers::pi * (p - 0.5));
    EXPECT_NEAR(StudentTQuantile(p, 1.0) / cauchy, 1.0, 1e-12) << p;
    const double two = (2 * p - 1) / std::sqrt(2 * p * (1 - p));
    EXPECT_NEAR(StudentTQuantile(p, 2.0) / two, 1.0, 1e-12) << p;
  }
}

TEST(StudentT, PublishedCriticalValues) {
  const struct {
    double dof, t975;
  } table[] = {{5, 2.571}, {10, 2.228}, {30, 2.042}, {100, 1.984}};
  for (const auto& row : table) EXPECT_NEAR(StudentTQuantile(0.975, row.dof), row.t975, 5e-4) << row.dof;
}

TEST(StudentT, TendsToTheNormalQuantile) {
  constexpr double kZ975 = 1.959963984540054;
  EXPECT_NEAR(NormalQuantile(0.975), kZ975, 1e-13);
  EXPECT_NEAR(StudentTQuantile(0.975, INFINITY), kZ975, 1e-13);
  EXPECT_NEAR(StudentTCdf(kZ975, INFINITY), 0.975, 1e-15);
  // Across the switch from the continued fraction to the expansion about z (dof 1e5)
  // the two must meet: to 1e-12, the fraction's rounding over its thousands of terms
  // (measured 3e-13 at p = 0.975; the expansion's own error is ~1e-19 there); the 1/dof
  // term (9.5e-6 at 1e5) must show.
  const double below = std::nextafter(1e5, 0.0), above = std::nextafter(1e5, 1e6);  // t moves by ~1e-20
  for (double p : {0.975, 0.9999, 1e-6})
    EXPECT_NEAR(StudentTQuantile(p, below) / StudentTQuantile(p, above), 1.0, 1e-12) << p;
  EXPECT_NEAR(StudentTQuantile(0.975, above) - kZ975, (kZ975 * kZ975 * kZ975 + kZ975) / (4 * 1e5), 1e-9);
}

TEST(StudentT, FarTailsKeepTheirDigits) {
  // dof = 1: P(T > t) = 1/2 - atan(t) / pi, so the 1e-20 quantile is tan(pi (1/2 - 1e-20))
  // = 1 / tan(pi 1e-20) = 1 / (pi 1e-20) to 1e-40 relative.
  EXPECT_NEAR(StudentTQuantile(1e-20, 1.0) / (-1.0 / (std::numbers::pi * 1e-20)), 1.0, 1e-12);
  // The normal: z(1e-20) = -9.262340089798408 (the standard normal table's tail).
  EXPECT_NEAR(NormalQuantile(1e-20), -9.262340089798408, 1e-12);
  EXPECT_NEAR(StudentTCdf(StudentTQuantile(1e-20, 7.0), 7.0) / 1e-20, 1.0, 1e-12);
}

TEST(StudentT, SymmetricAndInverseOfTheCdf) {
  // Binary fractions, so that 1 - p is exact and the symmetry can be checked exactly.
  for (double dof : {1.0, 2.5, 7.0, 300.0}) {
    for (double p : {0.015625, 0.3125, 0.5, 0.8125, 0.998046875}) {
      const double t = StudentTQuantile(p, dof);
      EXPECT_NEAR(StudentTCdf(t, dof), p, 1e-14) << dof << " " << p;
      EXPECT_EQ(StudentTQuantile(1 - p, dof), -t) << dof << " " << p;
    }
  }
  EXPECT_EQ(StudentTQuantile(0.5, 3.0), 0.0);
}

TEST(StudentT, RefusesArgumentsOutsideTheDomain) {
  EXPECT_THROW(StudentTQuantile(0.0, 5.0), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(1.0, 5.0), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(NAN, 5.0), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(0.975, 0.0), std::invalid_argument);
  EXPECT_THROW(StudentTCdf(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(StudentTCdf(NAN, 3.0), std::invalid_argument);
}

// The rubber payout's top tension at 40 times with 2% noise; EA and CD free.
FitResult PayoutFit(bool estimate_sigma) {
  CaseSpec spec = ReadCaseFile(testing::DataPath("data/cases/ward_rubber_payout.toml"));
  spec.numerics.duration_s = 4.0;
  spec.numerics.step_s = 4e-3;
  Experiment e;
  e.name = "payout";
  e.spec = spec;
  MeasuredHistory h;
  h.label = "top";
  h.quantity = Quantity::kTopTension;
  h.file = "(simulated)";
  std::vector<SampleRequest> requests;
  for (int k = 1; k <= 40; ++k) {
    h.time_s.push_back(0.1 * k);
    requests.push_back({h.quantity, 0.1 * k});
  }
  const Coefficients<double> truth{9.5, 1.35, 0.0, 1.0, 0.55, 0.5};
  h.value = SampleModel(spec, truth, requests).value;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.02 * 4.4);
  for (double& v : h.value) v += noise(rng);
  h.sigma = estimate_sigma ? kNotGiven : 0.02 * 4.4;
  e.histories.push_back(h);
  FitSettings settings;
  settings.free = {true, false, false, false, true, false};
  return Fit({e}, settings);
}

TEST(Intervals, StudentTWhenTheSigmaIsEstimated) {
  const FitResult r = PayoutFit(true);
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_EQ(r.interval_dof, 38.0);  // 40 samples, 2 free parameters
  EXPECT_NEAR(r.interval_factor, 2.024, 5e-4);
  for (const FittedParameter& p : r.parameters) {
    if (!IsGiven(p.std_error)) continue;
    EXPECT_NEAR(p.ci95_high - p.value, r.interval_factor * p.std_error, 1e-12 * std::fabs(p.value)) << p.name;
    EXPECT_NEAR(p.value - p.ci95_low, r.interval_factor * p.std_error, 1e-12 * std::fabs(p.value)) << p.name;
  }
}

TEST(Intervals, NormalWhenTheSigmaIsGiven) {
  const FitResult r = PayoutFit(false);
  ASSERT_TRUE(r.converged) << r.termination;
  EXPECT_FALSE(IsGiven(r.interval_dof));
  EXPECT_NEAR(r.interval_factor, 1.959963984540054, 1e-13);
  int with_interval = 0;
  for (const FittedParameter& p : r.parameters) {
    if (!IsGiven(p.std_error)) continue;
    ++with_interval;
    EXPECT_NEAR(p.ci95_high - p.value, r.interval_factor * p.std_error, 1e-12 * std::fabs(p.value)) << p.name;
  }
  EXPECT_EQ(with_interval, 2);
}

}  // namespace student_t_test
}  // namespace cablefit
