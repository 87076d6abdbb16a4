// Spectral elements, the state layout and the anchored end (issue 11; mooring.md §1, §2, §7):
// - the mesh: K = 1 is the LGL collocation bit for bit; the lumped quadrature and the
//   element derivatives are exact on piecewise polynomials of the degrees GLL integrates
//   and differentiates exactly (round-off tolerances);
// - K = 1 reproduces the single-element kernel it replaced: one right-hand side at a state
//   off equilibrium, and every bundled case's output history (tests/data/pre_sem/, written
//   by commit d66e74e), within 1e-6 of each channel's largest magnitude (the bound;
//   they agree to the last bit today, so any change to the K = 1 arithmetic shows);
// - the explicit step's frequency estimate bounds the Jacobian's spectral radius on
//   multi-element meshes (interfaces are twice as stiff as one element's end);
// - the elastic catenary between two fixed points (mooring.md §7(e), closed form) through
//   the anchored end, at one element and at four, and K- and p-convergence of a dynamic run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "src/cable_model.h"
#include "src/error.h"
#include "src/cable_system.h"
#include "src/case_file.h"
#include "src/initial_state.h"
#include "src/simulation.h"
#include "src/spectral_mesh.h"
#include "tests/csv_table.h"
#include "tests/eigenvalues.h"
#include "tests/model_under_test.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace sem_test {

using testing::DataPath;

const char* const kBundledCases[] = {
    "meggitt_nylon_buoy_relaxation", "meggitt_nylon_buoy_relaxation_moordyn", "meggitt_rubber_anchor_last",
    "meggitt_rubber_anchor_last_moordyn", "ward_nylon_reelin", "ward_nylon_reelin_moordyn",
    "ward_rubber_payout", "ward_rubber_payout_moordyn"};

using testing::ReadTable;
using testing::Table;

TEST(SpectralMesh, OneElementIsTheCollocationBitForBit) {
  for (int nodes : {3, 10, 16, 64}) {
    const Collocation c = MakeLglCollocation(nodes);
    const SpectralMesh m = MakeSpectralMesh(1, nodes - 1);
    EXPECT_EQ(m.n, c.n);
    EXPECT_EQ(m.sigma, c.sigma);
    EXPECT_EQ(m.weight, c.weight);
    EXPECT_EQ(m.d[0], c.d);
  }
}

TEST(SpectralMesh, LumpedQuadratureExactOnPiecewiseDegree2pMinus1) {
  // Each element's GLL rule integrates degree 2p - 1 exactly, so the lumped weights do for
  // any global polynomial of that degree: int_0^1 sigma^k = 1 / (k + 1).
  for (int elements : {1, 2, 3, 7}) {
    for (int degree : {2, 4, 6}) {
      const SpectralMesh m = MakeSpectralMesh(elements, degree);
      ASSERT_EQ(m.num_nodes(), elements * degree + 1);
      for (int k = 0; k <= 2 * degree - 1; ++k) {
        double sum = 0;
        for (int i = 0; i <= m.n; ++i) sum += m.weight[i] * std::pow(m.sigma[i], k);
        EXPECT_NEAR(sum, 1.0 / (k + 1), 1e-14) << elements << " x " << degree << ", k = " << k;
      }
      for (int i = 1; i <= m.n; ++i) EXPECT_GT(m.sigma[i], m.sigma[i - 1]);
      EXPECT_EQ(m.sigma.front(), 0.0);
      EXPECT_EQ(m.sigma.back(), 1.0);
    }
  }
}

TEST(SpectralMesh, ElementDerivativesExactOnDegreeP) {
  // D_e differentiates the element's degree-p interpolant: exact for sigma^k, k <= p.
  const SpectralMesh m = MakeSpectralMesh(5, 6);
  const int points = m.points_per_element();
  for (int k = 0; k <= m.degree; ++k)
    for (int e = 0; e < m.elements; ++e)
      for (int l = 0; l < points; ++l) {
        double d = 0;
        for (int j = 0; j < points; ++j) d += m.d[e][l * points + j] * std::pow(m.sigma[m.Node(e, j)], k);
        const double exact = k == 0 ? 0.0 : k * std::pow(m.sigma[m.Node(e, l)], k - 1);
        EXPECT_NEAR(d, exact, 1e-11 * (1 + std::fabs(exact))) << "k " << k << " element " << e << " point " << l;
      }
}

TEST(SpectralMesh, RejectsMeshesOutOfRange) {
  EXPECT_THROW(MakeSpectralMesh(0, 4), InputError);
  EXPECT_THROW(MakeSpectralMesh(2, 1), InputError);
  EXPECT_THROW(MakeSpectralMesh(2, 64), InputError);
  EXPECT_THROW(MakeSpectralMesh(81, 4), InputError);  // 325 nodes > kMaxMeshNodes
  EXPECT_NO_THROW(MakeSpectralMesh(80, 4));
}

// The K = 1 kernel's RHS at the stored state equals the pre-SEM kernel's: the same
// operations in the same order, so to round-off (1e-12 of the largest rate allows a
// compiler's reassociation; today they are identical).
TEST(PreSemRegression, OneElementRhsEqualsTheReplacedKernel) {
  for (const char* name : kBundledCases) {
    const CaseSpec spec = ReadCaseFile(DataPath(std::string("data/cases/") + name + ".toml"));
    const CableSystem sys = MakeCableSystem(spec);
    const SpectralMesh mesh = MakeSpectralMesh(spec.numerics);
    const InitialState init = MakeInitialState(spec, sys, mesh);
    const CableModel<double> model(sys, sys.coefficients, mesh, init.lambda0);
    const Table stored = ReadTable(DataPath(std::string("tests/data/pre_sem/") + name + "_rhs.csv"));
    ASSERT_EQ(static_cast<int>(stored.rows.size()), model.Size()) << name;
    VectorX<double> y(model.Size()), f(model.Size());
    double scale = 0;
    for (int i = 0; i < model.Size(); ++i) {
      y[i] = stored.rows[i][1];
      scale = std::max(scale, std::fabs(stored.rows[i][2]));
    }
    model.Rhs(0.3, y.data(), f.data());
    for (int i = 0; i < model.Size(); ++i)
      EXPECT_NEAR(f[i], stored.rows[i][2], 1e-12 * scale) << name << ": " << model.DescribeComponent(i);
  }
}

TEST(PreSemRegression, OneElementHistoriesOfEveryBundledCase) {
  for (const char* name : kBundledCases) {
    const CaseSpec spec = ReadCaseFile(DataPath(std::string("data/cases/") + name + ".toml"));
    const SimulationResult r = Simulate(spec);
    const Table stored = ReadTable(DataPath(std::string("tests/data/pre_sem/") + name + "_history.csv"));
    ASSERT_EQ(r.time_s.size(), stored.rows.size()) << name;
    const std::vector<std::pair<std::string, const std::vector<double>*>> channels = {
        {"time_s", &r.time_s},
        {"top_tension_N", &r.top_tension_N},
        {"top_wall_tension_N", &r.top_wall_tension_N},
        {"sphere_tension_N", &r.sphere_tension_N},
        {"sphere_wall_tension_N", &r.sphere_wall_tension_N},
        {"sphere_x_m", &r.sphere_x_m},
        {"sphere_y_m", &r.sphere_y_m},
        {"sphere_vx_m_s", &r.sphere_vx_m_s},
        {"sphere_vy_m_s", &r.sphere_vy_m_s},
        {"unstretched_length_m", &r.unstretched_length_m},
        {"payout_rate_m_s", &r.payout_rate_m_s},
        {"stretched_length_m", &r.stretched_length_m},
        {"min_tension_N", &r.min_tension_N}};
    for (const auto& [column, values] : channels) {
      const auto it = std::find(stored.header.begin(), stored.header.end(), column);
      ASSERT_NE(it, stored.header.end()) << column;
      const size_t c = static_cast<size_t>(it - stored.header.begin());
      double scale = 0, worst = 0;
      for (const auto& row : stored.rows) scale = std::max(scale, std::fabs(row[c]));
      for (size_t k = 0; k < stored.rows.size(); ++k) worst = std::max(worst, std::fabs((*values)[k] - stored.rows[k][c]));
      EXPECT_LE(worst, 1e-6 * std::max(scale, 1e-300)) << name << " " << column << " (scale " << scale << ")";
    }
  }
}

// The held-ends wavenumber (src/spectral_mesh.cc: Lanczos and bisection) is the square
// root of the largest eigenvalue of W^-1 S, S the assembled weak Laplacian on the nodes
// between the ends. Reference: S assembled here from the mesh's own D and weights and
// the eigenvalues of W^-1 S by Eigen's general eigensolver (tests/eigenvalues.h); agreement
// to 1e-10 relative (both are round-off accurate; the solver's own error on these
// matrices of up to 160 rows is ~1e-13).
TEST(SpectralMesh, HeldEndsWavenumberIsTheLaplaciansLargestEigenvalue) {
  for (auto [elements, degree] : {std::pair{1, 2}, {1, 9}, {1, 30}, {2, 5}, {4, 6}, {8, 4}, {3, 8}, {20, 8}, {40, 4}}) {
    const SpectralMesh mesh = MakeSpectralMesh(elements, degree);
    const int interior = mesh.n - 1, points = degree + 1;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(interior, interior);
    for (int e = 0; e < elements; ++e)
      for (int q = 0; q < points; ++q)
        for (int i = 0; i < points; ++i)
          for (int j = 0; j < points; ++j) {
            const int row = mesh.Node(e, i) - 1, col = mesh.Node(e, j) - 1;
            if (row < 0 || row >= interior || col < 0 || col >= interior) continue;
            a(row, col) += mesh.element_length[e] * mesh.reference.weight[q] * mesh.d[e][q * points + i] *
                           mesh.d[e][q * points + j] / mesh.weight[row + 1];
          }
    const double largest = testing::Eigenvalues(a).real().maxCoeff();
    EXPECT_NEAR(mesh.held_ends_wavenumber, std::sqrt(largest), 1e-10 * std::sqrt(largest))
        << elements << " x " << degree;
  }
}

// The explicit schemes' step rests on MaxFrequency: it must not fall below the Jacobian's
// spectral radius (checked at the static state, where it is computed exactly), nor far
// above it (steps would be needlessly small). Before the held-ends wavenumber, a
// two-element mesh was estimated at 0.52 of its spectral radius and diverged.
TEST(SpectralMesh, FrequencyEstimateBoundsTheSpectralRadius) {
  const CaseSpec base = ReadCaseFile(DataPath("data/cases/ward_rubber_payout.toml"));
  for (auto [elements, degree] : {std::pair{1, 9}, {2, 5}, {4, 6}, {8, 4}, {3, 8}}) {
    CaseSpec spec = base;
    spec.numerics.elements = elements;
    spec.numerics.degree = degree;
    const CableSystem sys = MakeCableSystem(spec);
    const SpectralMesh mesh = MakeSpectralMesh(spec.numerics);
    const InitialState init = MakeInitialState(spec, sys, mesh);
    const CableModel<double> model(sys, sys.coefficients, mesh, init.lambda0);
    Eigen::MatrixXd jacobian;
    model.Jacobian(0.0, init.y.data(), &jacobian);
    const double radius = testing::Eigenvalues(jacobian).cwiseAbs().maxCoeff();
    const double estimate = model.MaxFrequency(0.0, init.y.data());
    EXPECT_GE(estimate, 0.98 * radius) << elements << " x " << degree;
    EXPECT_LE(estimate, 1.3 * radius) << elements << " x " << degree;
  }
}

// mooring.md §7(e): L = 10 m, w = 0.699 N/m, EA = 1e4 N (law L), ends at (0, 0) and (9, 1) m
// (here shifted 10 m down, below the surface: the catenary does not move with it).
CaseSpec TwoFixedPoints(int elements, int degree) {
  CaseSpec c;
  c.name = "two_fixed_points";
  c.end0 = EndKind::kAnchor;
  c.anchor.position_m = {0.0, -10.0};
  c.cable.diameter_m = 0.01;
  const double area = std::numbers::pi * 0.01 * 0.01 / 4;
  c.cable.mass_per_length_kg_m = 0.699 / 9.81 + 1000.0 * area;  // w = (m - rho a) g = 0.699 N/m
  c.cable.EA_N = 1e4;
  c.cable.Cn = 1.2;
  c.cable.Ct = 0.0;
  c.cable.Cm = 1.0;
  c.winch.initial_length_m = 10.0;
  c.top.position_m = {9.0, -9.0};
  c.initial.kind = InitialKind::kStatic;
  c.model.law = ConstitutiveLaw::kLinear;
  c.model.compression = Compression::kAllow;
  c.numerics.elements = elements;
  c.numerics.degree = degree;
  c.numerics.nodes = elements * degree + 1;
  c.numerics.duration_s = 1.0;
  return c;
}

// The statics of the two-fixed-points line at a mesh: horizontal and vertical tension at
// the top, and the tensions at both ends.
struct Catenary {
  double horizontal, vertical, top, bottom;
  std::vector<double> horizontal_at_nodes;
  int size, nodes;
};

Catenary SolveTwoFixedPoints(int elements, int degree) {
  testing::ModelUnderTest built(TwoFixedPoints(elements, degree));
  const CableWorkspace<double>& w = built.AtRest();
  const CableModel<double>& model = built.model;
  const int n = built.col.n;
  EXPECT_DOUBLE_EQ(w.px[0], 0.0);
  EXPECT_DOUBLE_EQ(w.py[0], -10.0);
  Catenary c{w.te[n] * w.tx[n], w.te[n] * w.ty[n], w.te[n], w.te[0], {}, model.Size(), built.col.num_nodes()};
  for (int j = 0; j <= n; ++j) c.horizontal_at_nodes.push_back(w.te[j] * w.tx[j]);
  return c;
}

TEST(AnchoredEnd, ElasticCatenaryBetweenTwoFixedPoints) {
  // The reference is given to 7 significant digits, so the tolerance is half a unit of the
  // last (5e-7 N). These meshes are converged far below it (one element of degree 32, the
  // finest run, differs from them by < 2e-9 N); coarser ones are tested for their trend.
  for (auto [elements, degree] : {std::pair{1, 24}, {2, 16}, {4, 12}}) {
    const Catenary c = SolveTwoFixedPoints(elements, degree);
    EXPECT_EQ(c.size, 4 * (c.nodes - 2)) << "an anchored node 0 carries no state";
    EXPECT_NEAR(c.horizontal, 4.002951, 5e-7) << elements << " x " << degree;
    EXPECT_NEAR(c.vertical, 4.027636, 5e-7) << elements << " x " << degree;
    EXPECT_NEAR(c.top, 5.678509, 5e-7) << elements << " x " << degree;
    EXPECT_NEAR(c.bottom, 4.979881, 5e-7) << elements << " x " << degree;
    // The horizontal tension is the same at every node (no horizontal load at rest).
    for (size_t j = 0; j < c.horizontal_at_nodes.size(); ++j)
      EXPECT_NEAR(c.horizontal_at_nodes[j], 4.002951, 5e-7) << elements << " x " << degree << ", node " << j;
  }
}

TEST(AnchoredEnd, StaticsConvergeInPAndK) {
  // The top tension's error against the closed form. p at K = 2 (exponential: observed
  // 1.0e-2, 1.3e-4, 1.4e-7 at p = 4, 8, 12), and K at p = 4 (algebraic: 5.2e-3, 8.2e-4,
  // 7.6e-5 at K = 8, 16, 32, orders 2.7 and 3.4, approaching p = 4 from below).
  auto error = [](int elements, int degree) { return std::fabs(SolveTwoFixedPoints(elements, degree).top - 5.678509); };
  const double p4 = error(2, 4), p8 = error(2, 8), p12 = error(2, 12);
  EXPECT_LT(p8, p4 / 30) << p4 << " " << p8;
  EXPECT_LT(p12, p8 / 30) << p8 << " " << p12;
  const double k8 = error(8, 4), k16 = error(16, 4), k32 = error(32, 4);
  EXPECT_LT(k16, k8 / 4) << k8 << " " << k16;
  EXPECT_LT(k32, k16 / 4) << k16 << " " << k32;
}

// Dynamic K- and p-convergence on the payout, with BS3 at rtol 1e-10 so that the time
// error (1e-9) is far below the spatial one: the top tension over the run against one
// element of degree 32 (whose own error, against degree 39, is 9e-7 of the peak, a
// third of the finest error compared here, 3e-6; the bounds' margins absorb it). The
// cosine speed ramp has a jump in its jerk, so convergence is algebraic even on one
// element; the bounds are the observed factors with a margin: K doubling at p = 3
// (observed 4.1, 4.0, 5.4), p + 2 at K = 2 (observed 2.8, 3.1, 3.2).
TEST(SpectralMesh, PayoutConvergesInKAndP) {
  CaseSpec base = ReadCaseFile(DataPath("data/cases/ward_rubber_payout.toml"));
  base.numerics.integrator = IntegratorKind::kBs3;
  base.numerics.rtol = 1e-10;
  auto run = [&](int elements, int degree) {
    CaseSpec s = base;
    s.numerics.elements = elements;
    s.numerics.degree = degree;
    return Simulate(s).top_tension_N;
  };
  const std::vector<double> reference = run(1, 32);
  double peak = 0;
  for (double x : reference) peak = std::max(peak, std::fabs(x));
  auto error = [&](int elements, int degree) {
    const std::vector<double> t = run(elements, degree);
    double worst = 0;
    for (size_t k = 0; k < t.size(); ++k) worst = std::max(worst, std::fabs(t[k] - reference[k]));
    return worst / peak;
  };
  const double k1 = error(1, 3), k2 = error(2, 3), k4 = error(4, 3), k8 = error(8, 3);
  EXPECT_LT(k2, k1 / 3) << k1 << " " << k2;
  EXPECT_LT(k4, k2 / 3) << k2 << " " << k4;
  EXPECT_LT(k8, k4 / 3) << k4 << " " << k8;
  const double p5 = error(2, 5), p7 = error(2, 7), p9 = error(2, 9);
  EXPECT_LT(p5, k2 / 2) << k2 << " " << p5;
  EXPECT_LT(p7, p5 / 2) << p5 << " " << p7;
  EXPECT_LT(p9, p7 / 2) << p7 << " " << p9;
}

}  // namespace sem_test
}  // namespace cablefit
