// The mooring line's loads (mooring.md §3-5, §7): seabed contact and emergence.
// - (c) the static catenary on a frictionless floor, wholly submerged, against
//   mooring.md's closed-form values; (d) the same with the top in air. The discrete statics
//   converge to them as K grows (p = 4), with an error that changes sign as the touch-down
//   point moves across the elements (the shape's curvature jumps there): the tolerances
//   are the observed errors at the meshes tested, docs/mooring.md "Statics";
// - the contact's smoothing and stiffness: the statics do not depend on the smoothing
//   below the static penetration, and approach the rigid floor as the stiffness grows;
// - (f) energy: with undamped contact and no drag or friction, kinetic + gravity + strain +
//   contact energy is conserved to RK4's order;
// - the circle of mooring.md §6 starts from rest and its velocity is its derivative.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "src/case_file.h"
#include "src/cable_model.h"
#include "src/cable_system.h"
#include "src/error.h"
#include "src/initial_state.h"
#include "src/integrate.h"
#include "src/schedules.h"
#include "src/spectral_mesh.h"
#include "tests/model_under_test.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace seabed_test {

constexpr double kG = 9.81;

// Lindahl's chain at rest (../shared/data/lindahl/README.md): 33 m, w = 0.699 N/m in water,
// EA 1e4 N, law L, anchored at (0, 0) on the floor y = 0, the top at (32.554, 3.3).
CaseSpec LindahlAtRest(int elements, int degree, bool top_in_air) {
  CaseSpec c;
  c.name = "lindahl_at_rest";
  c.end0 = EndKind::kAnchor;
  c.anchor.position_m = {0.0, 0.0};
  c.cable.diameter_m = 0.0022;
  c.cable.mass_per_length_kg_m = 0.0818;
  c.cable.displaced_area_m2 = (0.0818 - 0.699 / kG) / 1000.0;  // w = (m - rho A_b) g = 0.699 N/m
  c.cable.thinning = Thinning::kNone;
  c.cable.added_mass_area = AddedMassArea::kDiameterDisc;
  c.cable.EA_N = 1e4;
  c.cable.Cn = 2.5;
  c.cable.Ct = 0.5 / std::numbers::pi;
  c.cable.Cm = 3.8;
  c.seabed.present = true;
  c.seabed.y_m = 0.0;
  c.seabed.friction = 0.3;  // acts on moving nodes only: none at rest
  if (top_in_air) c.water.surface_y_m = 3.0;
  c.winch.initial_length_m = 33.0;
  c.top.position_m = {32.554, 3.3};
  c.initial.kind = InitialKind::kStatic;
  c.model.law = ConstitutiveLaw::kLinear;
  c.numerics.elements = elements;
  c.numerics.degree = degree;
  c.numerics.duration_s = 1.0;
  return c;
}

struct TopForces {
  double horizontal, vertical, tension, anchor;
};

TopForces StaticTop(const CaseSpec& spec) {
  testing::ModelUnderTest built(spec);
  const CableWorkspace<double>& w = built.AtRest();
  const int n = built.col.n;
  return {w.te[n] * w.tx[n], w.te[n] * w.ty[n], w.te[n], w.te[0]};
}

// mooring.md §7 (c): horizontal 20.36979 N, fairlead vertical 9.95340 N, fairlead 22.67154 N.
TEST(SeabedStatics, SubmergedCatenaryOnTheFloorConverges) {
  const TopForces coarse = StaticTop(LindahlAtRest(12, 4, false));
  const TopForces fine = StaticTop(LindahlAtRest(48, 4, false));
  // At K = 48, p = 4 the observed error is 2e-3 N (docs/mooring.md); 5e-3 N allows for the
  // sign changes of the error between meshes, and is 30x below the K = 12 error.
  EXPECT_NEAR(fine.horizontal, 20.36979, 5e-3);
  EXPECT_NEAR(fine.vertical, 9.95340, 5e-3);
  EXPECT_NEAR(fine.tension, 22.67154, 5e-3);
  // On a frictionless floor the grounded chain carries the horizontal tension to the anchor.
  EXPECT_NEAR(fine.anchor, fine.horizontal, 1e-6);
  EXPECT_GT(std::fabs(coarse.tension - 22.67154), 10 * std::fabs(fine.tension - 22.67154));
}

// mooring.md §7 (d), the top 0.3 m in air (weight in air 0.0818 g above y = 3 m): horizontal
// 20.3842 N, vertical 10.0272 N, fairlead 22.7170 N. An independent shooting solution of
// the continuum (RK4 in s, 20000 steps, docs/mooring.md) gives 20.38417, 10.02708,
// 22.71688 N: the last digit of the page's vertical and fairlead values is 1.2e-4 N high.
// The tolerance is the discretisation's, as above.
TEST(SeabedStatics, TopInAirConverges) {
  const TopForces fine = StaticTop(LindahlAtRest(48, 4, true));
  EXPECT_NEAR(fine.horizontal, 20.3842, 5e-3);
  EXPECT_NEAR(fine.vertical, 10.0272, 5e-3);
  EXPECT_NEAR(fine.tension, 22.7170, 5e-3);
  // The 0.3 m in air add their missing buoyancy, rho g A_b per metre, to the tension (at
  // least the 0.0309 N of that length's own; the catenary's shape changes with it): a
  // difference of physics, not of the mesh, so compared on a coarser one (a tenth of the
  // solves' cost under the sanitizers).
  const TopForces in_air = StaticTop(LindahlAtRest(16, 4, true)), submerged = StaticTop(LindahlAtRest(16, 4, false));
  EXPECT_GT(in_air.tension - submerged.tension, 0.03);
}

// The smoothing of delta_+ (default: a tenth of the static penetration, 1e-8 m here) and
// the stiffness: ten times smaller smoothing moves nothing beyond round-off; a floor 1e4
// times softer sinks the chain 1 mm and moves the top tension by more than round-off, but
// by less than 1e-3 of it.
TEST(SeabedStatics, SmoothingAndStiffness) {
  CaseSpec spec = LindahlAtRest(16, 4, false);
  const double reference = StaticTop(spec).tension;
  spec.seabed.smoothing_m = 1e-9;
  EXPECT_NEAR(StaticTop(spec).tension, reference, 1e-7);
  spec.seabed.smoothing_m = kNotGiven;
  spec.seabed.stiffness_Pa_per_m = 3e5;
  const double soft = StaticTop(spec).tension;
  EXPECT_GT(std::fabs(soft - reference), 1e-6);
  EXPECT_LT(std::fabs(soft - reference), 1e-3 * reference);
}

// An end held inside the floor is an input error naming the keys (the contact would push
// on it for ever); an anchor on it (within a diameter) is the normal case.
TEST(SeabedInputs, EndsBelowTheFloorAreInputErrors) {
  CaseSpec spec = LindahlAtRest(4, 4, false);
  spec.anchor.position_m = {0.0, -0.5};
  EXPECT_THROW(
      {
        try {
          MakeCableSystem(spec);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("anchor.position_m = [0, -0.5] is below seabed.y_m = 0"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      InputError);
  spec = LindahlAtRest(4, 4, false);
  spec.top.position_m = {32.554, -1.0};
  EXPECT_THROW(MakeCableSystem(spec), InputError);
  spec = LindahlAtRest(4, 4, false);
  spec.anchor.position_m = {0.0, -0.001};  // within the chain's 2.2 mm
  EXPECT_NO_THROW(MakeCableSystem(spec));
}

// (f) A line between two fixed points, its middle lying on the floor through the anchor,
// lifted 5 cm and dropped: with undamped contact and no drag or friction the discrete energy
// (kinetic, gravity, strain and the contact spring's) is conserved to RK4's error, which
// falls ~16x when the step halves (accept > 8).
double ContactEnergyDrift(double h_omega) {
  CaseSpec c;
  c.end0 = EndKind::kAnchor;
  c.anchor.position_m = {0.0, -10.0};
  c.cable.diameter_m = 0.01;
  c.cable.mass_per_length_kg_m = 0.699 / kG + 1000.0 * std::numbers::pi * 0.01 * 0.01 / 4;
  c.cable.EA_N = 1e3;
  c.cable.Cn = c.cable.Ct = 0.0;
  c.cable.Cm = 1.0;
  c.seabed.present = true;
  c.seabed.y_m = -10.0;
  c.seabed.stiffness_Pa_per_m = 3e5;  // omega ~ 150 rad/s on the line's mass: a few hundred steps
  c.seabed.damping_ratio = 0.0;
  // Smoothed over 1 cm, several steps' travel of a landing node: a conservative force that
  // is smooth on the step's scale, so that RK4 shows its order (with the default, 2e-5 m,
  // a landing is a kink within one step and the error falls only ~3x per halving).
  c.seabed.smoothing_m = 0.01;
  c.winch.initial_length_m = 10.0;
  c.top.position_m = {9.5, -9.0};  // 9 m would lie flat over 9.5 m: taut, its middle on the floor
  c.model.law = ConstitutiveLaw::kLinear;
  c.numerics.elements = 4;
  c.numerics.degree = 4;
  c.numerics.duration_s = 1.0;
  const SpectralMesh mesh = MakeSpectralMesh(c.numerics);
  const InitialState init = MakeInitialState(c, MakeCableSystem(c), mesh);
  // The static shape with the smoothed law; the motion with law L as it is, so that the
  // energy is the law's even where the lifted line slackens.
  c.model.compression = Compression::kAllow;
  const CableSystem sys = MakeCableSystem(c);
  const CableModel<double> model(sys, sys.coefficients, mesh, init.lambda0);
  VectorX<double> y = init.y;
  const StateLayout& layout = model.layout();
  for (int j = layout.first_free_node(); j <= layout.last_free_node(); ++j)
    y[layout.Position(j, 1)] += 0.05 * std::sin(std::numbers::pi * mesh.sigma[j]);
  const double e_static = model.Energy(0.0, init.y.data()), e0 = model.Energy(0.0, y.data());
  IntegratorOptions options;
  options.kind = IntegratorKind::kRk4;
  options.step_s = h_omega / model.MaxFrequency(0.0, y.data());
  double worst = 0.0;
  bool touched = false;
  Integrate(model, 0.0, 1.0, &y, options, [&](const DenseStep<double>& step) {
    worst = std::max(worst, std::fabs(model.Energy(step.t1, step.y1->data()) - e0));
    for (int j = layout.first_free_node(); j <= layout.last_free_node(); ++j)
      touched = touched || (*step.y1)[layout.Position(j, 1)] < -10.0;
  });
  EXPECT_TRUE(touched) << "the line must land on the floor for the test to mean anything";
  return worst / std::fabs(e0 - e_static);
}

TEST(SeabedDynamics, UndampedContactConservesEnergy) {
  const double coarse = ContactEnergyDrift(1.0), fine = ContactEnergyDrift(0.5);
  // Measured: 7e-4 and 2e-5 of the perturbation's energy (without the floor, 6e-5 and
  // 2e-6): the order is the test; the bound says the drift is small.
  EXPECT_LT(fine, 1e-4);
  EXPECT_GT(coarse / fine, 8.0) << coarse << " " << fine;
}

// mooring.md §6: the Lindahl circle x = 32.554 + 0.2 R cos(w t), y = 3.3 - 0.2 R sin(w t),
// R the one-period ramp; at rest at t = 0 and the velocity the position's derivative
// (central differences, h = 1e-6 s: error ~ h^2 |U'''| ~ 1e-12 m/s).
TEST(TopMotion, RampedCircleStartsAtRestAndIsSmooth) {
  TopMotionSpec spec;
  spec.kind = TopMotionKind::kHarmonic;
  spec.position_m = {32.554, 3.3};
  spec.amplitude_m = {0.2, 0.2};
  spec.period_s = 3.5;
  spec.phase_rad = {std::numbers::pi / 2, std::numbers::pi};
  spec.ramp_s = 3.5;
  const TopMotion motion(spec);
  EXPECT_DOUBLE_EQ(motion.Position(0.0)[0], 32.554);
  EXPECT_NEAR(motion.Position(0.0)[1], 3.3, 1e-15);
  EXPECT_EQ(motion.Velocity(0.0)[0], 0.0);
  const double w = 2 * std::numbers::pi / 3.5;
  for (double t : {0.3, 1.7, 3.4, 3.6, 7.0, 12.25}) {
    const double ramp = t < 3.5 ? 0.5 * (1 - std::cos(std::numbers::pi * t / 3.5)) : 1.0;
    EXPECT_NEAR(motion.Position(t)[0], 32.554 + 0.2 * ramp * std::cos(w * t), 1e-14) << t;
    EXPECT_NEAR(motion.Position(t)[1], 3.3 - 0.2 * ramp * std::sin(w * t), 1e-14) << t;
    const double h = 1e-6;
    for (int axis = 0; axis < 2; ++axis)
      EXPECT_NEAR(motion.Velocity(t)[axis], (motion.Position(t + h)[axis] - motion.Position(t - h)[axis]) / (2 * h),
                  1e-8)
          << t;
  }
}

// A tow from rest (top.kind = "ramp"): dU/dt = V S((t - t0)/tr), the cosine shape S =
// (1 - cos(pi tau))/2, so U = U0 + V (tau tr / 2 - tr sin(pi tau) / (2 pi)) during the rise
// and U0 + V (tr/2 + t - t0 - tr) after (closed forms); the velocity the position's
// derivative (central differences, h = 1e-6 s: error ~ h^2 |d3U/dt3| ~ 1e-12 m/s); at rest
// before t0; the rise's ends are breakpoints.
TEST(TopMotion, RampIsATowFromRest) {
  TopMotionSpec spec;
  spec.kind = TopMotionKind::kRamp;
  spec.position_m = {1.0, -0.5};
  spec.velocity_m_s = {0.6, -0.1};
  spec.start_s = 0.5;
  spec.rise_time_s = 2.0;
  const TopMotion motion(spec);
  EXPECT_EQ(motion.Position(0.2)[0], 1.0);
  EXPECT_EQ(motion.Velocity(0.2)[1], 0.0);
  for (double t : {0.7, 1.5, 2.49, 2.51, 4.0}) {
    const double tau = (t - 0.5) / 2.0;
    const double distance = tau < 1 ? tau * 2.0 / 2 - 2.0 * std::sin(std::numbers::pi * tau) / (2 * std::numbers::pi)
                                    : 1.0 + (t - 2.5);
    EXPECT_NEAR(motion.Position(t)[0], 1.0 + 0.6 * distance, 1e-14) << t;
    EXPECT_NEAR(motion.Position(t)[1], -0.5 - 0.1 * distance, 1e-14) << t;
    const double h = 1e-6;
    for (int axis = 0; axis < 2; ++axis)
      EXPECT_NEAR(motion.Velocity(t)[axis], (motion.Position(t + h)[axis] - motion.Position(t - h)[axis]) / (2 * h),
                  1e-8)
          << t;
  }
  EXPECT_EQ(motion.Velocity(3.0)[0], 0.6);
  EXPECT_EQ(motion.Breakpoints(), (std::vector<double>{0.5, 2.5}));
}

// A [top] table that starts after t = 0 already moving: the top jumps there from rest, and
// the initial state says so (a warning; the run is the user's to want). At rest there: none.
TEST(TopMotion, ALateTableThatStartsMovingIsWarnedOf) {
  CaseSpec spec = ReadCaseFile(testing::DataPath("data/cases/ward_rubber_payout.toml"));
  spec.winch.kind = WinchKind::kFixed;
  spec.top.kind = TopMotionKind::kTable;
  spec.top.table_time_s = {0.5, 1.5, 2.5};
  spec.top.table_x_m = {0.0, 0.4, 0.8};
  spec.top.table_y_m = {0.0, 0.0, 0.0};
  spec.top.position_m = {0.0, 0.0};
  auto warnings = [](const CaseSpec& s) {
    const CableSystem sys = MakeCableSystem(s);
    return MakeInitialState(s, sys, MakeSpectralMesh(s.numerics)).warnings;
  };
  const std::vector<std::string> moving = warnings(spec);
  ASSERT_EQ(moving.size(), 1u);
  EXPECT_NE(moving[0].find("the [top] table starts at t = 0.5 s moving at (0.4, 0) m/s"), std::string::npos)
      << moving[0];
  spec.top.table_x_m = {0.0, 0.0, 0.0};  // a table that holds the top: no jump
  for (const std::string& w : warnings(spec)) EXPECT_EQ(w.find("[top] table"), std::string::npos) << w;
}

// The explicit schemes' step on a floor (CableModel::MaxFrequency): the contact term is the
// fastest root of m_y s^2 + c s + k = 0 with 1/m_y = sin^2/m + cos^2/(m + m_a) at 15 deg (the
// static Lindahl chain lies flatter), added in quadrature to the axial estimate, which the
// same case without a floor gives (closed form; round-off). It is also the same at another
// state of the line on its floor (a lifted middle), so the step does not follow the state.
TEST(SeabedContact, StepEstimateUsesTheNodesInertiaAlongTheNormal) {
  CaseSpec spec = ReadCaseFile(testing::DataPath("data/cases/lindahl_T3.5s.toml"));
  const SpectralMesh mesh = MakeSpectralMesh(spec.numerics);
  const CableSystem sys = MakeCableSystem(spec);
  const InitialState init = MakeInitialState(spec, sys, mesh);
  const CableModel<double> model(sys, sys.coefficients, mesh, init.lambda0);
  CaseSpec floorless = spec;
  floorless.seabed.present = false;
  const CableSystem free_sys = MakeCableSystem(floorless);
  const CableModel<double> free_model(free_sys, free_sys.coefficients, mesh, init.lambda0);
  const double axial = free_model.MaxFrequency(0.0, init.y.data());
  const double m = sys.m, ma = spec.cable.Cm * sys.rho * sys.a_added_mass, angle = 15.0 * std::numbers::pi / 180.0;
  const double my = 1.0 / (std::sin(angle) * std::sin(angle) / m + std::cos(angle) * std::cos(angle) / (m + ma));
  const double k = sys.seabed.stiffness, c = sys.seabed.damping, disc = c * c - 4.0 * my * k;
  const double contact = disc > 0 ? (c + std::sqrt(disc)) / (2.0 * my) : std::sqrt(k / my);
  EXPECT_NEAR(model.MaxFrequency(0.0, init.y.data()), std::hypot(axial, contact), 1e-9 * contact);
  EXPECT_LT(contact, 0.75 * (c + std::sqrt(c * c - 4.0 * m * k)) / (2.0 * m)) << "below the chain's mass alone";
  VectorX<double> lifted = init.y;
  const StateLayout& layout = model.layout();
  for (int j = layout.first_free_node(); j <= layout.last_free_node(); ++j)
    lifted[layout.Position(j, 1)] += 0.002 * std::sin(std::numbers::pi * mesh.sigma[j]);
  EXPECT_EQ(model.MaxFrequency(0.0, lifted.data()), model.MaxFrequency(0.0, init.y.data()));
}

// The Kelvin-Voigt damping in a slack segment (docs/case-format.md,
// model.axial_damping_when_slack). The chain at rest, then every free node pulled halfway
// towards the anchor (the law's strain e - 1 ~ -0.5: slack) and moving on towards it with
// v = -r q, so that de/dt = t . D V / lambda = -r e at every point of the lower half. The
// tension there is the smoothed law's EA delta softplus(...) ~ 0 plus, only when asked,
// c_v de/dt = -c_v r e (a push): exact arithmetic of one right-hand side, so the tolerance
// is the softplus's leftover, EA delta exp(-0.5 / delta) = 0, and round-off.
double SlackTension(bool damped_when_slack, int node, double* stretch) {
  CaseSpec spec = LindahlAtRest(4, 4, false);
  spec.model.axial_damping_Ns = 2.0;
  spec.model.axial_damping_when_slack = damped_when_slack;
  testing::ModelUnderTest built(spec);
  const StateLayout& layout = built.model.layout();
  const double r = 0.1;  // 1/s
  VectorX<double> y = built.init.y;
  for (int j = 1; j < built.col.n; ++j)
    for (int axis = 0; axis < 2; ++axis) {
      y[layout.Position(j, axis)] *= 0.5;
      y[layout.Velocity(j, axis)] = -r * y[layout.Position(j, axis)];
    }
  VectorX<double> rates(built.model.Size());
  const CableWorkspace<double>& w = built.model.Evaluate(0.0, y.data(), rates.data());
  *stretch = w.e[node];
  return w.te[node];
}

TEST(SlackDamping, PushesInASlackSegmentOnlyWhenAsked) {
  // Inside elements (an interface's tension is gathered from both sides, its stretch is
  // not), in the lower half of 17 nodes, away from the top's element.
  for (int node : {2, 5, 6, 10}) {
    double e_off = 0, e_on = 0;
    const double off = SlackTension(false, node, &e_off);
    const double on = SlackTension(true, node, &e_on);
    ASSERT_LT(e_off, 0.6) << "node " << node << " is not slack";
    EXPECT_NEAR(off, 0.0, 1e-12) << "node " << node;
    EXPECT_NEAR(on, -2.0 * 0.1 * e_on, 1e-12) << "node " << node;
  }
}

}  // namespace seabed_test
}  // namespace cablefit
