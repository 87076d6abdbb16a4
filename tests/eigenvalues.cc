// See tests/eigenvalues.h.
#include "tests/eigenvalues.h"

#include <Eigen/Eigenvalues>

namespace cablefit::testing {

Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& matrix) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(matrix, /*computeEigenvectors=*/false).eigenvalues();
}

}  // namespace cablefit::testing
