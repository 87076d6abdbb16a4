// Static solutions against closed forms (model.md §6 (a), (b), (h)):
// (a) a vertical cable with a sphere: Te(s) = Ws + w s, e = EA/(EA - Te) (law P),
//     y(s) = -(EA/w) ln((EA - Te(s))/(EA - Te(lambda))); law L: L = lambda + (Ws lambda + w lambda^2/2)/EA;
// (b) the elastic catenary of a sphere in a uniform current (sphere drag H = kd C^2);
// (h) spectral convergence of (b) in N.
// The collocation solution of (a) is exact up to the polynomial approximation of a nearly
// linear e(s) (relative variation 1e-3): 1e-9 at N >= 6 is round-off plus that.
#include <gtest/gtest.h>

#include <cmath>

#include "src/cable_model.h"
#include "src/cable_system.h"
#include "src/spectral_mesh.h"
#include "src/error.h"
#include "src/initial_state.h"
#include "src/statics.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace statics_test {

using testing::CaseB;
using testing::Interpolate;
using testing::Material;
using testing::VerificationCase;

struct Static {
  CableSystem sys;
  SpectralMesh col;
  InitialState state;
  std::vector<double> e, te, x, y;
};

Static Solve(const CaseSpec& spec) {
  Static s{MakeCableSystem(spec), MakeSpectralMesh(spec.numerics), {}, {}, {}, {}, {}};
  s.state = MakeInitialState(spec, s.sys, s.col);
  CableModel<double> model(s.sys, s.sys.coefficients, s.col, s.state.lambda0);
  VectorX<double> f(model.Size());
  const CableWorkspace<double>& w = model.Evaluate(0.0, s.state.y.data(), f.data());
  s.e = w.e;
  s.te = w.te;
  s.x = w.px;
  s.y = w.py;
  return s;
}

TEST(StaticVertical, RubberLawP) {
  for (int nodes : {6, 10, 25}) {
    const Static s = Solve(VerificationCase(Material::kRubber, 1.52, nodes));
    const int n = s.col.n;
    EXPECT_NEAR(s.te[n], 4.3825114, 1e-7) << nodes;
    EXPECT_NEAR(s.e[0], 1.94358171, 1e-8) << nodes;
    EXPECT_NEAR(s.e[n], 1.94911149, 1e-8) << nodes;
    EXPECT_NEAR(-s.y[0], 2.95844285, 1e-8) << nodes;
    EXPECT_NEAR(Interpolate(s.col.reference, s.y.data(), 1, 0.5), -1.48027208, 1e-8) << nodes;
    const double wall0 = s.te[0] + s.sys.rho * s.sys.g * s.sys.a * s.y[0] / s.e[0];
    EXPECT_NEAR(wall0, 4.1779563, 1e-7) << nodes;
    for (int j = 0; j <= n; ++j) EXPECT_EQ(s.x[j], 0.0);
  }
}

TEST(StaticVertical, ExactAgainstClosedFormAtEveryNode) {
  // At N = 10 every node matches the closed form to 1e-10 (model.md: <= 1e-10 for N >= 4).
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, 10);
  const Static s = Solve(spec);
  const double ws = s.sys.SphereWetWeight(), w = s.sys.CableWetWeight(), ea = spec.cable.EA_N, lambda = 1.52;
  const double te_top = ws + w * lambda;
  for (int j = 0; j <= s.col.n; ++j) {
    const double sj = lambda * s.col.sigma[j];
    const double te = ws + w * sj;
    const double y = -(ea / w) * std::log((ea - te) / (ea - te_top));
    EXPECT_NEAR(s.y[j], y, 1e-10) << j;
    EXPECT_NEAR(s.te[j], te, 1e-10) << j;
  }
}

TEST(StaticVertical, RubberLawL) {
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, 10);
  spec.model.law = ConstitutiveLaw::kLinear;
  const Static s = Solve(spec);
  EXPECT_NEAR(-s.y[0], 2.259048, 1e-6);
}

TEST(StaticVertical, NylonPrintedValues) {
  const Static s = Solve(VerificationCase(Material::kNylon, 16.7, 10));
  const int n = s.col.n;
  EXPECT_NEAR(s.te[n], 4.2731837, 1e-7);
  EXPECT_NEAR(s.e[0], 1.00438855, 1e-8);
  EXPECT_NEAR(s.e[n], 1.00429152, 1e-8);
  EXPECT_NEAR(-s.y[0], 16.77247857, 1e-8);
  const double wall0 = s.te[0] + s.sys.rho * s.sys.g * s.sys.a * s.y[0] / s.e[0];
  EXPECT_NEAR(wall0, 4.0798818, 1e-7);
}

TEST(StaticVertical, StretchedInitialLengthIsMatched) {
  // Giving the static stretched length 2.95844285 m must recover lambda0 = 1.52 m.
  CaseSpec spec = VerificationCase(Material::kRubber, 2.95844285, 10);
  spec.winch.length_reference = LengthReference::kStretched;
  const Static s = Solve(spec);
  EXPECT_NEAR(s.state.lambda0, 1.52, 1e-8);
  EXPECT_NEAR(-s.y[0], 2.95844285, 1e-10);
}

// model.md §6(b): reference sphere position relative to the top; quadrature of the
// closed form agrees to 1e-9, and N = 10 is at the 1e-12 floor of (h).
TEST(StaticCatenary, SphereInCurrentLawP) {
  const Static s = Solve(CaseB(12, ConstitutiveLaw::kPaper));
  EXPECT_NEAR(s.x[0], 6.883741527, 1e-8);
  EXPECT_NEAR(s.y[0], -7.466528754, 1e-8);
  EXPECT_NEAR(s.te[0], 9.259808, 1e-6);
  EXPECT_NEAR(s.te[s.col.n], 14.977451, 1e-6);
  // Top angle from the horizontal: 58.373 degrees.
  const int n = s.col.n;
  CableModel<double> model(s.sys, s.sys.coefficients, s.col, s.state.lambda0);
  VectorX<double> f(model.Size());
  const CableWorkspace<double>& w = model.Evaluate(0.0, s.state.y.data(), f.data());
  EXPECT_NEAR(std::atan2(std::fabs(w.ty[n]), std::fabs(w.tx[n])) * 180 / std::numbers::pi, 58.373, 1e-3);
}

TEST(StaticCatenary, SphereInCurrentLawL) {
  const Static s = Solve(CaseB(12, ConstitutiveLaw::kLinear));
  EXPECT_NEAR(s.x[0], 6.879904880, 1e-8);
  EXPECT_NEAR(s.y[0], -7.462057174, 1e-8);
}

// (h): error of the sphere position at N = 3, 4, 5, 6, 8, 10 is 6.4e-2, 3.3e-3, 1.0e-4,
// 1.5e-6, 2.3e-9, 1.3e-12; assert the reference magnitudes within a factor 3 and
// err(N+2)/err(N) < 0.02 above the 1e-12 floor.
TEST(StaticCatenary, SpectralConvergence) {
  const int nodes[] = {3, 4, 5, 6, 8, 10};
  const double reference[] = {6.4e-2, 3.3e-3, 1.0e-4, 1.5e-6, 2.3e-9, 1.3e-12};
  std::vector<double> err;
  for (int k = 0; k < 6; ++k) {
    const Static s = Solve(CaseB(nodes[k], ConstitutiveLaw::kPaper));
    err.push_back(std::hypot(s.x[0] - 6.883741527, s.y[0] + 7.466528754));
    if (reference[k] > 1e-10) {
      EXPECT_LT(err.back(), 3 * reference[k]) << nodes[k];
      EXPECT_GT(err.back(), reference[k] / 3) << nodes[k];
    } else {
      EXPECT_LT(err.back(), 1e-9) << nodes[k];  // the reference itself is given to 1e-9
    }
  }
  EXPECT_LT(err[2] / err[0], 0.02);  // N = 5 vs 3
  EXPECT_LT(err[3] / err[1], 0.02);  // N = 6 vs 4
  EXPECT_LT(err[4] / err[3], 0.02);  // N = 8 vs 6
}

TEST(StaticPinned, AnchorLastSagAndFixedEndTension) {
  // Rubber anchor-last start: 1.8 m between (0, 0) and the sphere held at (1.5, 0); MoorDyn's
  // reference reports a sag of 0.44 m and a fixed-end tension of 0.0098 N (law L, no
  // thinning: agreement to a few per cent is what the model difference allows).
  CaseSpec spec = VerificationCase(Material::kRubber, 1.8, 25);
  spec.sphere.mass_kg = 0.48 / 9.81 + 1000.0 * testing::SphereVolume(0.0254);
  spec.initial.kind = InitialKind::kPinnedStatic;
  spec.initial.sphere_position_m = {1.5, 0.0};
  spec.model.compression = Compression::kSmooth;
  const Static s = Solve(spec);
  double min_y = 0;
  for (double y : s.y) min_y = std::min(min_y, y);
  EXPECT_NEAR(-min_y, 0.44, 0.01);
  EXPECT_NEAR(s.te[s.col.n], 0.0098432, 0.0098432 * 0.05);
  EXPECT_EQ(s.x[0], 1.5);
  EXPECT_EQ(s.y[0], 0.0);
}

CaseSpec BuoyHeldCase(SphereNode node) {
  CaseSpec spec = VerificationCase(Material::kNylon, 1.8, 10);
  spec.cable.Ct = 0.012;
  spec.cable.EA_N = 1050.0;
  spec.sphere.CD = 0.45;
  spec.sphere.mass_kg = -0.54 / 9.81 + 1000.0 * testing::SphereVolume(0.0254);
  spec.top.position_m = {0.0, -3.0};
  spec.initial.kind = InitialKind::kHeldStatic;
  spec.initial.sphere_x_m = 0.6;
  spec.model.sphere_node = node;
  return spec;
}

// The synthetic buoy start (shared/data/synthetic/meggitt_nylon_buoy_relaxation/meta.json,
// N = 10): node positions, anchor tension 0.58310381 N, holding force 0.19262738 N, from an
// independent implementation whose statics used the strong (paper) sphere equation. With
// the strong node ours must agree to round-off (1e-10 m; tension to 1e-8 N, since
// dTe/dx ~ EA/(lambda w_j) amplifies position round-off).
const double kBuoyNodes[10][2] = {
    {0.6, -1.3018946698632132},     {0.5756634729354955, -1.3701445703544852},
    {0.5210542796720187, -1.5234837370141812}, {0.44239717705934833, -1.7448152582311016},
    {0.3483499301184512, -2.0101784680280437}, {0.24918470849719224, -2.2908407640623545},
    {0.15564714571132168, -2.5563849546458917}, {0.07779445456278136, -2.7780021155591648},
    {0.02394503015416988, -2.9316110763374454}, {0.0, -3.0}};

TEST(StaticHeld, BuoyHeldAtXMatchesIndependentStatics) {
  const Static s = Solve(BuoyHeldCase(SphereNode::kStrong));
  for (int j = 0; j < 10; ++j) {
    EXPECT_NEAR(s.x[j], kBuoyNodes[j][0], 1e-10) << j;
    EXPECT_NEAR(s.y[j], kBuoyNodes[j][1], 1e-10) << j;
  }
  EXPECT_NEAR(s.te[s.col.n], 0.583103805636459, 1e-8);
  EXPECT_NEAR(std::fabs(s.state.holding_force_N[0]), 0.19262738373488333, 1e-8);
}

TEST(StaticHeld, WeakNodeDiffersOnlyByTheSphereNodesQuadratureShare) {
  // The weak node adds w0 lambda times the cable equation at sigma = 0 to the sphere's:
  // a discretisation difference, O(1e-7 m) here, and an exact equilibrium of the dynamics.
  const Static s = Solve(BuoyHeldCase(SphereNode::kWeak));
  for (int j = 0; j < 10; ++j) EXPECT_NEAR(s.y[j], kBuoyNodes[j][1], 2e-7) << j;
  EXPECT_NEAR(s.te[s.col.n], 0.583103805636459, 1e-4);
}

TEST(StaticErrors, HeldBeyondReachIsAnInputError) {
  CaseSpec spec = VerificationCase(Material::kNylon, 1.8, 10);
  spec.top.position_m = {0.0, -3.0};
  spec.initial.kind = InitialKind::kHeldStatic;
  spec.initial.sphere_x_m = 2.5;
  try {
    Solve(spec);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("initial.sphere_x_m = 2.5"), std::string::npos) << e.what();
  }
}

TEST(StaticErrors, MovingWinchAtStartIsAnInputError) {
  CaseSpec spec = VerificationCase(Material::kRubber, 1.52, 10);
  spec.winch.kind = WinchKind::kRamp;
  spec.winch.speed_m_s = 0.3;
  spec.winch.rise_time_s = 0.0;
  spec.winch.start_s = -1.0;
  EXPECT_THROW(Solve(spec), InputError);
}

}  // namespace statics_test
}  // namespace cablefit
