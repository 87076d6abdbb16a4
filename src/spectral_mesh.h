// GLL spectral elements on sigma in [0, 1] (../shared/docs/mooring.md §1, docs/model.md §3).
//
// K uniform elements of degree p, each carrying the p + 1 Legendre–Gauss–Lobatto points of
// the reference element (src/collocation.h) mapped onto [sigma_e, sigma_e + J_e],
// J_e = 1/K; neighbours share their interface node (C0), so there are K p + 1 nodes.
// The mass is lumped: node i carries the assembled quadrature weight
//   W_i = sum over elements e containing i of J_e w_l(i),
// which sums to 1. On element e the derivative d/dsigma is D_e = D / J_e, D the reference
// element's differentiation matrix. K = 1 is exactly the single-element LGL collocation
// (sigma, weights and D bit for bit), so every K = 1 case reproduces the earlier results.
#pragma once

#include <vector>

#include "src/case_spec.h"
#include "src/collocation.h"

namespace cablefit {

struct SpectralMesh {
  int elements = 1;            // K
  int degree = 0;              // p
  int n = 0;                   // index of the last node (the top): K p; num_nodes() = n + 1
  std::vector<double> sigma;   // ascending, sigma_0 = 0, sigma_n = 1
  std::vector<double> weight;  // lumped weights W_i on [0, 1], summing to 1
  Collocation reference;       // the degree-p element on [0, 1]
  std::vector<double> element_length;  // J_e
  std::vector<std::vector<double>> d;  // D_e = D / J_e per element, row-major (p+1) x (p+1)
  // kappa: the largest wavenumber (in sigma) the mesh carries with both ends held, for the
  // explicit schemes' step, omega_max ~ c kappa / lambda for axial waves of speed c along
  // s: sqrt(mu_max) of the lumped weak Laplacian W^-1 S, S_ij = sum_e sum_q J_e w_q
  // (D_e)_qi (D_e)_qj, on the interior nodes. With interfaces it is ~1.94 times
  // 1.2 / (J sigma_1) (an interface node is as stiff as a free element end) and barely
  // moves (< 1.5%) if node 0 is free instead; on one element it is within 0.2% of
  // 1.2 / sigma_1 at p = 9 (+19% at p = 4, -1.7% at p = 15).
  double held_ends_wavenumber = 0.0;

  int num_nodes() const { return n + 1; }
  int points_per_element() const { return degree + 1; }
  // The global node of element e's local point l.
  int Node(int e, int l) const { return e * degree + l; }
  // A node shared by two elements.
  bool IsInterface(int node) const { return node > 0 && node < n && node % degree == 0; }
};

// The largest total node count (K p + 1) the simulator accepts: the implicit integrator
// factors a dense Jacobian of 4 (K p + 1) rows.
inline constexpr int kMaxMeshNodes = 321;

// K elements of degree p (1 <= K, kMinNodes - 1 <= p <= kMaxNodes - 1, K p + 1 <=
// kMaxMeshNodes). Throws InputError naming numerics.elements / numerics.degree.
SpectralMesh MakeSpectralMesh(int elements, int degree);
// The mesh a case's [numerics] asks for: elements and degree, or nodes = N as one element
// of degree N - 1.
inline SpectralMesh MakeSpectralMesh(const NumericsSpec& numerics) {
  return MakeSpectralMesh(numerics.elements, numerics.Degree());
}

}  // namespace cablefit
