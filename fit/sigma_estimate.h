// The noise sigma of each measured history in a fit (fit/fit.h): the experiment file's,
// or estimated from the residuals. An estimated sigma starts at 1% of the history's range
// (pass 1); pass 2 uses s_h^2 = RSS_h / dof_h from the pass-1 optimum, with the residual
// degrees of freedom dof_h = n_h - p n_h / n (at least 1): n_h samples less the history's
// share of the p free parameters, n samples in all.
#pragma once

#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/fit_problem.h"
#include "fit/parameter_layout.h"

namespace cablefit {

// Per experiment, per history (in the experiment's order).
struct HistorySigmas {
  std::vector<std::vector<double>> sigma;  // SI
  std::vector<std::vector<bool>> estimated;
  std::vector<std::vector<double>> dof;  // dof_h
  bool any_estimated = false;
  // The estimated histories' dof_h summed: the dof of the interval factor.
  double EstimatedDof() const;
};

// The given sigmas, and 1% of the range (at least 1e-12) for those to be estimated.
HistorySigmas StartingSigmas(const std::vector<Experiment>& experiments, const Layout& layout);

// s_h^2 = RSS_h / dof_h at the problem's current values, for the estimated histories (at
// least 1e-12). An experiment whose model fails there keeps its sigmas, with a warning.
void EstimateSigmasFromResiduals(FitProblem& fit, HistorySigmas* sigmas, std::vector<std::string>* warnings);

}  // namespace cablefit
