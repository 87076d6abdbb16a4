// Uniform GLL spectral-element mesh on [0, 1] (see spectral_mesh.h).
#include "src/spectral_mesh.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "src/error.h"

namespace cablefit {

SpectralMesh MakeSpectralMesh(int elements, int degree) {
  if (elements < 1)
    throw InputError("numerics.elements = " + std::to_string(elements) + ": must be at least 1");
  if (degree < kMinNodes - 1 || degree > kMaxNodes - 1)
    throw InputError("numerics.degree = " + std::to_string(degree) + ": must be between " +
                     std::to_string(kMinNodes - 1) + " and " + std::to_string(kMaxNodes - 1));
  if (static_cast<long>(elements) * degree + 1 > kMaxMeshNodes)
    throw InputError("numerics.elements = " + std::to_string(elements) + " of degree " + std::to_string(degree) +
                     " give " + std::to_string(static_cast<long>(elements) * degree + 1) + " nodes: at most " +
                     std::to_string(kMaxMeshNodes) + " are supported");
  SpectralMesh mesh;
  mesh.elements = elements;
  mesh.degree = degree;
  mesh.n = elements * degree;
  mesh.reference = MakeLglCollocation(degree + 1);
  const Collocation& ref = mesh.reference;
  const int points = degree + 1;
  mesh.sigma.assign(mesh.n + 1, 0.0);
  mesh.weight.assign(mesh.n + 1, 0.0);
  mesh.element_length.assign(elements, 1.0 / elements);
  mesh.d.assign(elements, std::vector<double>(ref.d.size()));
  for (int e = 0; e < elements; ++e) {
    // K = 1: start 0, length 1, so sigma, weights and D are the reference's exactly.
    const double start = static_cast<double>(e) / elements, length = mesh.element_length[e];
    for (int l = 0; l < points; ++l) {
      const int i = mesh.Node(e, l);
      if (l > 0 || e == 0) mesh.sigma[i] = start + length * ref.sigma[l];
      mesh.weight[i] += length * ref.weight[l];
    }
    for (size_t k = 0; k < ref.d.size(); ++k) mesh.d[e][k] = ref.d[k] / length;
  }
  mesh.sigma[mesh.n] = 1.0;

  // The weak Laplacian, symmetrised: W^-1/2 S W^-1/2 on nodes 1..n-1.
  const int interior = mesh.n - 1;
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(interior, interior);
  for (int e = 0; e < elements; ++e)
    for (int q = 0; q < points; ++q) {
      const double wq = mesh.element_length[e] * ref.weight[q];
      for (int a = 0; a < points; ++a) {
        const int i = mesh.Node(e, a) - 1;
        if (i < 0 || i >= interior) continue;
        for (int b = 0; b < points; ++b) {
          const int j = mesh.Node(e, b) - 1;
          if (j < 0 || j >= interior) continue;
          s(i, j) += wq * mesh.d[e][q * points + a] * mesh.d[e][q * points + b];
        }
      }
    }
  for (int i = 0; i < interior; ++i)
    for (int j = 0; j < interior; ++j) s(i, j) /= std::sqrt(mesh.weight[i + 1] * mesh.weight[j + 1]);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(s, Eigen::EigenvaluesOnly);
  const double mu_max = eigen.eigenvalues().maxCoeff();
  mesh.held_ends_wavenumber = std::sqrt(mu_max);
  return mesh;
}

}  // namespace cablefit
