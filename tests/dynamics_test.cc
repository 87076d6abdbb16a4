// Dynamics against exact solutions and invariants (model.md §6 (e), (f), (g)):
// (e) discrete energy conservation without drag (weak sphere node + rotation term make
//     the semi-discrete energy exact, so what remains is the integrator's O(h^4) error);
// (f) the exact moving-domain payout solution P = -(1 - sigma) lambda(t) e* j,
//     V = -lambda_dot e* j, Te* = Ws - kd lambda_dot |lambda_dot| e*^2 (neutral cable);
// (g) the sphere's terminal velocity v = vt tanh(t / tau), vt = sqrt(|Ws| / kd),
//     tau = vt Mx / |Ws| (cable force zero);
// plus material bookkeeping during payout and the error raised by a diverging run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

#include "src/cable_model.h"
#include "src/constitutive.h"
#include "src/error.h"
#include "src/initial_state.h"
#include "src/integrate.h"
#include "src/simulation.h"
#include "tests/model_under_test.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace dynamics_test {

using testing::Material;
using testing::VerificationCase;

using testing::ModelUnderTest;

// ---------------------------------------------------------------------------------------
// (e) Energy.

double RelativeEnergyDrift(int nodes, double h_omega, SphereNode node, bool rotation_term) {
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, nodes);
  spec.cable.Cn = spec.cable.Ct = spec.sphere.CD = 0.0;
  spec.model.sphere_node = node;
  spec.model.rotation_term = rotation_term;
  ModelUnderTest s(spec);
  const double e_static = s.model.Energy(0.0, s.init.y.data());
  // Rotate the static shape 0.2 rad about the top (0, 0) and add a bump that keeps Te > 0.
  VectorX<double> y = s.init.y;
  const double c = std::cos(0.2), sn = std::sin(0.2);
  for (int j = 0; j < s.col.n; ++j) {
    const double x = y[2 * j], yy = y[2 * j + 1], sigma = s.col.sigma[j];
    y[2 * j] = c * x - sn * yy + 0.05 * std::sin(std::numbers::pi * sigma);
    y[2 * j + 1] = sn * x + c * yy;
  }
  const double e0 = s.model.Energy(0.0, y.data());
  IntegratorOptions options;
  options.kind = IntegratorKind::kRk4;
  options.step_s = h_omega / s.model.MaxFrequency(0.0, y.data());
  double worst = 0.0;
  Integrate(s.model, 0.0, 5.0, &y, options, [&](const DenseStep<double>& step) {
    worst = std::max(worst, std::fabs(s.model.Energy(step.t1, step.y1->data()) - e0));
  });
  return worst / std::fabs(e0 - e_static);
}

// model.md §6(e): 1e-7 (N = 8) and 1.7e-8 (N = 12) at h omega_max = 0.71 with the exact
// spectral radius; our omega_max estimate is ~1.2x larger, so the steps are a bit smaller.
// Assert < 1e-6, the bound model.md sets for h omega_max <= 0.7.
TEST(Energy, ConservedByWeakNodeWithRotationTerm) {
  EXPECT_LT(RelativeEnergyDrift(8, 0.7, SphereNode::kWeak, true), 1e-6);
  EXPECT_LT(RelativeEnergyDrift(12, 0.7, SphereNode::kWeak, true), 1e-6);
}

// The drift is the integrator's: ~h^4, so halving h divides it by ~16 (accept > 8).
TEST(Energy, DriftIsTheIntegratorsFourthOrderError) {
  const double coarse = RelativeEnergyDrift(8, 1.4, SphereNode::kWeak, true);
  const double fine = RelativeEnergyDrift(8, 0.7, SphereNode::kWeak, true);
  EXPECT_GT(coarse / fine, 8.0) << coarse << " " << fine;
}

// The two ways to lose exactness that model.md measured: the paper's strong sphere node
// plateaus near 3e-5, dropping the rotation term near 1e-3, independent of h.
TEST(Energy, StrongNodeAndMissingRotationTermAreNotConservative) {
  EXPECT_GT(RelativeEnergyDrift(8, 0.7, SphereNode::kStrong, true), 3e-6);
  EXPECT_GT(RelativeEnergyDrift(8, 0.7, SphereNode::kWeak, false), 1e-4);
}

// ---------------------------------------------------------------------------------------
// (f) Exact payout solution.

CaseSpec NeutralRubber(int nodes) {
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, nodes);
  spec.cable.mass_per_length_kg_m = 1000.0 * std::pow(spec.cable.diameter_m, 2) * std::numbers::pi / 4;
  spec.cable.Ct = 0.0;
  spec.initial.kind = InitialKind::kStraight;
  spec.initial.sphere_position_m = {0.0, -3.0};
  return spec;
}

// The exact state at time t for pay-out rate v (top fixed) or top velocity -vu j.
VectorX<double> ExactState(const ModelUnderTest& s, double t, double lambda, double e_star, double v, double vu) {
  VectorX<double> y = VectorX<double>::Zero(s.model.Size());
  const int n = s.col.n;
  for (int j = 0; j < n; ++j) {
    y[2 * j + 1] = -vu * t - (1.0 - s.col.sigma[j]) * lambda * e_star;
    y[2 * n + 2 * j + 1] = -vu - v * e_star;
  }
  return y;
}

struct PayoutCase {
  double rate, tension, stretch, sphere_velocity;
};

TEST(ExactPayout, RhsVanishesOnTheExactSolution) {
  // model.md §6(f): Te*, e* and the sphere velocity for three rates (the fourth, -0.61,
  // has no steady state under law P). RHS residual <= 2e-11 (round-off through D).
  const PayoutCase cases[] = {{0.61, 3.803756, 1.732020, -1.056532},
                              {0.30, 4.208481, 1.878319, -0.563496},
                              {-0.30, 4.556453, 2.025409, +0.607623}};
  for (int nodes : {2 + 1, 10, 25}) {
    for (const PayoutCase& pc : cases) {
      CaseSpec spec = NeutralRubber(nodes);
      spec.winch.kind = WinchKind::kRamp;
      spec.winch.speed_m_s = pc.rate;
      spec.winch.start_s = -1.0;
      spec.winch.rise_time_s = 0.0;
      spec.numerics.duration_s = 2.0;  // reel-in at 0.3 m/s would use up the 1.52 m in 5 s
      ModelUnderTest s(spec);
      const double ea = spec.cable.EA_N, ws = s.sys.SphereWetWeight();
      const double kd = 0.5 * 0.5 * 1000.0 * std::numbers::pi * 0.0254 * 0.0254;
      // Solve Te* = Ws - kd v|v| e*^2, e* = EA/(EA - Te*) by fixed point, check the reference.
      double te = ws;
      for (int k = 0; k < 200; ++k) {
        const double e = ea / (ea - te);
        te = ws - kd * pc.rate * std::fabs(pc.rate) * e * e;
      }
      const double e_star = ea / (ea - te);
      EXPECT_NEAR(te, pc.tension, 2e-6);
      EXPECT_NEAR(e_star, pc.stretch, 2e-6);
      EXPECT_NEAR(-pc.rate * e_star, pc.sphere_velocity, 2e-6);
      for (double t : {0.0, 0.37}) {
        const double lambda = 1.52 + pc.rate * t;
        const VectorX<double> y = ExactState(s, t, lambda, e_star, pc.rate, 0.0);
        VectorX<double> f(s.model.Size());
        s.model.Rhs(t, y.data(), f.data());
        const int n = s.col.n;
        for (int j = 0; j < n; ++j) {
          // Round-off: the acceleration m^-1 (D F)_j / lambda cancels terms as large as
          // sum_k |D_jk| Te* / (lambda m) (2e4 m/s^2 at N = 10), after positions rounded at
          // 1 ulp went through D once more; allow 64 ulps of that term (model.md quotes
          // 2e-11, 4 ulps, for its N = 10 prototype).
          double row = 0;
          for (int k = 0; k <= n; ++k) row += std::fabs(s.col.reference.D(j, k));
          const double tol = 64 * 2.2e-16 * row * te / (lambda * s.sys.m);
          EXPECT_NEAR(f[2 * j], 0.0, 2e-11);
          EXPECT_NEAR(f[2 * j + 1], -(1.0 - s.col.sigma[j]) * pc.rate * e_star, 2e-11) << j;
          EXPECT_NEAR(f[2 * n + 2 * j], 0.0, tol);
          EXPECT_NEAR(f[2 * n + 2 * j + 1], 0.0, tol) << nodes << " " << pc.rate << " node " << j;
        }
      }
    }
  }
}

TEST(ExactPayout, IntegrationStaysOnTheExactSolution) {
  // The exact solution is linear in t, which RK4 integrates without truncation error:
  // after 2 s of pay-out at 0.61 m/s the state is exact to accumulated round-off.
  CaseSpec spec = NeutralRubber(10);
  spec.winch.kind = WinchKind::kRamp;
  spec.winch.speed_m_s = 0.61;
  spec.winch.start_s = -1.0;
  spec.winch.rise_time_s = 0.0;
  ModelUnderTest s(spec);
  const double e_star = 1.7320198;  // refined below from the fixed point
  double te = s.sys.SphereWetWeight(), e = e_star;
  const double kd = 0.5 * 0.5 * 1000.0 * std::numbers::pi * 0.0254 * 0.0254;
  for (int k = 0; k < 200; ++k) {
    e = 9.0 / (9.0 - te);
    te = s.sys.SphereWetWeight() - kd * 0.61 * 0.61 * e * e;
  }
  VectorX<double> y = ExactState(s, 0.0, 1.52, e, 0.61, 0.0);
  IntegratorOptions options;
  options.kind = IntegratorKind::kRk4;
  Integrate(s.model, 0.0, 2.0, &y, options, [](const DenseStep<double>&) {});
  const VectorX<double> exact = ExactState(s, 2.0, 1.52 + 1.22, e, 0.61, 0.0);
  EXPECT_LT((y - exact).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(ExactPayout, TranslatingTop) {
  // U = -vu t j with the top moving down at vu: Te* = Ws - kd vu^2 = 3.862667 (vu = 1,
  // e* = 1.751882) and 2.342544 (vu = 2, e* = 1.351868).
  const double refs[2][3] = {{1.0, 3.862667, 1.751882}, {2.0, 2.342544, 1.351868}};
  for (const auto& r : refs) {
    CaseSpec spec = NeutralRubber(10);
    spec.top.kind = TopMotionKind::kTable;
    spec.top.table_time_s = {-1.0, 10.0};
    spec.top.table_x_m = {0.0, 0.0};
    spec.top.table_y_m = {r[0], -10.0 * r[0]};
    ModelUnderTest s(spec);
    const double e_star = 9.0 / (9.0 - r[1]);
    EXPECT_NEAR(e_star, r[2], 2e-6);
    const VectorX<double> y = ExactState(s, 0.5, 1.52, e_star, 0.0, r[0]);
    VectorX<double> f(s.model.Size());
    s.model.Rhs(0.5, y.data(), f.data());
    for (int j = 0; j < s.col.n; ++j) {
      EXPECT_NEAR(f[2 * s.col.n + 2 * j + 1], 0.0, 1e-6) << j;  // Te* is given to 7 digits
      EXPECT_NEAR(f[2 * j + 1], -r[0], 1e-12);
    }
  }
}

// ---------------------------------------------------------------------------------------
// (g) Terminal velocity of the sphere with zero cable force.

// A neutrally buoyant, drag-free cable compressed to e = 0.1 above (or below) the sphere
// carries no force under compression = zero while the sphere travels a few metres, so
// the strong sphere node obeys (E3) alone: Mx dv/dt = -Ws - kd |v| v.
void CheckTerminalVelocity(double wet_weight, double mass, double vt_ref, double tau_ref) {
  CaseSpec spec = VerificationCase(Material::kRubber, 100.0, 4);
  spec.cable.mass_per_length_kg_m = 1000.0 * std::pow(spec.cable.diameter_m, 2) * std::numbers::pi / 4;
  spec.cable.Cn = spec.cable.Ct = spec.cable.Cm = 0.0;
  spec.sphere.mass_kg = mass;
  spec.model.compression = Compression::kZero;
  spec.model.sphere_node = SphereNode::kStrong;
  spec.initial.kind = InitialKind::kStraight;
  const double direction = wet_weight > 0 ? -1.0 : 1.0;  // the cable lies behind the motion
  spec.top.position_m = {0.0, -20.0 - 10.0 * direction};
  spec.initial.sphere_position_m = {0.0, -20.0};
  ModelUnderTest s(spec);
  const double vt = std::sqrt(std::fabs(s.sys.SphereWetWeight()) / (0.5 * 0.5 * 1000 * std::numbers::pi * 0.0254 * 0.0254));
  const double mx = s.sys.mass + 0.5 * 1000 * s.sys.volume;
  const double tau = vt * mx / std::fabs(s.sys.SphereWetWeight());
  EXPECT_NEAR(vt, vt_ref, 2e-6);
  EXPECT_NEAR(tau, tau_ref, 2e-6);
  VectorX<double> y = s.init.y;
  IntegratorOptions options;
  options.kind = IntegratorKind::kRk4;
  options.step_s = 1e-3;
  double max_tension = 0.0;
  Integrate(s.model, 0.0, 1.0, &y, options, [&](const DenseStep<double>& step) {
    VectorX<double> f(s.model.Size());
    const CableWorkspace<double>& w = s.model.Evaluate(step.t1, step.y1->data(), f.data());
    for (double te : w.te) max_tension = std::max(max_tension, std::fabs(te));
  });
  EXPECT_EQ(max_tension, 0.0);  // the premise of the test: no cable force at any step
  const int vy = s.model.layout().Velocity(0, 1);
  // RK4 at h = 1e-3 s on a tau ~ 0.1-0.4 s problem: error ~ (h/tau)^4 ~ 1e-10.
  EXPECT_NEAR(std::fabs(y[vy]), vt * std::tanh(1.0 / tau), 1e-8);
  EXPECT_NEAR(std::fabs(y[1] + 20.0), tau * vt * std::log(std::cosh(1.0 / tau)), 1e-8);
}

TEST(TerminalVelocity, WardLoad) {
  CheckTerminalVelocity(0.4454 * 9.81, 0.4454 + 1000 * testing::SphereVolume(0.0254), 2.936506, 0.368536);
  // model.md: v(1 s) = 2.910797, distance 2.191125 m.
  EXPECT_NEAR(2.936506 * std::tanh(1 / 0.368536), 2.910797, 2e-6);
  EXPECT_NEAR(0.368536 * 2.936506 * std::log(std::cosh(1 / 0.368536)), 2.191125, 2e-6);
}

TEST(TerminalVelocity, AnchorLastLoadAndBuoy) {
  // model.md quotes M = 0.117572 and 0.013596 kg: the masses for Ws = 0.48 and -0.54 N.
  CheckTerminalVelocity(0.48, 0.48 / 9.81 + 1000 * testing::SphereVolume(0.0254), 0.973289, 0.307991);
  CheckTerminalVelocity(-0.54, -0.54 / 9.81 + 1000 * testing::SphereVolume(0.0254), 1.032329, 0.091604);
}

// ---------------------------------------------------------------------------------------
// Material bookkeeping during pay-out.

TEST(Bookkeeping, UnstretchedScheduleIsFollowedExactly) {
  // lambda(t) = lambda0 + int v dt, with v the cosine ramp to 0.61 m/s over 0.7 s; the
  // stretched length of a vertical line equals the sphere depth (the LGL quadrature
  // integrates e = Q_y, of degree n - 1, exactly).
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, 10);
  spec.winch.kind = WinchKind::kRamp;
  spec.winch.speed_m_s = 0.61;
  spec.winch.rise_time_s = 0.7;
  spec.numerics.duration_s = 3.0;
  const SimulationResult r = Simulate(spec);
  for (size_t k = 0; k < r.time_s.size(); ++k) {
    const double t = r.time_s[k];
    const double tau = std::min(t / 0.7, 1.0);
    const double x = t < 0.7 ? 0.61 * 0.7 * 0.5 * (tau - std::sin(std::numbers::pi * tau) / std::numbers::pi)
                             : 0.61 * (0.35 + t - 0.7);
    EXPECT_NEAR(r.unstretched_length_m[k], 1.52 + x, 1e-12) << t;
    EXPECT_NEAR(r.stretched_length_m[k], -r.sphere_y_m[k], 1e-10 * r.stretched_length_m[k]) << t;
  }
}

// A towed top (top.kind = "ramp", the cosine shape): the prescribed end follows
// U = U0 + V tr (tau - sin(pi tau)/pi)/2 during the rise and U0 + V (tr/2 + t - t0 - tr)
// after, to round-off (the top node's position is the schedule itself), while the line
// behind it runs (a sideways tow of the rubber line: it leans back, the sphere trails).
TEST(Bookkeeping, TowedTopFollowsItsRamp) {
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, 10);
  spec.top.kind = TopMotionKind::kRamp;
  spec.top.velocity_m_s = {0.3, 0.0};
  spec.top.rise_time_s = 0.5;
  spec.top.start_s = 0.25;
  spec.numerics.duration_s = 2.0;
  const SimulationResult r = Simulate(spec);
  const Eigen::Index top = static_cast<Eigen::Index>(r.node_sigma.size()) - 1;
  for (size_t k = 0; k < r.time_s.size(); ++k) {
    const double t = r.time_s[k], tau = std::clamp((t - 0.25) / 0.5, 0.0, 1.0);
    const double distance = t < 0.75 ? 0.5 * 0.5 * (tau - std::sin(std::numbers::pi * tau) / std::numbers::pi)
                                     : 0.5 * 0.5 + (t - 0.75);
    EXPECT_NEAR(r.node_x_m(static_cast<Eigen::Index>(k), top), spec.top.position_m[0] + 0.3 * distance, 1e-12) << t;
  }
  EXPECT_LT(r.sphere_x_m.back(), r.node_x_m(static_cast<Eigen::Index>(r.time_s.size()) - 1, top) - 0.01)
      << "the sphere trails the towed top";
}

// winch.speed_reference = stretched: the length is a state with d lambda/dt = l_dot / e_top.
// Checked against the outputs: lambda(t) = lambda0 + int lambda_dot dt (trapezoid on
// 1 ms samples: 1e-8 m; the samples themselves are the cubic Hermite dense output of
// 7 ms RK4 steps, whose error h^4 |lambda''''|/384 reaches 1e-7 m just after the ramp's
// end, where lambda'''' jumps: hold 3e-7 m), the recorded rate is the schedule over the top
// stretch, and the material paid out measured at the winch, int e_top d lambda, is the
// schedule's int l_dot dt (same trapezoid error).
void CheckStretchedRate(double speed) {
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, 10);
  spec.winch.kind = WinchKind::kRamp;
  spec.winch.speed_m_s = speed;
  spec.winch.rise_time_s = 0.7;
  spec.winch.speed_reference = LengthReference::kStretched;
  spec.numerics.duration_s = 2.5;
  spec.output.sample_interval_s = 0.001;
  const SimulationResult r = Simulate(spec);
  const int top = static_cast<int>(r.node_sigma.size()) - 1;
  double lambda = r.unstretched_length_m[0], paid = 0.0;
  EXPECT_NEAR(lambda, 1.52, 1e-12);
  for (size_t k = 1; k < r.time_s.size(); ++k) {
    const double dt = r.time_s[k] - r.time_s[k - 1];
    lambda += 0.5 * (r.payout_rate_m_s[k - 1] + r.payout_rate_m_s[k]) * dt;
    EXPECT_NEAR(r.unstretched_length_m[k], lambda, 3e-7) << r.time_s[k];
    const double e0 = StretchForTension(r.node_tension_N(k - 1, top), 9.0, ConstitutiveLaw::kPaper);
    const double e1 = StretchForTension(r.node_tension_N(k, top), 9.0, ConstitutiveLaw::kPaper);
    const double t = r.time_s[k];
    const double tau = std::min(t / 0.7, 1.0);
    const double scheduled_rate = speed * (t < 0.7 ? 0.5 * (1 - std::cos(std::numbers::pi * tau)) : 1.0);
    EXPECT_NEAR(r.payout_rate_m_s[k] * e1, scheduled_rate, 1e-9) << t;
    paid += 0.5 * (e0 * r.payout_rate_m_s[k - 1] + e1 * r.payout_rate_m_s[k]) * dt;
  }
  EXPECT_NEAR(paid, speed * (0.35 + 2.5 - 0.7), 1e-6);
}

TEST(Bookkeeping, StretchedRatePayoutAndReelIn) {
  CheckStretchedRate(0.61);
  CheckStretchedRate(-0.3);
}

TEST(Bookkeeping, ReelingInTheWholeCableIsAnError) {
  // A stretched-rate reel-in that would take more than the cable: stopped with the time.
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, 10);
  spec.winch.kind = WinchKind::kRamp;
  spec.winch.speed_m_s = -1.0;
  spec.winch.rise_time_s = 0.2;
  spec.winch.speed_reference = LengthReference::kStretched;
  spec.numerics.duration_s = 5.0;
  try {
    Simulate(spec);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("reeled in all but"), std::string::npos) << e.what();
  }
}

// Regression (review B1): reeling in shortens lambda and raises omega_max ~ 1/lambda; a
// step cap estimated only now and then goes stale and RK4 goes unstable (bounded by law P,
// so not caught as a blow-up). Default steps must agree with a small fixed step.
TEST(StabilityCap, FollowsTheShorteningCable) {
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, 10);
  spec.winch.kind = WinchKind::kRamp;
  spec.winch.speed_m_s = -0.5;
  spec.winch.rise_time_s = 0.7;
  spec.numerics.duration_s = 2.8;
  const SimulationResult automatic = Simulate(spec);
  spec.numerics.step_s = 2e-4;
  const SimulationResult fine = Simulate(spec);
  ASSERT_EQ(automatic.time_s.size(), fine.time_s.size());
  double worst = 0.0;
  for (size_t k = 0; k < fine.time_s.size(); ++k)
    worst = std::max(worst, std::fabs(automatic.top_tension_N[k] - fine.top_tension_N[k]));
  EXPECT_LT(worst, 1e-3);  // 0.02% of the 4.4 N: RK4's error at the cap (docs/performance.md)
}

// ---------------------------------------------------------------------------------------
// A diverging run.

TEST(Divergence, ExplicitStepAboveStabilityLimitStopsWithTimeAndNode) {
  CaseSpec spec = VerificationCase(Material::kNylon, 16.7, 10);
  spec.numerics.step_s = 0.01;  // ~6x RK4's limit 2.83/omega_max
  try {
    Simulate(spec);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    // "integration diverged at t = T s: node J ...": T inside the run, J a node index.
    const std::string msg = e.what();
    const size_t at = msg.find("at t = ");
    ASSERT_NE(at, std::string::npos) << msg;
    const double t = std::stod(msg.substr(at + 7));
    EXPECT_GT(t, 0.0) << msg;
    EXPECT_LT(t, spec.numerics.duration_s) << msg;
    const size_t node = msg.find("node ");
    ASSERT_NE(node, std::string::npos) << msg;
    EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(msg[node + 5]))) << msg;
  }
}

// ---------------------------------------------------------------------------------------
// Observed order of every scheme on the cable itself: the rubber payout through its ramp
// (0.6 s, N = 8) at fixed steps h, h/2, h/4; the ratio |y_h - y_h/2| / |y_h/2 - y_h/4|
// tends to 2^p. The steps (h omega_max = 0.2 .. 0.05) are well inside every scheme's
// stability region and the breakpoint at 0.7 s is outside the run, so the ratio reflects
// the order alone; accept 2^p within 25%.

double StepRatio(IntegratorKind kind, double h_omega = 0.2) {
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, 8);
  spec.winch.kind = WinchKind::kRamp;
  spec.winch.speed_m_s = 0.61;
  spec.winch.rise_time_s = 0.7;
  ModelUnderTest s(spec);
  const double h = h_omega / s.model.MaxFrequency(0.0, s.init.y.data());
  auto run = [&](double step) {
    VectorX<double> y = s.init.y;
    IntegratorOptions options;
    options.kind = kind;
    options.step_s = 0.6 / std::ceil(0.6 / step);  // equal steps
    Integrate(s.model, 0.0, 0.6, &y, options, [](const DenseStep<double>&) {});
    return y;
  };
  const VectorX<double> y1 = run(h), y2 = run(h / 2), y4 = run(h / 4);
  return (y1 - y2).lpNorm<Eigen::Infinity>() / (y2 - y4).lpNorm<Eigen::Infinity>();
}

TEST(ObservedOrder, EverySchemeOnTheCable) {
  EXPECT_NEAR(StepRatio(IntegratorKind::kRk4), 16.0, 4.0);
  // ABM4-PECE's error here is dominated by its h^5 term all the way down to round-off
  // (ratio 27.7 at h omega = 0.2 and 0.1, then the 1e-11 floor); its asymptotic 16 shows
  // on the scalar problems of tests/integrators_test.cc. Assert order 4 to 5: 12 .. 40.
  const double abm4 = StepRatio(IntegratorKind::kAbm4, 0.1);
  EXPECT_GT(abm4, 12.0);
  EXPECT_LT(abm4, 40.0);
  EXPECT_NEAR(StepRatio(IntegratorKind::kBs3), 8.0, 2.0);
  EXPECT_NEAR(StepRatio(IntegratorKind::kSdirk3), 8.0, 2.0);
}

}  // namespace dynamics_test
}  // namespace cablefit
