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
  double params[7] = {-9.5, 1.35, 0.01, 1.0, 0.55, 0.5, 0.0};
  const double* blocks[7];
  for (int k = 0; k < 7; ++k) blocks[k] = &params[k];
  std::vector<double> r(inner->num_residuals());
  EXPECT_FALSE(wrapped->Evaluate(blocks, r.data(), nullptr));
  EXPECT_FALSE(inner->last_error().empty());
}

}  // namespace fit_numeric_test
}  // namespace cablefit
