// Bounds in the fit (fit/active_set.h). The active set: a parameter on its bound that the data
// push outward is held there, one that the data pull back inward is released, and the
// result meets the bound-constrained optimality conditions (KKT): for a parameter held at
// its lower bound the cost's gradient is positive, and no Gauss-Newton step on the others
// can still lower the cost. The time shift: recovered, and kept inside the user's
// time_shift_range_s. Data simulated by the model itself (the rubber payout, N = 10, a
// fixed step: the noise-free optimum is exact), so each test knows its answer.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <sstream>

#include "fit/experiment_cost.h"
#include "fit/fit.h"
#include "src/model_sampler.h"
#include "src/case_file.h"
#include "tests/payout_experiment.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace fit_bounds_test {

using testing::PayoutExperiment;

const FittedParameter& Find(const FitResult& r, const std::string& coefficient) {
  for (const FittedParameter& p : r.parameters)
    if (p.coefficient == coefficient) return p;
  throw std::runtime_error("no parameter " + coefficient);
}

// Starting on its bound with the gradient pushing outward (Ct = 0 while EA starts 26% low
// and CD 27% high), Ct is held while EA and CD settle; there the data pull Ct back into the
// box (its truth is 0.01), so it must be released and the truth recovered exactly. With
// numeric Jacobians the holds and releases see central-difference gradients, and the
// optimum must be the same (the noise-free optimum does not depend on the Jacobian).
void CheckReleaseFromTheStartBound(bool numeric_jacobian) {
  std::mt19937 rng(1);
  Experiment e = PayoutExperiment({9.5, 1.35, 0.01, 1.0, 0.55, 0.5}, 0.0, &rng);
  e.spec.cable.EA_N = 7.0;
  e.spec.cable.Ct = 0.0;
  e.spec.sphere.CD = 0.7;
  FitSettings settings;
  settings.free = {true, false, true, false, true, false};
  settings.numeric_jacobian = numeric_jacobian;
  std::ostringstream progress;
  settings.progress = &progress;
  const FitResult r = Fit({e}, settings);
  const std::string log = progress.str();
  // The hold comes before the first iteration (chosen at the start), the release after.
  const size_t hold = log.find("holding parameters on their bounds");
  ASSERT_NE(hold, std::string::npos) << log;
  EXPECT_LT(hold, log.find("iteration")) << log;
  EXPECT_NE(log.find("releasing parameters the data pull off their bounds", hold), std::string::npos) << log;
  EXPECT_TRUE(r.converged) << r.termination;
  // Noise-free: the optimum is the truth; 1e-6 is the recovery tolerance of the issue.
  EXPECT_NEAR(Find(r, "EA").value / 9.5, 1.0, 1e-6);
  EXPECT_NEAR(Find(r, "Ct").value / 0.01, 1.0, 1e-6);
  EXPECT_NEAR(Find(r, "CD").value / 0.55, 1.0, 1e-6);
  EXPECT_TRUE(Find(r, "Ct").identifiable);
}

TEST(ActiveSet, ReleasesAParameterTheDataPullOffItsBound) { CheckReleaseFromTheStartBound(false); }
TEST(ActiveSet, ReleasesItWithNumericJacobiansToo) { CheckReleaseFromTheStartBound(true); }

// Ct's truth is 0: a noise draw that ends with Ct on its bound (from a start inside the
// box, so held during a solve) must end there at a KKT point. Checked independently of
// the fit's own bookkeeping, with a fresh cost at the fitted values: the gradient in Ct
// is positive (the data push Ct below 0), and the Gauss-Newton decrement of the interior
// parameters, g' (J'J)^-1 g / 2, is below 1e-8 of the cost: the solver's own stopping
// threshold (relative cost change 1e-8), so a larger one would mean it stopped where a
// step still pays. Measured: 5e-12 at the fit's optimum; the same fit allowed only two
// iterations per solve leaves 5e-8.
TEST(ActiveSet, ParameterOnItsBoundMeetsTheOptimalityConditions) {
  std::mt19937 rng(5);
  for (int attempt = 0; attempt < 8; ++attempt) {
    Experiment e = PayoutExperiment({9.0, 1.35, 0.0, 1.0, 0.5, 0.5}, 0.02, &rng);
    e.spec.cable.Ct = 0.005;  // inside the box: a hold can only come from a step onto the bound
    FitSettings settings;
    settings.free = {true, false, true, false, true, false};
    std::ostringstream progress;
    settings.progress = &progress;
    const FitResult r = Fit({e}, settings);
    if (Find(r, "Ct").value > 1e-12) continue;  // this draw wanted Ct > 0: draw again
    ASSERT_TRUE(r.converged) << r.termination;
    const std::string log = progress.str();
    EXPECT_GT(log.find("holding parameters on their bounds"), log.find("iteration   1")) << log;
    ExperimentCost cost(e, {e.histories[0].sigma});
    const Coefficients<double>& c = r.coefficients[0];
    double p[kNumCoefficients + 1] = {c.EA, c.Cn, c.Ct, c.Cm, c.CD, c.CLm, 0.0, 0.0};  // friction 0, no clock shift
    const double* blocks[kNumCoefficients + 1] = {&p[0], &p[1], &p[2], &p[3], &p[4], &p[5], &p[6], &p[7]};
    const int m = cost.num_residuals();
    std::vector<double> residuals(m), d_ea(m), d_ct(m), d_cd(m);
    double* jacobians[kNumCoefficients + 1] = {d_ea.data(), nullptr, d_ct.data(), nullptr, d_cd.data(), nullptr, nullptr, nullptr};
    ASSERT_TRUE(cost.Evaluate(blocks, residuals.data(), jacobians)) << cost.last_error();
    const Eigen::Map<Eigen::VectorXd> res(residuals.data(), m);
    EXPECT_GT(Eigen::Map<Eigen::VectorXd>(d_ct.data(), m).dot(res), 0.0) << "Ct is held although the data pull it up";
    Eigen::MatrixXd j(m, 2);
    j.col(0) = Eigen::Map<Eigen::VectorXd>(d_ea.data(), m);
    j.col(1) = Eigen::Map<Eigen::VectorXd>(d_cd.data(), m);
    const Eigen::Vector2d g = j.transpose() * res;
    const double decrement = 0.5 * g.dot((j.transpose() * j).ldlt().solve(g));
    const double cost_value = 0.5 * res.squaredNorm();
    EXPECT_LT(decrement, 1e-8 * cost_value) << "EA and CD are not at their optimum with Ct held";
    return;
  }
  FAIL() << "no noise draw put Ct at its bound";
}

// A digitized curve whose clock runs 0.05 s ahead of the model's (noise-free), fitted
// with EA, CD and a free shift from 0 within [lower, upper].
FitResult FitClockOffset(double lower, double upper) {
  std::mt19937 rng(7);
  Experiment e = PayoutExperiment({9.5, 1.35, 0.0, 1.0, 0.55, 0.5}, 0.0, &rng, 0.05);
  e.histories[0].fit_time_shift = true;
  e.histories[0].time_shift_lower_s = lower;
  e.histories[0].time_shift_upper_s = upper;
  FitSettings settings;
  settings.free = {true, false, false, false, true, false};
  return Fit({e}, settings);
}

// With the default range -+0.5 s the fit finds the offset and the coefficients exactly.
TEST(TimeShift, RecoversTheDataClockOffset) {
  const FitResult r = FitClockOffset(-0.5, 0.5);
  EXPECT_TRUE(r.converged) << r.termination;
  ASSERT_EQ(r.histories.size(), 1u);
  EXPECT_NEAR(r.histories[0].time_shift_s, 0.05, 1e-6 * 0.05);
  EXPECT_NEAR(Find(r, "EA").value / 9.5, 1.0, 1e-6);
  EXPECT_NEAR(Find(r, "CD").value / 0.55, 1.0, 1e-6);
}

// With time_shift_range_s = [-0.02, 0.02] the shift may not reach 0.05: it ends on the
// range's upper end, and the fit says so instead of giving an interval.
TEST(TimeShift, StaysInsideTheUserRange) {
  const FitResult r = FitClockOffset(-0.02, 0.02);
  ASSERT_EQ(r.histories.size(), 1u);
  EXPECT_DOUBLE_EQ(r.histories[0].time_shift_s, 0.02);
  const FittedParameter& shift = Find(r, "time_shift");
  EXPECT_EQ(shift.lower, -0.02);
  EXPECT_EQ(shift.upper, 0.02);
  EXPECT_FALSE(IsGiven(shift.std_error));
  bool warned = false;
  for (const std::string& w : r.warnings)
    warned = warned || (w.find("time_shift [payout/top]") != std::string::npos &&
                        w.find("ended at its bound 0.02") != std::string::npos);
  EXPECT_TRUE(warned) << ::testing::PrintToString(r.warnings);
}

// A small Ct (0.0008; this draw fits 1.7e-4 with a standard error of 6.9e-4) has a
// normal interval that reaches below 0: fit.json's interval is cut at the bound, and a warning says so. Every
// interval lies inside its bounds (issue 13).
TEST(Intervals, StayInsideTheBoundsAndSayWhereTheyWereCut) {
  std::mt19937 rng(8);
  const Experiment e = PayoutExperiment({9.0, 1.35, 0.0008, 1.0, 0.5, 0.5}, 0.02, &rng);
  FitSettings settings;
  settings.threads = 1;
  settings.free = {true, false, true, false, true, false};
  const FitResult r = Fit({e}, settings);
  for (const FittedParameter& p : r.parameters) {
    if (!IsGiven(p.std_error)) continue;
    EXPECT_GE(p.ci95_low, p.lower) << p.name;
    if (IsGiven(p.upper)) {
      EXPECT_LE(p.ci95_high, p.upper) << p.name;
    }
  }
  const FittedParameter& ct = Find(r, "Ct");
  ASSERT_TRUE(IsGiven(ct.std_error)) << "Ct held at its bound: this draw does not test the cut";
  ASSERT_LT(ct.value - r.interval_factor * ct.std_error, 0.0) << "this draw's interval does not reach 0";
  EXPECT_EQ(ct.ci95_low, 0.0);
  EXPECT_DOUBLE_EQ(ct.ci95_high, ct.value + r.interval_factor * ct.std_error);
  bool warned = false;
  for (const std::string& w : r.warnings)
    warned = warned || (w.rfind(ct.name, 0) == 0 && w.find("is cut to [0, ") != std::string::npos);
  EXPECT_TRUE(warned) << ::testing::PrintToString(r.warnings);
}

}  // namespace fit_bounds_test
}  // namespace cablefit
