// Identifiability, covariance and intervals of a fit's parameters (see uncertainty.h).
#include "fit/uncertainty.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "fit/student_t.h"
#include "src/error.h"

namespace cablefit {
namespace {

// Marks u->identifiable and u->at_bound of the free parameters free_index from the
// Jacobian at the optimum (its columns are already with respect to the scaled variables).
void CheckIdentifiability(FitProblem& fit, const std::vector<int>& free_index, Uncertainty* u,
                          std::vector<std::string>* warnings) {
  const Layout& layout = fit.layout();
  ceres::Problem::EvaluateOptions eval;
  for (int i : free_index) eval.parameter_blocks.push_back(fit.value(i));
  double cost = 0;
  ceres::CRSMatrix crs;
  if (!fit.problem()->Evaluate(eval, &cost, nullptr, nullptr, &crs)) {
    std::string reasons;
    for (const std::string& error : fit.CostErrors()) reasons += "; " + error;
    throw NumericalError("fit: the Jacobian at the optimum could not be evaluated" + reasons);
  }
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) jac(r, crs.cols[k]) = crs.values[k];
  Eigen::VectorXd norms(free_index.size());
  for (size_t j = 0; j < free_index.size(); ++j) norms[j] = jac.col(j).norm();
  const double largest = norms.size() ? norms.maxCoeff() : 0.0;
  for (size_t j = 0; j < free_index.size(); ++j) {
    const int i = free_index[j];
    const Parameter& p = layout.parameters[i];
    if (!(norms[j] > 1e-8 * largest)) {
      u->identifiable[i] = false;
      warnings->push_back(p.Name() +
                          " is not identifiable: it has no effect on these data "
                          "(its Jacobian column is zero); it stays at " +
                          FormatNumber(fit.Physical(i)));
      continue;
    }
    const double value = *fit.value(i);
    const double tol = 1e-9 * std::max(1.0, std::fabs(value));
    const double lower = fit.ScaledBound(i, p.bounds.lower), upper = fit.ScaledBound(i, p.bounds.upper);
    if (std::fabs(value - lower) < tol || (IsGiven(upper) && std::fabs(value - upper) < tol)) {
      u->at_bound[i] = true;
      warnings->push_back(p.Name() + " ended at its bound " + FormatNumber(fit.Physical(i)) +
                          ": the data push it beyond; no standard error is given (a Gaussian interval "
                          "does not apply at an active bound)");
    }
  }
  // Near-singular directions among the rest.
  std::vector<int> kept;
  for (size_t j = 0; j < free_index.size(); ++j)
    if (u->identifiable[free_index[j]] && !u->at_bound[free_index[j]]) kept.push_back(static_cast<int>(j));
  if (kept.empty()) return;
  Eigen::MatrixXd jk(jac.rows(), kept.size());
  for (size_t c = 0; c < kept.size(); ++c) jk.col(c) = jac.col(kept[c]) / norms[kept[c]];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(jk, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  for (int m = static_cast<int>(s.size()) - 1; m >= 0 && s[m] < 1e-6 * s[0]; --m) {
    std::string names;
    for (size_t c = 0; c < kept.size(); ++c)
      if (std::fabs(svd.matrixV()(c, m)) > 0.3) {
        const int i = free_index[kept[c]];
        u->identifiable[i] = false;
        names += (names.empty() ? "" : ", ") + layout.parameters[i].Name();
      }
    warnings->push_back("not identifiable together: " + names +
                        " (a combination of them leaves the "
                        "fit unchanged: scaled singular value " +
                        FormatNumber(s[m] / s[0], 3) +
                        "); they are fixed "
                        "at their fitted values for the uncertainty");
  }
}

// The covariance of the identifiable free parameters not on a bound (the others held
// fixed): u->std_error, u->correlation and u->correlation_index.
void ComputeCovariance(FitProblem& fit, const std::vector<int>& free_index, int num_threads, Uncertainty* u,
                       std::vector<std::string>* warnings) {
  const Layout& layout = fit.layout();
  std::vector<int> cov_index;
  for (int i : free_index)
    if (u->identifiable[i] && !u->at_bound[i]) cov_index.push_back(i);
  if (cov_index.empty()) return;
  for (int i : free_index)
    if (!u->identifiable[i] || u->at_bound[i]) fit.problem()->SetParameterBlockConstant(fit.value(i));
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  cov_options.num_threads = num_threads;
  ceres::Covariance cov(cov_options);
  std::vector<const double*> blocks;
  for (int i : cov_index) blocks.push_back(fit.value(i));
  Eigen::MatrixXd covariance;
  if (cov.Compute(blocks, fit.problem())) {
    covariance.resize(cov_index.size(), cov_index.size());
    if (!cov.GetCovarianceMatrix(blocks, covariance.data())) {
      covariance.resize(0, 0);
    } else {  // back to physical units: cov(p) = S cov(u) S
      for (size_t a = 0; a < cov_index.size(); ++a)
        for (size_t b = 0; b < cov_index.size(); ++b)
          covariance(a, b) *= fit.scale(cov_index[a]) * fit.scale(cov_index[b]);
    }
  }
  if (covariance.size() == 0) {
    warnings->push_back("the covariance could not be computed (near-singular J^T J): no standard errors");
    return;
  }
  for (size_t a = 0; a < cov_index.size(); ++a)
    if (covariance(a, a) > 0 && std::isfinite(covariance(a, a)))
      u->std_error[cov_index[a]] = std::sqrt(covariance(a, a));
  u->correlation.resize(cov_index.size(), cov_index.size());
  for (size_t a = 0; a < cov_index.size(); ++a)
    for (size_t b = 0; b < cov_index.size(); ++b)
      u->correlation(a, b) = (covariance(a, a) > 0 && covariance(b, b) > 0)
                                 ? covariance(a, b) / std::sqrt(covariance(a, a) * covariance(b, b))
                                 : kNotGiven;
  u->correlation_index = cov_index;
  for (size_t a = 0; a < cov_index.size(); ++a) {
    const int i = cov_index[a];
    if (layout.parameters[i].coefficient != "time_shift" && u->std_error[i] > std::fabs(fit.Physical(i)))
      warnings->push_back(layout.parameters[i].Name() + " is weakly determined: its standard error " +
                          FormatNumber(u->std_error[i], 3) + " exceeds its value " +
                          FormatNumber(fit.Physical(i), 4) +
                          " (the data barely see it; fix it or add data that excite it)");
  }
  for (size_t a = 0; a < cov_index.size(); ++a)
    for (size_t b = a + 1; b < cov_index.size(); ++b)
      if (std::fabs(u->correlation(a, b)) > 0.95)
        warnings->push_back("strongly correlated: " + layout.parameters[cov_index[a]].Name() + " and " +
                            layout.parameters[cov_index[b]].Name() + " (correlation " +
                            FormatNumber(u->correlation(a, b), 3) +
                            "): the data constrain mainly a "
                            "combination of them; treat their individual intervals with care");
}

}  // namespace

Uncertainty EstimateUncertainty(FitProblem& fit, const std::vector<bool>& held_at_bound, int num_threads,
                                const HistorySigmas& sigmas, std::vector<std::string>* warnings) {
  const std::vector<int> free_index = fit.FreeIndices();
  const std::size_t n = fit.layout().parameters.size();
  Uncertainty u;
  u.identifiable.assign(n, true);
  u.at_bound.assign(n, false);
  u.std_error.assign(n, kNotGiven);
  for (size_t i = 0; i < held_at_bound.size(); ++i)
    if (held_at_bound[i]) fit.problem()->SetParameterBlockVariable(fit.value(i));
  CheckIdentifiability(fit, free_index, &u, warnings);
  ComputeCovariance(fit, free_index, num_threads, &u, warnings);
  // The sigmas estimated from n - p residual degrees of freedom make value / standard
  // error Student-t distributed, not normal.
  const double dof = sigmas.EstimatedDof();
  u.interval_dof = sigmas.any_estimated ? dof : kNotGiven;
  u.interval_factor = sigmas.any_estimated ? StudentTQuantile(0.975, dof) : NormalQuantile(0.975);
  return u;
}

}  // namespace cablefit
