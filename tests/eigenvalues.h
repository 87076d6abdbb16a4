// The eigenvalues of a real square matrix (Eigen's EigenSolver, Hessenberg + real Schur),
// compiled once in the test support library: the solver's templates are the costliest
// part of the test files that need it (modes_test, sem_test), in every build tree.
#pragma once

#include <Eigen/Core>

namespace cablefit::testing {

Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& matrix);

}  // namespace cablefit::testing
