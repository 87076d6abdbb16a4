// The uncertainty of a fit's free parameters at the optimum (fit/fit.h), in three steps:
//   * identifiability, from the Jacobian J of the scaled variables: a zero column, a
//     parameter ended on its bound (no Gaussian interval there), and near-singular
//     directions of the column-normalised J (scaled singular value < 1e-6) are named in
//     warnings and left out of the covariance;
//   * the covariance of the rest from ceres::Covariance, cov(u) = (J^T J)^-1, back in
//     physical units cov(p) = S cov(u) S (S = diag(scale)), the standard errors and
//     correlations, with warnings for a standard error above its value and |rho| > 0.95;
//   * the interval factor: Student's t_{0.975, dof} when some sigma was estimated (dof:
//     those histories' dof_h, fit/sigma_estimate.h), else the normal 1.96.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fit/fit_problem.h"
#include "fit/sigma_estimate.h"

namespace cablefit {

struct Uncertainty {
  // Per parameter of the layout.
  std::vector<bool> identifiable, at_bound;
  std::vector<double> std_error;  // kNotGiven where none
  // As FitResult::correlation and correlation_index (empty where no covariance).
  Eigen::MatrixXd correlation;
  std::vector<int> correlation_index;
  double interval_factor = 0.0;
  double interval_dof = kNotGiven;
};

// At fit's current values, the parameters held on their bounds by the active set
// (held_at_bound, per parameter) made variable again. Throws NumericalError if the
// Jacobian cannot be evaluated there.
Uncertainty EstimateUncertainty(FitProblem& fit, const std::vector<bool>& held_at_bound, int num_threads,
                                const HistorySigmas& sigmas, std::vector<std::string>* warnings);

}  // namespace cablefit
