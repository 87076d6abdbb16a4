// The numeric-difference Jacobian path (FitSettings::numeric_jacobian,
// fit/numeric_experiment_cost.h) against the exact one: tests/fit_test.cc's noise-free
// rubber-payout recovery run both ways must reach the same optimum and report the same
// standard errors.
//
// Tolerances. The optimum: 1e-6 relative, the noise-free fit's own tolerance
// (fit_test.cc). Both paths minimise the same residuals, whose minimum is the truth with
// zero cost (the data come from the discretisation the fit uses: the same fixed step);
// the Jacobian only steers the steps there, so its central-difference error changes the
// path but not where it ends. The standard errors: 1e-3 relative. They are
// sqrt(diag (J^T J)^-1) with J evaluated by each path at the optimum, so they inherit the
// central-difference error of J, up to ~1e-3 of a column at the relative step 1e-3
// (numeric_experiment_cost.h; in this test 2.5e-6), and it is small beside any
// difference that matters for a 95% interval.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "fit/experiment_cost.h"
#include "fit/fit.h"
#include "src/model_sampler.h"
#include "fit/numeric_experiment_cost.h"
#include "fit/solver_callbacks.h"
#include "src/case_file.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace fit_numeric_test {

using testing::DataPath;

// As tests/fit_test.cc: the rubber payout, 4 s at a fixed RK4 step of 4 ms, one noise-free
// top-tension history of 120 samples simulated at the truth (sigma 1% of its peak),
// started from Ct = 0.005.
Experiment NoiseFreePayout() {
  CaseSpec spec = ReadCaseFile(DataPath("data/cases/ward_rubber_payout.toml"));
  spec.numerics.duration_s = 4.0;
  spec.numerics.step_s = 4e-3;
  const Coefficients<double> truth{9.5, 1.35, 0.01, 1.0, 0.55, 0.5};
  MeasuredHistory h;
  h.label = "top";
  h.quantity = Quantity::kTopTension;
  h.file = "(simulated)";
  const int count = 120;
  for (int k = 1; k <= count; ++k) h.time_s.push_back(spec.numerics.duration_s * k / count);
  std::vector<SampleRequest> requests;
  for (double t : h.time_s) requests.push_back({h.quantity, t});
  h.value = SampleModel(spec, truth, requests).value;
  double scale = 0;
  for (double v : h.value) scale = std::max(scale, std::fabs(v));
  h.sigma = 0.01 * scale;
  Experiment e;
  e.name = "payout";
  e.spec = spec;
  e.spec.cable.Ct = 0.005;
  e.histories.push_back(h);
  return e;
}

FitResult FitPayout(const Experiment& e, bool numeric, double* seconds) {
  FitSettings settings;
  settings.free = {true, false, true, false, true, false};  // EA, Ct, CD
  settings.numeric_jacobian = numeric;
  const auto start = std::chrono::steady_clock::now();
  FitResult r = Fit({e}, settings);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

TEST(NumericJacobian, SameOptimumAndStandardErrorsAsExact) {
  const Experiment e = NoiseFreePayout();
  double exact_s = 0, numeric_s = 0;
  const FitResult exact = FitPayout(e, false, &exact_s);
  const FitResult numeric = FitPayout(e, true, &numeric_s);
  EXPECT_TRUE(exact.converged) << exact.termination;
  EXPECT_TRUE(numeric.converged) << numeric.termination;
  EXPECT_LT(exact.final_cost, 1e-12);
  EXPECT_LT(numeric.final_cost, 1e-12);
  ASSERT_EQ(exact.parameters.size(), numeric.parameters.size());
  int compared = 0;
  double value_deviation = 0, error_deviation = 0;
  for (size_t i = 0; i < exact.parameters.size(); ++i) {
    const FittedParameter& a = exact.parameters[i];
    const FittedParameter& b = numeric.parameters[i];
    ASSERT_EQ(a.name, b.name);
    if (!a.free) continue;
    EXPECT_NEAR(b.value / a.value, 1.0, 1e-6) << a.name << ": exact " << a.value << ", numeric " << b.value;
    ASSERT_TRUE(IsGiven(a.std_error)) << a.name;
    ASSERT_TRUE(IsGiven(b.std_error)) << b.name;
    EXPECT_NEAR(b.std_error / a.std_error, 1.0, 1e-3)
        << a.name << ": exact " << a.std_error << ", numeric " << b.std_error;
    value_deviation = std::max(value_deviation, std::fabs(b.value / a.value - 1));
    error_deviation = std::max(error_deviation, std::fabs(b.std_error / a.std_error - 1));
    ++compared;
  }
  EXPECT_EQ(compared, 3);
  std::printf("exact: %d iterations, %.2f s; numeric: %d iterations, %.2f s; max relative deviation: "
              "values %.1e, standard errors %.1e\n",
              exact.iterations, exact_s, numeric.iterations, numeric_s, value_deviation, error_deviation);
}

// last_error() still reports through the wrapper: a step the simulation cannot take
// (EA < 0) fails the evaluation and leaves the inner cost's message.
TEST(NumericJacobian, WrapperKeepsTheInnerCostsErrors) {
  const Experiment e = NoiseFreePayout();
  auto* inner = new ExperimentCost(e, {e.histories[0].sigma});
  std::unique_ptr<ceres::CostFunction> wrapped(MakeNumericExperimentCost(inner));
  EXPECT_EQ(wrapped->num_residuals(), inner->num_residuals());
  EXPECT_EQ(wrapped->parameter_block_sizes(), inner->parameter_block_sizes());
  double params[kNumCoefficients + 1] = {-9.5, 1.35, 0.01, 1.0, 0.55, 0.5, 0.0, 0.0};
  const double* blocks[kNumCoefficients + 1];
  for (int k = 0; k < kNumCoefficients + 1; ++k) blocks[k] = &params[k];
  std::vector<double> r(inner->num_residuals());
  EXPECT_FALSE(wrapped->Evaluate(blocks, r.data(), nullptr));
  EXPECT_FALSE(inner->last_error().empty());
}

// [numerics] derivatives = "central_differences" (fit/experiment.h): the cost's own
// difference Jacobian against its dual one at the payout's start values. A central
// difference with h = 1e-3 c errs by ~(h k)^2 / 6 relative (k the column's relative
// nonlinearity, a few here) plus the residuals' round-off over h: 1e-4 of the column's
// largest entry bounds both (measured: 1e-6 to 2e-5). At Ct = 0 the difference is a
// forward one from the centre (no negative Ct is simulated), h = 1e-3 x 0.01, which errs
// by ~h k / 2: measured 1.2e-3 of the column, bounded by 3e-3.
double WorstColumnError(const Experiment& dual, const Experiment& differences, int column) {
  const ExperimentCost exact(dual, {dual.histories[0].sigma});
  const ExperimentCost numeric(differences, {differences.histories[0].sigma});
  const CableSpec& c = dual.spec.cable;
  double params[kNumCoefficients + 1] = {c.EA_N, c.Cn, c.Ct, c.Cm, dual.spec.sphere.CD, dual.spec.sphere.CLm, 0.0, 0.0};
  const double* blocks[kNumCoefficients + 1];
  for (int k = 0; k < kNumCoefficients + 1; ++k) blocks[k] = &params[k];
  const int m = exact.num_residuals();
  std::vector<double> r(m), r_numeric(m), j_exact(m), j_numeric(m);
  double* jacobians_exact[kNumCoefficients + 1] = {};
  double* jacobians_numeric[kNumCoefficients + 1] = {};
  jacobians_exact[column] = j_exact.data();
  jacobians_numeric[column] = j_numeric.data();
  EXPECT_TRUE(exact.Evaluate(blocks, r.data(), jacobians_exact));
  EXPECT_TRUE(numeric.Evaluate(blocks, r_numeric.data(), jacobians_numeric));
  double worst = 0, largest = 0;
  for (int i = 0; i < m; ++i) {
    // The centre is a simulation in double, the dual pass's values are its Jets' real
    // parts: the same equations in other arithmetic (measured: 2e-10 relative).
    EXPECT_NEAR(r_numeric[i], r[i], 1e-9 * std::fabs(r[i]) + 1e-14) << "residual " << i;
    worst = std::max(worst, std::fabs(j_numeric[i] - j_exact[i]));
    largest = std::max(largest, std::fabs(j_exact[i]));
  }
  EXPECT_GT(largest, 0.0);
  return worst / largest;
}

TEST(CentralDifferences, JacobianMatchesTheDualOne) {
  Experiment dual = NoiseFreePayout();
  Experiment differences = dual;
  differences.derivatives = {DerivativeMethod::kCentralDifferences, 1e-3};
  for (int column : {0, 2, 4}) {  // EA, Ct, CD (the fit's free set: the data barely see Cn)
    const double error = WorstColumnError(dual, differences, column);
    EXPECT_LT(error, 1e-4) << "column " << column;
    std::printf("column %d: %.1e\n", column, error);
  }
  dual.spec.cable.Ct = 0.0;
  differences.spec.cable.Ct = 0.0;
  const double forward = WorstColumnError(dual, differences, 2);
  EXPECT_LT(forward, 3e-3);
  std::printf("Ct = 0, forward: %.1e\n", forward);
}

// A fit by differences on the smooth payout ends where the exact one does (1e-6, as the
// wrapper's test above) and measures its cost's "roughness" as what it is on a smooth
// cost, the curvature over the probe, C'' d^2 / 2 ~ 1e-12 C'' (measured 3e-8 at a start
// cost of 175): the watcher may end the solve at that predicted gain, 2e-4 standard
// errors, and the fit does not call the cost rough.
TEST(CentralDifferences, SmoothFitMeasuresNoRoughness) {
  Experiment e = NoiseFreePayout();
  double exact_s = 0, differences_s = 0;
  const FitResult exact = FitPayout(e, false, &exact_s);
  e.derivatives = {DerivativeMethod::kCentralDifferences, 1e-3};
  const FitResult differences = FitPayout(e, false, &differences_s);
  EXPECT_TRUE(differences.converged) << differences.termination;
  ASSERT_TRUE(IsGiven(differences.cost_roughness));
  EXPECT_LT(differences.cost_roughness, 1e-6);
  EXPECT_LT(differences.final_cost, 1e-10);
  for (const std::string& w : differences.warnings) EXPECT_EQ(w.find("rough"), std::string::npos) << w;
  EXPECT_FALSE(IsGiven(exact.cost_roughness));  // not measured for dual derivatives
  for (size_t i = 0; i < exact.parameters.size(); ++i) {
    if (!exact.parameters[i].free) continue;
    EXPECT_NEAR(differences.parameters[i].value / exact.parameters[i].value, 1.0, 1e-6) << exact.parameters[i].name;
  }
  std::printf("roughness %.1e at a start cost of %.3g; exact %.2f s, differences %.2f s\n", differences.cost_roughness,
              differences.initial_cost, exact_s, differences_s);
}

// A central-difference fit does not profile on its own: an upper bound of 0.56 on CD, whose
// optimum is its truth 0.55 with a standard error of ~0.015, cuts its covariance interval,
// which would flag it for a profile; the fit names it in a warning instead and leaves
// ci95_profile unset, and --profile (settings.profile) computes it.
TEST(CentralDifferences, FlaggedProfilesWaitForTheProfileOption) {
  Experiment e = NoiseFreePayout();
  e.derivatives = {DerivativeMethod::kCentralDifferences, 1e-3};
  FitSettings settings;
  // EA, Ct and CD: what the payout determines (Cn and Cm are at their truth and move
  // nothing here); each Jacobian is 7 simulations instead of the default set's 11.
  settings.free = {true, false, true, false, true, false, false};
  settings.bounds[4].upper = 0.56;
  const auto cd = [](const FitResult& r) {
    for (const FittedParameter& p : r.parameters)
      if (p.coefficient == "CD") return p;
    return FittedParameter{};
  };
  const FitResult r = Fit({e}, settings);
  ASSERT_NEAR(cd(r).value, 0.55, 1e-3);
  ASSERT_LT(cd(r).ci95_high, cd(r).value + r.interval_factor * cd(r).std_error);  // cut at the bound
  bool warned = false;
  for (const std::string& w : r.warnings) warned = warned || w.find("no profile-likelihood intervals for CD") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_FALSE(IsGiven(cd(r).ci95_profile_low));
  settings.profile = true;
  const FitResult profiled = Fit({e}, settings);
  EXPECT_TRUE(IsGiven(cd(profiled).ci95_profile_low));
}

// The watcher ends a solve once a step's predicted gain, cost_change / relative_decrease,
// is below the roughness, never at iteration 0, and not at all for a roughness of NaN.
TEST(CostRoughnessWatcher, StopsWhenThePredictedGainIsBelowTheRoughness) {
  ceres::IterationSummary s;
  s.iteration = 3;
  s.step_is_valid = true;
  s.cost_change = 0.05;
  s.relative_decrease = 0.5;  // predicted gain 0.1
  CostRoughnessWatcher coarse(0.2), fine(0.05), unmeasured(kNotGiven);
  EXPECT_EQ(coarse(s), ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  EXPECT_TRUE(coarse.fired());
  EXPECT_EQ(fine(s), ceres::SOLVER_CONTINUE);
  EXPECT_EQ(unmeasured(s), ceres::SOLVER_CONTINUE);
  s.cost_change = -0.05;  // a rejected step: the same prediction
  s.relative_decrease = -0.5;
  EXPECT_EQ(fine(s), ceres::SOLVER_CONTINUE);
  s.iteration = 0;
  coarse.Reset();
  EXPECT_EQ(coarse(s), ceres::SOLVER_CONTINUE);
  EXPECT_FALSE(coarse.fired());
}

}  // namespace fit_numeric_test
}  // namespace cablefit
