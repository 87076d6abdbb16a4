// Tests of the time integrators (src/integrate.h) on small systems with closed-form
// solutions (tests/integrator_test_systems.h): observed orders of accuracy (error ratio
// when the step halves: 2^p), dense output and exact landing on breakpoints.
#include <gtest/gtest.h>

#include "tests/integrator_test_systems.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace integrators_test {

using namespace integrator_testing;  // the test systems and helpers
// ---------------------------------------------------------------------------------------
// Orders of accuracy. Reference: y = exp(sin t) on [0, 2], errors at t = 2 for h = 0.1/2^k.
// The ratio e(h)/e(h/2) tends to 2^p with a relative O(h) correction; the bands are
// +-15% around 2^p, which excludes the neighbouring orders (ratio 2^(p +- 1)). The first
// pair (h = 0.1) is printed but not asserted: ABM4's h^5 term is large there (ratio 18.8
// at h = 0.05 -> 0.025; at t = 3, where its h^4 term nearly cancels, the ratio only
// reaches 16 +- 15% below h = 0.01, measured 29.7, 22.4, 18.8, 17.3, 16.6).

struct OrderCase {
  IntegratorKind kind;
  double expected_ratio;
};

class ObservedOrder : public ::testing::TestWithParam<OrderCase> {};

TEST_P(ObservedOrder, ErrorRatioWhenStepHalves) {
  const OrderCase c = GetParam();
  std::vector<double> errors;
  for (double h : {0.1, 0.05, 0.025, 0.0125}) {
    IntegratorOptions options = Options(c.kind, h);
    if (c.kind == IntegratorKind::kBs3) options = Bs3Fixed(h);
    if (c.kind == IntegratorKind::kSdirk3) {  // Newton far below h^3
      options.rtol = 1e-13;
      options.atol = 1e-15;
    }
    errors.push_back(GrowthError(options, 2.0));
  }
  // SDIRK3's grid (src/integrator_sdirk3.h) starts with h/16 .. h/2 and then takes equal
  // steps of at most h that fill the rest: its steps do not exactly halve with h, so the
  // expected ratio is 2^p scaled by (step ratio / 2)^p, p = log2(expected_ratio).
  auto step_taken = [&](double h) {
    if (c.kind != IntegratorKind::kSdirk3) return h;
    const std::vector<double> steps = internal::GradedSteps(2.0, h);
    return *std::max_element(steps.begin(), steps.end());
  };
  const double order = std::log2(c.expected_ratio);
  for (size_t i = 1; i < errors.size(); ++i) {
    const double ratio = errors[i - 1] / errors[i];
    const double h = 0.1 / (1 << i);
    const double expected = c.expected_ratio * std::pow(step_taken(2 * h) / step_taken(h) / 2, order);
    std::printf("  %s h=%.4g err=%.3e ratio=%.3f (expected %.3f)\n", Name(c.kind), h, errors[i], ratio, expected);
    if (i >= 2) {  // the first pair (h = 0.1) is not yet asymptotic
      EXPECT_GT(ratio, 0.85 * expected) << Name(c.kind);
      EXPECT_LT(ratio, 1.15 * expected) << Name(c.kind);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllSchemes, ObservedOrder,
                         ::testing::Values(OrderCase{IntegratorKind::kRk4, 16.0},
                                           OrderCase{IntegratorKind::kAbm4, 16.0},
                                           OrderCase{IntegratorKind::kSdirk3, 8.0},
                                           OrderCase{IntegratorKind::kBs3, 8.0}),
                         [](const auto& info) { return std::string(Name(info.param.kind)); });

// The same for the oscillator (a system, not a scalar), RK4 and ABM4 over 10 periods.
TEST(ObservedOrderTest, OscillatorRk4AndAbm4) {
  for (IntegratorKind kind : {IntegratorKind::kRk4, IntegratorKind::kAbm4}) {
    std::vector<double> errors;
    for (double h : {0.02, 0.01, 0.005}) {
      Oscillator<double> system(2.0);
      VectorX<double> y(2);
      y << 1.0, 0.0;
      Integrate(system, 0.0, 10 * M_PI, &y, Options(kind, h), NoObserver());
      errors.push_back((y - Oscillator<double>::Exact(2.0, 1.0, 0.0, 10 * M_PI)).norm());
    }
    const double ratio = errors[1] / errors[2];
    std::printf("  oscillator %s ratio=%.3f\n", Name(kind), ratio);
    EXPECT_NEAR(ratio, 16.0, 0.15 * 16) << Name(kind);
  }
}

// BS3 adaptive: the global error follows the tolerance. Locally the controller keeps the
// order-2 estimate (~ h^3) at rtol while the propagated order-3 solution has a local error
// ~ h^4, so the global error scales like rtol^(4/3) at best and like rtol when the error
// accumulates; over a factor 100 in rtol the measured error ratio must lie in
// [30, 1000], and the error must stay within 100 rtol |y| (tolerance proportionality).
TEST(Bs3Test, AdaptiveErrorScalesWithTolerance) {
  std::vector<double> errors;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    IntegratorOptions options = Options(IntegratorKind::kBs3);
    options.rtol = rtol;
    options.atol = rtol * 1e-3;
    options.safety = 1e6;  // stability cap out of the way: only accuracy controls h
    Oscillator<double> system(1.0);
    VectorX<double> y(2);
    y << 1.0, 0.0;
    const IntegratorStats stats = Integrate(system, 0.0, 10.0, &y, options, NoObserver());
    const double error = (y - Oscillator<double>::Exact(1.0, 1.0, 0.0, 10.0)).norm();
    std::printf("  bs3 rtol=%.0e err=%.3e steps=%ld rejected=%ld rhs=%ld\n", rtol, error,
                stats.steps, stats.rejected_steps, stats.rhs_evaluations);
    EXPECT_LT(error, 100 * rtol);
    EXPECT_EQ(stats.rhs_evaluations, 3 * (stats.steps + stats.rejected_steps) + 2);
    errors.push_back(error);
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_GT(errors[i - 1] / errors[i], 30.0);
    EXPECT_LT(errors[i - 1] / errors[i], 1000.0);
  }
}

// ---------------------------------------------------------------------------------------
// Dense output. Reference: the oscillator's exact solution at the middle of every step.
// The cubic Hermite interpolant has a local error h^4 |y''''| / 384 on top of the
// scheme's global error, so the maximal off-step error must shrink like h^4 for RK4 and
// ABM4 (ratio 16) and like h^3 for SDIRK3 (ratio 8, its global error dominates); bands
// +-20% (the maximum over steps is noisier than a single end-point error).
TEST(DenseOutputTest, MatchesAnalyticSolutionOffStep) {
  struct Case {
    IntegratorKind kind;
    double ratio;
  };
  for (Case c : {Case{IntegratorKind::kRk4, 16.0}, Case{IntegratorKind::kAbm4, 16.0},
                 Case{IntegratorKind::kSdirk3, 8.0}}) {
    std::vector<double> max_errors;
    for (double h : {0.02, 0.01}) {
      Oscillator<double> system(2.0);
      VectorX<double> y(2), mid(2), dmid(2);
      y << 1.0, 0.0;
      double max_error = 0, max_slope_error = 0;
      IntegratorOptions options = Options(c.kind, h);
      options.rtol = 1e-13;
      Integrate(system, 0.0, 5.0, &y, options, [&](const DenseStep<double>& step) {
        const double tm = 0.5 * (step.t0 + step.t1);
        step.Evaluate(tm, &mid);
        step.EvaluateDerivative(tm, &dmid);
        const Eigen::Vector2d exact = Oscillator<double>::Exact(2.0, 1.0, 0.0, tm);
        max_error = std::max(max_error, std::abs(mid[0] - exact[0]));
        max_slope_error = std::max(max_slope_error, std::abs(dmid[0] - exact[1]));
        // The interpolant reproduces the step's end values.
        step.Evaluate(step.t1, &mid);
        EXPECT_EQ(mid[0], (*step.y1)[0]);
      });
      std::printf("  dense %s h=%.3g max err=%.3e slope err=%.3e\n", Name(c.kind), h, max_error,
                  max_slope_error);
      max_errors.push_back(max_error);
    }
    const double ratio = max_errors[0] / max_errors[1];
    std::printf("  dense %s ratio=%.3f\n", Name(c.kind), ratio);
    EXPECT_NEAR(ratio, c.ratio, 0.2 * c.ratio) << Name(c.kind);
  }
}

// ---------------------------------------------------------------------------------------
// Breakpoints. Reference: the kink system, exact on each side of tb = 0.3137 (off every
// step grid). Each scheme must end a step exactly at tb (==), cover [0, 1] without gaps
// and reproduce the exact y(1) to round-off (1e-13; a step across the kink would give an
// O(h^2) ~ 1e-5 error, a missing ABM4 restart an O(h^2) one too).
TEST(BreakpointTest, EverySchemeLandsExactlyAndRestarts) {
  const double tb = 0.3137;
  std::vector<IntegratorOptions> runs = {
      Options(IntegratorKind::kRk4, 0.01),    Options(IntegratorKind::kRk4),
      Options(IntegratorKind::kAbm4, 0.01),   Options(IntegratorKind::kAbm4),
      Options(IntegratorKind::kSdirk3, 0.01), Options(IntegratorKind::kSdirk3),
      Options(IntegratorKind::kBs3),          Bs3Fixed(0.01)};
  for (const IntegratorOptions& options : runs) {
    Kink system(tb);
    VectorX<double> y(1);
    y << 0.5;
    StepRecorder<double> recorder;
    const IntegratorStats stats = Integrate(system, 0.0, 1.0, &y, options, recorder);
    SCOPED_TRACE(std::string(Name(options.kind)) +
                 (IsGiven(options.step_s) ? " fixed" : " default"));
    ASSERT_FALSE(recorder.ends.empty());
    EXPECT_EQ(recorder.starts.front(), 0.0);
    EXPECT_EQ(recorder.ends.back(), 1.0);
    EXPECT_EQ(static_cast<long>(recorder.ends.size()), stats.steps);
    EXPECT_TRUE(std::find(recorder.ends.begin(), recorder.ends.end(), tb) != recorder.ends.end())
        << "no step ends at the breakpoint";
    for (size_t i = 0; i < recorder.ends.size(); ++i) {
      EXPECT_FALSE(recorder.starts[i] < tb && recorder.ends[i] > tb) << "a step crosses tb";
    }
    EXPECT_NEAR(y[0], system.Exact(0.5, 1.0), 1e-13);
    EXPECT_TRUE(recorder.all_finite);
  }
}

// Fixed steps with step_s: each interval between breakpoints is split into equal steps
// no longer than step_s. [0, 0.3137] with 0.01 -> 32 steps of 0.3137/32, then
// [0.3137, 1] -> 69 steps of 0.6863/69. Reference: that arithmetic.
TEST(BreakpointTest, FixedStepSplitsIntervalsIntoEqualSteps) {
  Kink system(0.3137);
  VectorX<double> y(1);
  y << 0.0;
  StepRecorder<double> recorder;
  const IntegratorStats stats =
      Integrate(system, 0.0, 1.0, &y, Options(IntegratorKind::kRk4, 0.01), recorder);
  EXPECT_EQ(stats.steps, 32 + 69);
  EXPECT_NEAR(stats.min_step_s, 0.3137 / 32, 1e-15);
  EXPECT_NEAR(stats.max_step_s, 0.6863 / 69, 1e-15);
  EXPECT_EQ(stats.rhs_evaluations, 4 * stats.steps + 1);  // dense output: +1 in the run
}

}  // namespace integrators_test
}  // namespace cablefit
