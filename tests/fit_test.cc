// Identification tests (issue 3): recovery of known coefficients from data simulated by
// the model itself, without noise (to 1e-6 relative: the optimum is exact, so what
// remains is the solver's tolerance) and with 1% Gaussian noise (each estimate within 3
// reported standard errors: a 99.7% statement per parameter); exact Jacobians against
// finite differences; and the identifiability warnings.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "fit/experiment_cost.h"
#include "fit/fit.h"
#include "src/model_sampler.h"
#include "src/case_file.h"
#include "src/error.h"
#include "tests/payout_experiment.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace fit_test {

// The cost's parameter blocks in these tests: the coefficients and one clock.
constexpr int kBlocks = kNumCoefficients + 1;

using testing::DataPath;

// A history of quantity q simulated with coefficients c at `count` times in (0, T].
MeasuredHistory Simulated(const CaseSpec& spec, const Coefficients<double>& c, Quantity q, int count,
                          double noise_fraction, std::mt19937* rng, const std::string& label) {
  MeasuredHistory h;
  h.label = label;
  h.quantity = q;
  h.file = "(simulated)";
  for (int k = 1; k <= count; ++k) h.time_s.push_back(spec.numerics.duration_s * k / count);
  std::vector<SampleRequest> requests;
  for (double t : h.time_s) requests.push_back({q, t});
  h.value = SampleModel(spec, c, requests).value;
  double scale = 0;
  for (double v : h.value) scale = std::max(scale, std::fabs(v));
  if (noise_fraction > 0) {
    std::normal_distribution<double> noise(0.0, noise_fraction * scale);
    for (double& v : h.value) v += noise(*rng);
    h.sigma = noise_fraction * scale;
  } else {
    h.sigma = 0.01 * scale;  // any positive sigma: the noise-free optimum does not depend on it
  }
  return h;
}

Experiment MakeExperiment(const std::string& name, CaseSpec spec) {
  Experiment e;
  e.name = name;
  e.spec = std::move(spec);
  return e;
}

// The data are simulated with the very discretisation the fit uses (a fixed step, as
// Fit() itself would freeze one), so that the noise-free optimum is exact.
using testing::RubberPayout;

CaseSpec NylonBuoy() {
  CaseSpec spec = ReadCaseFile(DataPath("data/cases/meggitt_nylon_buoy_relaxation.toml"));
  spec.numerics.nodes = 8;  // a cheaper discretisation: the data come from the same one
  spec.numerics.duration_s = 3.0;
  spec.numerics.step_s = 2e-4;
  return spec;
}

// The buoy with all five sphere and tension histories simulated at the truth.
Experiment BuoyExperiment(const Coefficients<double>& truth, double noise, std::mt19937* rng) {
  Experiment e = MakeExperiment("buoy", NylonBuoy());
  for (Quantity q : {Quantity::kSphereX, Quantity::kSphereY, Quantity::kSphereVx, Quantity::kSphereVy,
                     Quantity::kTopTension})
    e.histories.push_back(Simulated(e.spec, truth, q, 100, noise, rng, QuantityName(q)));
  return e;
}

const FittedParameter& Find(const FitResult& r, const std::string& coefficient) {
  for (const FittedParameter& p : r.parameters)
    if (p.coefficient == coefficient) return p;
  throw std::runtime_error("no parameter " + coefficient);
}

bool HasWarning(const FitResult& r, const std::string& text) {
  for (const std::string& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TEST(Recovery, NoiseFreeRubberPayout) {
  // The vertical test identifies EA, Ct and CD (Cn and Cm do nothing along the cable).
  std::mt19937 rng(1);
  CaseSpec spec = RubberPayout();
  const Coefficients<double> truth{9.5, 1.35, 0.01, 1.0, 0.55, 0.5};
  Experiment e = MakeExperiment("payout", spec);
  e.histories.push_back(Simulated(spec, truth, Quantity::kTopTension, 120, 0.0, &rng, "top"));
  // Start from the case's handbook values (EA 9, Ct 0 -> 0.005, CD 0.5).
  e.spec.cable.Ct = 0.005;
  FitSettings settings;
  settings.free = {true, false, true, false, true, false};
  const FitResult r = Fit({e}, settings);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(Find(r, "EA").value / 9.5, 1.0, 1e-6);
  EXPECT_NEAR(Find(r, "Ct").value / 0.01, 1.0, 1e-6);
  EXPECT_NEAR(Find(r, "CD").value / 0.55, 1.0, 1e-6);
  EXPECT_LT(r.final_cost, 1e-12);
}

TEST(Recovery, NoiseFreeBuoyAllFive) {
  // The 2-D buoy: position and velocity histories identify all five, from starts 15% off.
  std::mt19937 rng(2);
  Experiment e = BuoyExperiment({1050.0, 1.35, 0.012, 1.0, 0.45, 0.5}, 0.0, &rng);
  e.spec.cable.EA_N = 1050.0 * 0.85;
  e.spec.cable.Cn = 1.35 * 1.15;
  e.spec.cable.Ct = 0.012 * 0.85;
  e.spec.cable.Cm = 1.0 * 1.15;
  e.spec.sphere.CD = 0.45 * 0.85;
  const FitResult r = Fit({e}, FitSettings{});
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(Find(r, "EA").value / 1050.0, 1.0, 1e-6);
  EXPECT_NEAR(Find(r, "Cn").value / 1.35, 1.0, 1e-6);
  EXPECT_NEAR(Find(r, "Ct").value / 0.012, 1.0, 1e-6);
  EXPECT_NEAR(Find(r, "Cm").value / 1.0, 1.0, 1e-6);
  EXPECT_NEAR(Find(r, "CD").value / 0.45, 1.0, 1e-6);
}

TEST(Recovery, OnePercentNoiseWithinThreeStandardErrors) {
  std::mt19937 rng(3);
  Experiment e = BuoyExperiment({1050.0, 1.35, 0.012, 1.0, 0.45, 0.5}, 0.01, &rng);
  const FitResult r = Fit({e}, FitSettings{});
  EXPECT_TRUE(r.converged) << r.termination;
  const double truths[] = {1050.0, 1.35, 0.012, 1.0, 0.45};
  const char* names[] = {"EA", "Cn", "Ct", "Cm", "CD"};
  for (int k = 0; k < 5; ++k) {
    const FittedParameter& p = Find(r, names[k]);
    if (!p.identifiable) continue;  // reported as such; checked in the identifiability tests
    ASSERT_TRUE(IsGiven(p.std_error)) << names[k];
    EXPECT_LT(std::fabs(p.value - truths[k]), 3 * p.std_error)
        << names[k] << " = " << p.value << " +- " << p.std_error << ", truth " << truths[k];
  }
}

// Honest uncertainties: over many noise draws, z = (value - truth) / std_error must be
// standard normal, or the reported errors are too small (spread > 1) or too large
// (spread < 1). 40 draws of the rubber payout with 1% Gaussian noise of known sigma, EA
// and CD free (both identifiable, away from bounds). Reference: for n = 40 draws of
// N(0, 1) the sample standard deviation lies in 1 +- 2.58 / sqrt(2 n) = [0.71, 1.29] and
// the mean in +- 2.58 / sqrt(n) = +-0.41, each with 99% probability; errors reported 30%
// wrong would fail. The seeds are fixed, so the outcome is too.
TEST(Recovery, StandardErrorsAreCalibratedOverNoiseDraws) {
  constexpr int kDraws = 40;
  const CaseSpec spec = RubberPayout();
  const Coefficients<double> truth{9.5, 1.35, 0.0, 1.0, 0.55, 0.5};
  FitSettings settings;
  settings.free = {true, false, false, false, true, false};  // EA, CD
  std::vector<double> z[2];
  for (int draw = 0; draw < kDraws; ++draw) {
    std::mt19937 rng(1000 + draw);
    Experiment e = MakeExperiment("payout", spec);
    e.histories.push_back(Simulated(spec, truth, Quantity::kTopTension, 80, 0.01, &rng, "top"));
    const FitResult r = Fit({e}, settings);
    ASSERT_TRUE(r.converged) << "draw " << draw << ": " << r.termination;
    const FittedParameter& ea = Find(r, "EA");
    const FittedParameter& cd = Find(r, "CD");
    ASSERT_TRUE(IsGiven(ea.std_error) && IsGiven(cd.std_error)) << "draw " << draw;
    z[0].push_back((ea.value - truth.EA) / ea.std_error);
    z[1].push_back((cd.value - truth.CD) / cd.std_error);
  }
  const char* names[] = {"EA", "CD"};
  for (int k = 0; k < 2; ++k) {
    double mean = 0, square = 0;
    for (double v : z[k]) mean += v / kDraws;
    for (double v : z[k]) square += (v - mean) * (v - mean) / (kDraws - 1);
    const double spread = std::sqrt(square);
    EXPECT_NEAR(mean, 0.0, 2.58 / std::sqrt(kDraws)) << names[k] << ": biased";
    EXPECT_GT(spread, 1.0 - 2.58 / std::sqrt(2.0 * kDraws)) << names[k] << ": reported errors too large";
    EXPECT_LT(spread, 1.0 + 2.58 / std::sqrt(2.0 * kDraws)) << names[k] << ": reported errors too small";
    std::cout << names[k] << ": z mean " << mean << ", spread " << spread << " over " << kDraws << " draws\n";
  }
}

TEST(Identifiability, VerticalTestCannotSeeNormalDragOrAddedMass) {
  std::mt19937 rng(4);
  CaseSpec spec = RubberPayout();
  Experiment e = MakeExperiment("payout", spec);
  e.histories.push_back(Simulated(spec, {9.5, 1.35, 0.01, 1.0, 0.55, 0.5}, Quantity::kTopTension, 80, 0.01, &rng, "top"));
  const FitResult r = Fit({e}, FitSettings{});
  EXPECT_FALSE(Find(r, "Cn").identifiable);
  EXPECT_FALSE(Find(r, "Cm").identifiable);
  EXPECT_FALSE(IsGiven(Find(r, "Cn").std_error));
  EXPECT_TRUE(HasWarning(r, "Cn [")) << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(HasWarning(r, "not identifiable"));
}

TEST(Identifiability, ZeroTangentialDragSitsAtItsBound) {
  // Ct's truth is 0 (the paper's rubber): the noisy data push it below 0 half the time; at
  // the bound no Gaussian interval applies, and the fit must say so.
  std::mt19937 rng(5);
  CaseSpec spec = RubberPayout();
  Experiment e = MakeExperiment("payout", spec);
  for (int attempt = 0; attempt < 8; ++attempt) {
    e.histories = {Simulated(spec, {9.0, 1.35, 0.0, 1.0, 0.5, 0.5}, Quantity::kTopTension, 80, 0.01, &rng, "top")};
    FitSettings settings;
    settings.free = {true, false, true, false, true, false};
    const FitResult r = Fit({e}, settings);
    const FittedParameter& ct = Find(r, "Ct");
    if (ct.value > 1e-9) continue;  // this noise draw wanted Ct > 0: draw again
    EXPECT_FALSE(ct.identifiable);
    EXPECT_TRUE(HasWarning(r, "ended at its bound")) << ::testing::PrintToString(r.warnings);
    return;
  }
  FAIL() << "no noise draw put Ct at its bound";
}

// The cost's Jacobian (Jets through the simulation, dense-output time derivative for the
// shift) against central differences of its own residuals. The step is fixed: by
// default RK4's step follows omega_max, which depends on EA and the state, and the Jets
// differentiate the scheme with its steps held (the derivative Ceres needs), while finite
// differences would also see the truncation error move with the steps.
void CheckJacobian(CaseSpec spec, Quantity q, double step_s) {
  spec.numerics.step_s = step_s;
  std::mt19937 rng(6);
  Experiment e = MakeExperiment("check", spec);
  const Coefficients<double> c{spec.cable.EA_N, spec.cable.Cn, std::max(spec.cable.Ct, 0.01), spec.cable.Cm,
                               spec.sphere.CD, spec.sphere.CLm};
  e.histories.push_back(Simulated(spec, c, q, 40, 0.01, &rng, "h"));
  // The solver's variables are scaled, p = scale u (fit/fit_problem.h): check the Jacobian in u
  // with non-trivial scales, so that the scaling of values and columns is covered too.
  // The seabed's friction: none in these cases, a zero column at any step.
  const std::vector<double> scales = {c.EA, c.Cn, c.Ct, c.Cm, c.CD, c.CLm, 0.01, 0.01};
  ExperimentCost cost(e, {e.histories[0].sigma}, scales);
  const double physical[kBlocks] = {c.EA * 1.02, c.Cn * 1.05, c.Ct * 1.1, c.Cm * 0.95, c.CD * 1.05, c.CLm * 0.9, 0.0, 0.003};
  double params[kBlocks];
  for (int k = 0; k < kBlocks; ++k) params[k] = physical[k] / scales[k];
  double* blocks[kBlocks];
  for (int k = 0; k < kBlocks; ++k) blocks[k] = &params[k];
  const int m = cost.num_residuals();
  std::vector<double> r(m), jac_storage(kBlocks * m);
  double* jacobians[kBlocks];
  for (int k = 0; k < kBlocks; ++k) jacobians[k] = &jac_storage[k * m];
  ASSERT_TRUE(cost.Evaluate(blocks, r.data(), jacobians)) << cost.last_error();
  // Central differences need a step that suits the parameter: EA moves the phase of the
  // released buoy's axial ringing (up to 1e4 rad/s), so large EA steps leave the linear
  // range, while Ct and Cm act weakly and their small steps drown in the runs' round-off
  // (~1e-10 relative, amplified by the same ringing). So scan relative steps 1e-2 ..
  // 1e-7 and require that at the best one every derivative agrees with the Jets to 1e-3
  // of the column's scale; a wrong derivative agrees at no step.
  for (int k = 0; k < kBlocks; ++k) {
    double best = INFINITY;
    int worst_residual = -1;
    for (double relative : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) {
      const double h = relative * std::max(std::fabs(params[k]), 1e-2);
      std::vector<double> rp(m), rm(m), fd(m);
      const double saved = params[k];
      params[k] = saved + h;
      ASSERT_TRUE(cost.Evaluate(blocks, rp.data(), nullptr));
      params[k] = saved - h;
      ASSERT_TRUE(cost.Evaluate(blocks, rm.data(), nullptr));
      params[k] = saved;
      double scale = 1e-9, error = 0;
      int where = 0;
      for (int i = 0; i < m; ++i) {
        fd[i] = (rp[i] - rm[i]) / (2 * h);
        scale = std::max(scale, std::fabs(fd[i]));
      }
      for (int i = 0; i < m; ++i)
        if (std::fabs(jacobians[k][i] - fd[i]) > error) error = std::fabs(jacobians[k][i] - fd[i]), where = i;
      if (error / scale < best) best = error / scale, worst_residual = where;
    }
    EXPECT_LT(best, 1e-3) << QuantityName(q) << " parameter " << k << " (worst residual " << worst_residual << ")";
  }
}

TEST(Jacobian, RubberPayout) { CheckJacobian(RubberPayout(), Quantity::kTopTension, 2e-3); }
TEST(Jacobian, NylonReelIn) {
  CaseSpec spec = ReadCaseFile(DataPath("data/cases/ward_nylon_reelin.toml"));
  spec.numerics.duration_s = 2.0;
  CheckJacobian(spec, Quantity::kTopTension, 5e-4);
}
TEST(Jacobian, NylonBuoy) {
  CheckJacobian(NylonBuoy(), Quantity::kSphereX, 1e-4);
  CheckJacobian(NylonBuoy(), Quantity::kTopTension, 1e-4);
}
TEST(Jacobian, RubberAnchorLast) {
  CaseSpec spec = ReadCaseFile(DataPath("data/cases/meggitt_rubber_anchor_last.toml"));
  spec.numerics.nodes = 10;
  spec.numerics.duration_s = 1.5;
  CheckJacobian(spec, Quantity::kSphereVy, 5e-4);
  // The fixed-end tension through the slack phase: the smooth law's automatic delta moves
  // with EA unless held (src/model_sampler.h), which showed here as a 2.4% EA mismatch.
  CheckJacobian(spec, Quantity::kTopTension, 5e-4);
}

// The coefficient derivatives computed in chunks of directions (two threads splitting
// them evenly, or one pass of the smallest Jet that holds them) equal the six-direction
// pass bit for bit, through SDIRK3's Newton iteration (which tests convergence on the values
// alone) as through RK4: so fits do not depend on the thread count. Reference: the
// six-direction pass itself; tolerance: none (exact equality).
TEST(Jacobian, ChunkedDirectionsAreBitIdentical) {
  std::mt19937 rng(11);
  for (IntegratorKind kind : {IntegratorKind::kSdirk3, IntegratorKind::kRk4}) {
    CaseSpec spec = NylonBuoy();
    spec.numerics.integrator = kind;
    spec.numerics.step_s = kind == IntegratorKind::kSdirk3 ? 4e-3 : 2e-4;
    spec.numerics.duration_s = 1.5;
    Experiment e = MakeExperiment("chunks", spec);
    const Coefficients<double> c{spec.cable.EA_N, spec.cable.Cn, 0.01, spec.cable.Cm, spec.sphere.CD, spec.sphere.CLm};
    e.histories.push_back(Simulated(spec, c, Quantity::kTopTension, 40, 0.01, &rng, "tension"));
    std::vector<double> params = {c.EA * 1.02, c.Cn * 1.05, c.Ct * 1.1, c.Cm * 0.95, c.CD * 1.05, c.CLm * 0.9, 0.0, 0.0};
    double* blocks[kBlocks];
    for (int k = 0; k < kBlocks; ++k) blocks[k] = &params[k];
    const int m = static_cast<int>(e.histories[0].time_s.size());
    auto evaluate = [&](bool parallel, const std::vector<int>& wanted, std::vector<double>* r) {
      ExperimentCost cost(e, {e.histories[0].sigma}, {}, parallel);
      std::vector<double> storage(kBlocks * m, -1.0);
      double* jacobians[kBlocks] = {};
      for (int k : wanted) jacobians[k] = &storage[k * m];
      r->assign(m, 0.0);
      EXPECT_TRUE(cost.Evaluate(blocks, r->data(), jacobians)) << cost.last_error();
      return storage;
    };
    std::vector<double> r6;
    const std::vector<double> all = evaluate(false, {0, 1, 2, 3, 4, 5, 6}, &r6);
    // Every split the cost makes: one pass of Jet2/3/6, six and one for all seven, or two
    // threads with 4+3, 3+3, 3+2, 2+2, 2+1 directions.
    const std::vector<std::pair<bool, std::vector<int>>> splits = {
        {true, {0, 1, 2, 3, 4, 5, 6}}, {true, {0, 1, 2, 3, 4, 5}}, {true, {0, 1, 2, 4, 5}}, {true, {0, 2, 3, 4}}, {true, {1, 3, 4}}, {false, {0, 1, 2, 3, 4, 5}},
        {false, {1, 3, 4}},         {false, {0, 4}},          {false, {0, 1, 3, 4}}};
    for (const auto& [parallel, wanted] : splits) {
      std::vector<double> r;
      const std::vector<double> some = evaluate(parallel, wanted, &r);
      for (int i = 0; i < m; ++i) {
        EXPECT_EQ(r6[i], r[i]) << i;
        for (int k : wanted) EXPECT_EQ(all[k * m + i], some[k * m + i]) << "column " << k << " row " << i;
      }
    }
    EXPECT_NE(all[4 * m + m / 2], 0.0) << "the CD column must not be trivially zero";
  }
}

// The cost keeps its last derivative evaluation by the exact parameter values: a repeat at
// the same point (as the identifiability check and the covariance make after the solver)
// returns the same numbers, a subset of them too, and any other point is computed afresh.
// Reference: the first evaluation itself; exact equality, and a change where EA moved.
TEST(Jacobian, RepeatedPointIsReusedAndOthersAreNot) {
  std::mt19937 rng(12);
  CaseSpec spec = RubberPayout();
  Experiment e = MakeExperiment("cache", spec);
  const Coefficients<double> c{spec.cable.EA_N, spec.cable.Cn, spec.cable.Ct, spec.cable.Cm, spec.sphere.CD,
                               spec.sphere.CLm};
  e.histories.push_back(Simulated(spec, c, Quantity::kTopTension, 30, 0.01, &rng, "tension"));
  ExperimentCost cost(e, {e.histories[0].sigma});
  const int m = cost.num_residuals();
  std::vector<double> params = {c.EA, c.Cn, c.Ct, c.Cm, c.CD, c.CLm, 0.0, 0.0};
  double* blocks[kBlocks];
  for (int k = 0; k < kBlocks; ++k) blocks[k] = &params[k];
  auto evaluate = [&](const std::vector<int>& wanted, std::vector<double>* r) {
    std::vector<double> storage(kBlocks * m, 0.0);
    double* jacobians[kBlocks] = {};
    for (int k : wanted) jacobians[k] = &storage[k * m];
    r->assign(m, 0.0);
    EXPECT_TRUE(cost.Evaluate(blocks, r->data(), jacobians)) << cost.last_error();
    return storage;
  };
  std::vector<double> r1, r2, r3;
  const std::vector<double> first = evaluate({0, 4}, &r1);
  const std::vector<double> again = evaluate({4}, &r2);
  EXPECT_EQ(r1, r2);
  for (int i = 0; i < m; ++i) EXPECT_EQ(first[4 * m + i], again[4 * m + i]);
  params[0] *= 1.1;
  const std::vector<double> moved = evaluate({0, 4}, &r3);
  EXPECT_NE(r1, r3);
  bool column_changed = false;
  for (int i = 0; i < m; ++i) column_changed = column_changed || moved[4 * m + i] != first[4 * m + i];
  EXPECT_TRUE(column_changed) << "a new EA must give a new CD column";
}

TEST(FitErrors, NoFreeParameterAndBadBounds) {
  Experiment e = MakeExperiment("payout", RubberPayout());
  std::mt19937 rng(7);
  e.histories.push_back(Simulated(e.spec, {9, 1.35, 0, 1, 0.5, 0.5}, Quantity::kTopTension, 10, 0.0, &rng, "top"));
  FitSettings none;
  none.free = {false, false, false, false, false, false};
  EXPECT_THROW(Fit({e}, none), InputError);
  FitSettings inverted;
  inverted.bounds[4] = {0.8, 0.2};
  try {
    Fit({e}, inverted);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("CD"), std::string::npos) << error.what();
  }
  FitSettings outside;
  outside.bounds[4] = {0.6, 0.9};  // the start 0.5 is outside
  EXPECT_THROW(Fit({e}, outside), InputError);
}

}  // namespace fit_test
}  // namespace cablefit
