// Tests of the time integrators (src/integrate.h) at their limits, on small systems with
// closed-form solutions (tests/integrator_test_systems.h): stiff stability of SDIRK3
// (fixed grid and adaptive), divergence and max_steps errors, bad options, the explicit
// stability caps, derivatives of the discrete scheme through ceres::Jet compared with
// central finite differences, and SDIRK3's retries of a Newton iterate outside the
// model's domain.
#include <gtest/gtest.h>

#include "tests/integrator_test_systems.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace integrator_limits_test {

using namespace integrator_testing;  // the test systems and helpers
// ---------------------------------------------------------------------------------------
// Stiff system, eigenvalues -1 and -1e4, h = 0.01 (h |lambda| = 100). Reference: the
// exact modal solution at t = 1. SDIRK3 is L-stable: the fast mode is damped by
// |R(-100)| ~ 0.01 per step and the slow mode's error is its O(h^3) global error, about
// 3e-7 here; asserted < 1e-6. The grid (src/integrator_sdirk3.h) is the graded start
// h/16 .. h/2 and 100 equal steps; its iteration matrix is refreshed at each new step
// length and every 10 steps, so at most 5 + 100 / 10 Jacobians and LUs (the system is
// linear and J exact: fewer would do, the policy is the fit's). RK4 at the same step is outside its stability region
// (|h lambda| = 100 > 2.78) and must stop with a NumericalError, never a NaN.
TEST(StiffTest, Sdirk3StableAndAccurateWhereRk4Diverges) {
  StiffLinear system;
  const Eigen::Vector2d y0(1.0, 0.0);
  VectorX<double> y = y0;
  StepRecorder<double> recorder;
  const IntegratorStats stats =
      Integrate(system, 0.0, 1.0, &y, Options(IntegratorKind::kSdirk3, 0.01), recorder);
  const double error = (y - StiffLinear::Exact(y0, 1.0)).norm();
  std::printf("  stiff sdirk3 err=%.3e steps=%ld newton=%ld jac=%ld lu=%ld rhs=%ld\n", error,
              stats.steps, stats.newton_iterations, stats.jacobian_evaluations,
              stats.lu_factorizations, stats.rhs_evaluations);
  EXPECT_LT(error, 1e-6);
  EXPECT_EQ(stats.steps, static_cast<long>(internal::GradedSteps(1.0, 0.01).size()));
  EXPECT_EQ(stats.rejected_steps, 0);
  EXPECT_LE(stats.jacobian_evaluations, 5 + 100 / 10);
  EXPECT_EQ(stats.lu_factorizations, stats.jacobian_evaluations);
  EXPECT_EQ(stats.rhs_evaluations, stats.newton_iterations + 1);
  EXPECT_LE(stats.newton_iterations, 2 * 3 * stats.steps);  // linear: <= 2 per stage
  EXPECT_TRUE(recorder.all_finite);

  VectorX<double> y_rk4 = y0;
  try {
    Integrate(system, 0.0, 1.0, &y_rk4, Options(IntegratorKind::kRk4, 0.01), NoObserver());
    ADD_FAILURE() << "RK4 at h |lambda| = 100 did not diverge";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stiff y"), std::string::npos) << e.what();
  }
  EXPECT_EQ(y_rk4, VectorX<double>(y0)) << "a failed run leaves the state untouched";
}

// Adaptive SDIRK3 (step doubling, the default without step_s) on the stiff system: after
// the fast transient the step grows far beyond the explicit limit 2.8e-4 (asserted: the
// largest step > 100 / |lambda_fast|), and the error at t = 1 follows rtol (asserted
// within 100 rtol; reference: the exact modal solution).
TEST(StiffTest, AdaptiveSdirk3TakesLargeSteps) {
  for (double rtol : {1e-4, 1e-6}) {
    StiffLinear system;
    const Eigen::Vector2d y0(1.0, 0.0);
    VectorX<double> y = y0;
    IntegratorOptions options = Options(IntegratorKind::kSdirk3);
    options.rtol = rtol;
    options.atol = rtol * 1e-3;
    const IntegratorStats stats = Integrate(system, 0.0, 1.0, &y, options, StepRecorder<double>{});
    const double error = (y - StiffLinear::Exact(y0, 1.0)).norm();
    std::printf("  adaptive sdirk3 rtol=%.0e err=%.3e steps=%ld rejected=%ld max h=%.3g lu=%ld\n",
                rtol, error, stats.steps, stats.rejected_steps, stats.max_step_s,
                stats.lu_factorizations);
    EXPECT_LT(error, 100 * rtol);
    EXPECT_GT(stats.max_step_s, 100 / -StiffLinear::kFast);
  }
}

// ---------------------------------------------------------------------------------------
// Divergence. Reference: y = 1/(1 - t) is singular at t = 1. Every scheme must stop with
// a NumericalError whose message names the component and a time within 0.05 of 1 (the
// fixed step is 1e-3; the adaptive ones shrink their steps towards the singularity), and
// the observer must never have seen a non-finite value.
TEST(DivergenceTest, BlowUpGivesNumericalErrorNamingTimeAndComponent) {
  // Not RK4 without step_s: its default step is a stability limit (h = 1.13 s at
  // y = 1 here), not an accuracy control, and steps over the singularity to a finite
  // (wrong) value, which no integrator can detect.
  std::vector<IntegratorOptions> runs = {
      Options(IntegratorKind::kRk4, 1e-3), Options(IntegratorKind::kAbm4, 1e-3),
      Options(IntegratorKind::kBs3), Options(IntegratorKind::kSdirk3, 1e-3),
      Options(IntegratorKind::kSdirk3)};
  for (const IntegratorOptions& options : runs) {
    BlowUp system;
    VectorX<double> y(1);
    y << 1.0;
    StepRecorder<double> recorder;
    SCOPED_TRACE(std::string(Name(options.kind)) +
                 (IsGiven(options.step_s) ? " fixed" : " default"));
    try {
      Integrate(system, 0.0, 2.0, &y, options, recorder);
      ADD_FAILURE() << "no error";
    } catch (const NumericalError& e) {
      const std::string message = e.what();
      std::printf("  %s\n", message.c_str());
      EXPECT_NE(message.find("blow-up amplitude"), std::string::npos) << message;
      EXPECT_NEAR(TimeInMessage(message), 1.0, 0.05) << message;
      EXPECT_NE(message.find(Name(options.kind)), std::string::npos) << message;
    }
    EXPECT_TRUE(recorder.all_finite);
    EXPECT_EQ(y[0], 1.0);
  }
}

// max_steps: 1 s at 1e-3 s needs 1000 steps; with max_steps = 10 every scheme must stop
// with a NumericalError naming max_steps.
TEST(DivergenceTest, MaxStepsExceeded) {
  for (IntegratorKind kind : {IntegratorKind::kRk4, IntegratorKind::kAbm4, IntegratorKind::kBs3,
                              IntegratorKind::kSdirk3}) {
    Oscillator<double> system(1.0);
    VectorX<double> y(2);
    y << 1.0, 0.0;
    IntegratorOptions options = kind == IntegratorKind::kBs3 ? Bs3Fixed(1e-3) : Options(kind, 1e-3);
    options.max_steps = 10;
    StepRecorder<double> recorder;
    try {
      Integrate(system, 0.0, 1.0, &y, options, recorder);
      ADD_FAILURE() << Name(kind) << ": no error";
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("max_steps = 10"), std::string::npos) << e.what();
    }
    EXPECT_EQ(recorder.ends.size(), 10u) << Name(kind);
  }
}

// Bad arguments are InputErrors, not NumericalErrors.
TEST(DivergenceTest, BadOptionsAreInputErrors) {
  Oscillator<double> system(1.0);
  VectorX<double> y(2);
  y << 1.0, 0.0;
  EXPECT_THROW(Integrate(system, 1.0, 0.0, &y, Options(IntegratorKind::kRk4), NoObserver()),
               InputError);
  EXPECT_THROW(Integrate(system, 0.0, 1.0, &y, Options(IntegratorKind::kRk4, -1.0), NoObserver()),
               InputError);
  VectorX<double> wrong(3);
  wrong.setZero();
  EXPECT_THROW(Integrate(system, 0.0, 1.0, &wrong, Options(IntegratorKind::kRk4), NoObserver()),
               InputError);
  Oscillator<Jet2> jet_system(Jet2(1.0));
  VectorX<Jet2> yj(2);
  yj << Jet2(1.0), Jet2(0.0);
  EXPECT_THROW(Integrate(jet_system, 0.0, 1.0, &yj, Options(IntegratorKind::kSdirk3), NoObserver()),
               InputError);
  // An empty interval is no error and takes no step.
  EXPECT_EQ(Integrate(system, 1.0, 1.0, &y, Options(IntegratorKind::kRk4), NoObserver()).steps, 0);
}

// ---------------------------------------------------------------------------------------
// Stability caps from MaxFrequency. Reference: model.md §4.1, h omega_max = safety beta
// with beta = 2.828 (RK4), sqrt(3) (BS3 hard cap), 0.25 (ABM4, integrator_abm4.h); the
// oscillator's omega_max is w. RK4 takes exactly that h (the last one or two steps of
// the run are shortened to land on t1, never below h/2); BS3 with a loose tolerance is
// held at the cap; ABM4 splits the run into equal steps no longer than its target.
TEST(StabilityCapTest, StepFromMaxFrequency) {
  const double w = 50.0, safety = 0.8;
  {
    Oscillator<double> system(w);
    VectorX<double> y(2);
    y << 1.0, 0.0;
    const IntegratorStats stats =
        Integrate(system, 0.0, 1.0, &y, Options(IntegratorKind::kRk4), NoObserver());
    const double h = safety * 2.828 / w;
    EXPECT_DOUBLE_EQ(stats.max_step_s, h);
    EXPECT_GE(stats.min_step_s, 0.5 * h);
    EXPECT_EQ(stats.steps, static_cast<long>(std::ceil(1.0 / h)));
    EXPECT_EQ(stats.rhs_evaluations, 4 * stats.steps + 1);
    // h w = 2.26 is inside RK4's stability region (|R(2.26 i)| = 0.57): the mode decays.
    EXPECT_LT(std::hypot(y[0], y[1] / w), 1.0);
  }
  {
    Oscillator<double> system(w);
    VectorX<double> y(2);
    y << 1.0, 0.0;
    IntegratorOptions options = Options(IntegratorKind::kBs3);
    options.rtol = 1e-1;
    options.atol = 1e-1;
    const IntegratorStats stats = Integrate(system, 0.0, 1.0, &y, options, NoObserver());
    const double cap = safety * std::sqrt(3.0) / w;
    std::printf("  bs3 loose: max h=%.6g cap=%.6g steps=%ld\n", stats.max_step_s, cap, stats.steps);
    EXPECT_LE(stats.max_step_s, cap * (1 + 1e-12));
    EXPECT_GE(stats.max_step_s, cap * (1 - 1e-12));
  }
  {
    Oscillator<double> system(w);
    VectorX<double> y(2);
    y << 1.0, 0.0;
    const IntegratorStats stats =
        Integrate(system, 0.0, 1.0, &y, Options(IntegratorKind::kAbm4), NoObserver());
    const double target = 0.25 * safety / w;
    EXPECT_LE(stats.max_step_s, target * (1 + 1e-12));
    EXPECT_NEAR(stats.max_step_s, 1.0 / std::ceil(1.0 / target), 1e-15);
    EXPECT_NEAR(stats.min_step_s, stats.max_step_s, 1e-15);
    // 2 Rhs per PECE step, 4 per RK4 start step (3 of them), + 1 at t0.
    EXPECT_EQ(stats.rhs_evaluations, 2 * (stats.steps - 3) + 4 * 3 + 1);
  }
}

// x'' = -w(t)^2 x with w = 1 + t: MaxFrequency rises with time. With reestimate_every = 1
// every step must respect the limit at its own start, h w(t) <= safety beta (for ABM4 by
// re-splitting and restarting, visible as extra RK4 start steps in the Rhs count).
class Chirp {
 public:
  using Scalar = double;
  int Size() const { return 2; }
  void Rhs(double t, const double* y, double* f) const {
    f[0] = y[1];
    f[1] = -(1 + t) * (1 + t) * y[0];
  }
  double MaxFrequency(double t, const double*) const { return 1 + t; }
  std::vector<double> Breakpoints() const { return {}; }
  std::string DescribeComponent(int i) const { return i == 0 ? "chirp x" : "chirp v"; }
};

TEST(StabilityCapTest, ReestimationFollowsRisingFrequency) {
  struct Case {
    IntegratorKind kind;
    double beta;
  };
  for (Case c : {Case{IntegratorKind::kRk4, 2.828}, Case{IntegratorKind::kAbm4, 0.25},
                 Case{IntegratorKind::kBs3, std::sqrt(3.0)}}) {
    Chirp system;
    VectorX<double> y(2);
    y << 1.0, 0.0;
    IntegratorOptions options = Options(c.kind);
    options.reestimate_every = 1;
    options.rtol = 1.0;  // BS3: loose, so that the cap is what limits the step
    double worst = 0;
    const IntegratorStats stats =
        Integrate(system, 0.0, 10.0, &y, options, [&](const DenseStep<double>& step) {
          worst = std::max(worst, (step.t1 - step.t0) * (1 + step.t0) / (0.8 * c.beta));
        });
    std::printf("  chirp %s: steps=%ld rhs=%ld max h w / (safety beta) = %.12f\n", Name(c.kind),
                stats.steps, stats.rhs_evaluations, worst);
    EXPECT_LE(worst, 1 + 1e-9) << Name(c.kind);
    EXPECT_GT(worst, 0.9) << Name(c.kind);
    if (c.kind == IntegratorKind::kAbm4) {
      EXPECT_GT(stats.rhs_evaluations, 2 * stats.steps + 7);  // restarts happened
    }
  }
}

// ABM4-PECE is weakly unstable on the imaginary axis (model.md §4.1: growth per step
// ~ 1 + 0.16 (h omega)^6). At its default h omega = 0.2 the amplitude of an undamped
// oscillator must grow by less than 2x over 5e4 steps (prediction: exp(5e4 * 1e-5) =
// 1.65), while RK4 at its own default (h omega = 2.26) decays (|R| < 1 there).
TEST(StabilityCapTest, Abm4DefaultGrowthIsBounded) {
  Oscillator<double> system(1.0);
  VectorX<double> y(2);
  y << 1.0, 0.0;
  const double t1 = 5e4 * 0.2;
  const IntegratorStats stats =
      Integrate(system, 0.0, t1, &y, Options(IntegratorKind::kAbm4), NoObserver());
  const double amplitude = y.norm();
  std::printf("  abm4 default: %ld steps, amplitude %.4f\n", stats.steps, amplitude);
  EXPECT_LT(amplitude, 2.0);
  EXPECT_GT(amplitude, 1.0);  // it does grow: the paper's "strongly stable" is false
}

// ---------------------------------------------------------------------------------------
// Derivatives through ceres::Jet. Reference: central finite differences of double runs
// with the same options, delta = 1e-6 relative (FD truncation ~1e-12, round-off ~1e-10,
// both far below the asserted 1e-6 relative). RK4 with step_s has steps independent of
// w, so the Jet derivative is the exact derivative of the same discrete map. For BS3 the
// steps depend on w through ValueOf and are held fixed by the Jet; the finite difference
// also sees the step changes, whose effect is of the order of the local error (rtol =
// 1e-10 here), below the 1e-6 tolerance. ABM4 (fixed step) is included as a bonus.
// Parameters: dual 0 = d/dw, dual 1 = d/dx0.
TEST(JetTest, DerivativeOfFinalStateMatchesFiniteDifference) {
  const double w = 2.0, t1 = 3.0;
  for (IntegratorKind kind : {IntegratorKind::kRk4, IntegratorKind::kBs3, IntegratorKind::kAbm4}) {
    const bool bs3 = kind == IntegratorKind::kBs3;
    IntegratorOptions options = Options(kind, 0.01);
    if (bs3) {
      options = Options(IntegratorKind::kBs3);
      options.rtol = 1e-10;
      options.atol = 1e-13;
    }
    Oscillator<Jet2> system(Jet2(w, 0));
    VectorX<Jet2> y(2);
    y << Jet2(1.0, 1), Jet2(0.0);
    StepRecorder<Jet2> recorder;
    Integrate(system, 0.0, t1, &y, options, recorder);
    EXPECT_TRUE(recorder.all_finite);

    auto run = [&](double omega, double x0) {
      Oscillator<double> s(omega);
      VectorX<double> yd(2);
      yd << x0, 0.0;
      Integrate(s, 0.0, t1, &yd, options, NoObserver());
      return yd;
    };
    const double dw = 1e-6 * w, dx = 1e-6;
    const VectorX<double> fd_w = (run(w + dw, 1.0) - run(w - dw, 1.0)) / (2 * dw);
    const VectorX<double> fd_x = (run(w, 1.0 + dx) - run(w, 1.0 - dx)) / (2 * dx);
    const VectorX<double> value = run(w, 1.0);
    for (int i = 0; i < 2; ++i) {
      SCOPED_TRACE(std::string(Name(kind)) + " component " + std::to_string(i));
      EXPECT_EQ(y[i].a, value[i]);  // the Jet run takes the same steps as the double run
      EXPECT_NEAR(y[i].v[0], fd_w[i], 1e-6 * std::abs(fd_w[i]));
      EXPECT_NEAR(y[i].v[1], fd_x[i], 1e-6 * std::abs(fd_x[i]));
      std::printf("  %s d y%d/dw: jet %.12g fd %.12g\n", Name(kind), i, y[i].v[0], fd_w[i]);
    }
    // And both agree with the analytic d x / d w = -x0 t sin(w t) to the scheme's accuracy.
    EXPECT_NEAR(y[0].v[0], -t1 * std::sin(w * t1), 1e-5);
  }
}

// The dense output works on Jets too (the interpolant is linear in the end values).
TEST(JetTest, DenseOutputOfJets) {
  Oscillator<Jet2> system(Jet2(2.0, 0));
  VectorX<Jet2> y(2), mid(2);
  y << Jet2(1.0, 1), Jet2(0.0);
  Integrate(system, 0.0, 1.0, &y, Options(IntegratorKind::kRk4, 0.01),
            [&](const DenseStep<Jet2>& step) { step.Evaluate(0.5 * (step.t0 + step.t1), &mid); });
  EXPECT_TRUE(std::isfinite(mid[0].v[0]));
}

// A Newton iterate outside the model's domain is a failed Newton iteration: both SDIRK3
// variants retry (smaller steps) instead of stopping the run. Reference: the exact
// solution 1/sqrt(1 + 2t) = 0.2182 at t = 10. The fixed-grid variant, at steps of
// 0.6-5 s, must finish with a halved step and a value in (0, 1), where the exact solution
// decays (its accuracy at such steps is not the subject: 0.16 here); the adaptive one,
// at rtol 1e-6, within 1e-4 (its global error is ~1e-5).
TEST(Sdirk3Test, NewtonIterateOutsideTheDomainIsRetried) {
  const BoundedCubicDecay system;
  const double exact = 1.0 / std::sqrt(21.0);
  {
    VectorX<double> y(1);
    y << 1.0;
    IntegratorOptions options = Options(IntegratorKind::kSdirk3, 10.0);
    const IntegratorStats stats = IntegrateSdirk3Grid(system, system, 0.0, 10.0, &y, options, NoObserver());
    EXPECT_GE(stats.rejected_steps, 1);
    EXPECT_GT(y[0], 0.0);
    EXPECT_LT(y[0], 1.0);
  }
  {
    VectorX<double> y(1);
    y << 1.0;
    IntegratorOptions options;
    options.kind = IntegratorKind::kSdirk3;
    options.rtol = 1e-6;
    options.max_step_s = 10.0;
    Integrate(system, 0.0, 10.0, &y, options, NoObserver());
    EXPECT_NEAR(y[0], exact, 1e-4);
  }
}

}  // namespace integrator_limits_test
}  // namespace cablefit
