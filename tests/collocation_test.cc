// LGL nodes, weights and differentiation matrix against model.md §3.1's reference values
// (computed independently in high precision) and against exactness properties: D is exact
// on polynomials of degree <= n, the quadrature on degree <= 2n - 1, and W D + (W D)^T =
// diag(-1, 0, ..., 0, 1) (summation by parts, model.md §3.3).
#include "src/collocation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "src/error.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace collocation_test {

TEST(Collocation, ReferenceValuesN10) {
  // model.md §3.1, printed to 12 digits: compare to 1e-11.
  const Collocation c = MakeLglCollocation(10);
  ASSERT_EQ(c.num_nodes(), 10);
  const double sigma[] = {0.040233045917, 0.130613067447, 0.261037525095, 0.417360521167};
  for (int j = 1; j <= 4; ++j) EXPECT_NEAR(c.sigma[j], sigma[j - 1], 1e-11) << j;
  EXPECT_NEAR(c.weight[0], 1.0 / 90.0, 1e-15);
  EXPECT_NEAR(c.weight[1], 0.066652995426, 1e-11);
  EXPECT_NEAR(c.weight[4], 0.163769880592, 1e-11);
  EXPECT_NEAR(c.D(0, 1), 60.876290059, 1e-8);
  EXPECT_NEAR(c.D(1, 0), -10.148129406, 1e-8);
  EXPECT_NEAR(c.D(0, 0), -9.0 * 10.0 / 2.0, 1e-10);  // -n(n+1)/2
  EXPECT_NEAR(c.D(9, 9), 9.0 * 10.0 / 2.0, 1e-10);
}

TEST(Collocation, ReferenceValuesN25) {
  const Collocation c = MakeLglCollocation(25);
  EXPECT_NEAR(c.sigma[1], 0.006105027534, 1e-11);
  EXPECT_NEAR(c.weight[0], 1.0 / 600.0, 1e-15);
}

TEST(Collocation, SymmetricNodesAndUnitWeights) {
  for (int nodes : {3, 4, 7, 10, 25, 40, 64}) {
    const Collocation c = MakeLglCollocation(nodes);
    double sum = 0;
    for (int j = 0; j <= c.n; ++j) {
      sum += c.weight[j];
      EXPECT_NEAR(c.sigma[j] + c.sigma[c.n - j], 1.0, 1e-15) << nodes;
      if (j > 0) {
        EXPECT_GT(c.sigma[j], c.sigma[j - 1]);
      }
    }
    EXPECT_NEAR(sum, 1.0, 1e-14) << nodes;
  }
}

// D differentiates sigma^k exactly for k <= n; the error is round-off, which grows like
// n^2 (the size of D's entries) times machine epsilon.
TEST(Collocation, DifferentiationExactOnPolynomials) {
  for (int nodes : {4, 10, 25, 40}) {
    const Collocation c = MakeLglCollocation(nodes);
    const double tol = 1e-15 * c.n * c.n * 10;
    for (int k = 0; k <= c.n; ++k) {
      for (int i = 0; i <= c.n; ++i) {
        double df = 0;
        for (int j = 0; j <= c.n; ++j) df += c.D(i, j) * std::pow(c.sigma[j], k);
        const double exact = k == 0 ? 0.0 : k * std::pow(c.sigma[i], k - 1);
        EXPECT_NEAR(df, exact, tol * std::max(1.0, static_cast<double>(k))) << nodes << " k=" << k << " i=" << i;
      }
    }
  }
}

TEST(Collocation, QuadratureExactToDegree2nMinus1) {
  for (int nodes : {4, 10, 25}) {
    const Collocation c = MakeLglCollocation(nodes);
    for (int k = 0; k <= 2 * c.n - 1; ++k) {
      double q = 0;
      for (int j = 0; j <= c.n; ++j) q += c.weight[j] * std::pow(c.sigma[j], k);
      EXPECT_NEAR(q, 1.0 / (k + 1), 1e-14) << nodes << " k=" << k;
    }
    // Degree 2n is not: the quadrature of L_n^2 is 1/n instead of 1/(2n + 1), the factor
    // 2 + 1/n behind the paper's top-mode aliasing (model.md §3.2).
    double q = 0;
    for (int j = 0; j <= c.n; ++j) {
      long double ln, dln;
      LegendreAndDerivative(c.n, 2.0L * c.sigma[j] - 1.0L, &ln, &dln);
      q += c.weight[j] * static_cast<double>(ln * ln);
    }
    EXPECT_NEAR(q, 1.0 / c.n, 1e-13) << nodes;
    EXPECT_NEAR(q * (2 * c.n + 1), 2.0 + 1.0 / c.n, 1e-12) << nodes;
  }
}

TEST(Collocation, SummationByParts) {
  const Collocation c = MakeLglCollocation(12);
  for (int i = 0; i <= c.n; ++i)
    for (int j = 0; j <= c.n; ++j) {
      const double q = c.weight[i] * c.D(i, j) + c.weight[j] * c.D(j, i);
      const double expected = (i == j && i == 0) ? -1.0 : (i == j && i == c.n) ? 1.0 : 0.0;
      EXPECT_NEAR(q, expected, 1e-13) << i << "," << j;
    }
}

TEST(Collocation, RejectsUnsupportedNodeCounts) {
  EXPECT_THROW(MakeLglCollocation(2), InputError);
  EXPECT_THROW(MakeLglCollocation(65), InputError);
  try {
    MakeLglCollocation(1);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("numerics.nodes = 1"), std::string::npos);
  }
}

}  // namespace collocation_test
}  // namespace cablefit
