// Legendre–Gauss–Lobatto (LGL) collocation on sigma in [0, 1] (model.md §3.1).
//
// Nodes x_j in [-1, 1]: x_0 = -1, x_n = 1 and the n - 1 roots of L_n'(x); sigma_j =
// (1 + x_j)/2. Quadrature weights on [0, 1]: w_j = 1 / (n (n + 1) L_n(x_j)^2), exact for
// polynomials of degree <= 2n - 1. Differentiation matrix d/dsigma from barycentric
// weights b_j = 1 / prod_{k != j} (sigma_j - sigma_k):
//   D_ij = (b_j / b_i) / (sigma_i - sigma_j) (i != j),  D_ii = -sum_{j != i} D_ij,
// exact on polynomials of degree <= n; the negative-sum diagonal keeps D * 1 = 0 to
// round-off. The paper's Gauss points for the weight sigma(1 - sigma) are these interior
// nodes; its projection operator differs from D by top-mode aliasing (model.md §3.2).
#pragma once

#include <vector>

namespace cablefit {

struct Collocation {
  int n = 0;                   // polynomial degree; num_nodes() = n + 1
  std::vector<double> sigma;   // ascending, sigma_0 = 0 (sphere), sigma_n = 1 (top)
  std::vector<double> weight;  // LGL weights on [0, 1], summing to 1
  std::vector<double> d;       // (n+1) x (n+1) d/dsigma, row-major: d[i*(n+1) + j]

  int num_nodes() const { return n + 1; }
  double D(int i, int j) const { return d[i * (n + 1) + j]; }
};

// The smallest and largest number of nodes the simulator supports.
inline constexpr int kMinNodes = 3;
inline constexpr int kMaxNodes = 64;

// Builds the LGL collocation with num_nodes = n + 1 nodes (kMinNodes..kMaxNodes).
// Throws InputError naming numerics.nodes outside that range.
Collocation MakeLglCollocation(int num_nodes);

// Legendre polynomial L_n(x) and its derivative, by the three-term recurrence.
void LegendreAndDerivative(int n, long double x, long double* value, long double* derivative);

}  // namespace cablefit
