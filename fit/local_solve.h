// One local solve of a fit (fit/fit.h) from one set of start values: the time-shift scan
// at those coefficients (fit/time_shift_scan.h), then one pass, or two where a sigma is
// estimated from the residuals (fit/sigma_estimate.h) and the fit has other histories too
// (with one, its sigma cannot move the minimum: it is estimated after the one pass), each
// with an active set (fit/active_set.h). A multi-start fit (fit/multi_start.h) runs one per start; the
// uncertainty is taken afterwards at the best one's optimum.
#pragma once

#include <ceres/ceres.h>

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "fit/active_set.h"
#include "fit/experiment.h"
#include "fit/fit.h"
#include "fit/fit_problem.h"
#include "fit/parameter_layout.h"
#include "fit/sigma_estimate.h"

namespace cablefit {

// The solver's options for a fit (tolerances, threads, no projected line search).
ceres::Solver::Options SolverOptions(const FitSettings& settings);

struct LocalSolve {
  std::unique_ptr<Layout> layout;   // with this solve's start values (after the scan)
  std::unique_ptr<FitProblem> fit;  // at the optimum, built with `sigmas`
  HistorySigmas sigmas;             // of the final pass
  ActiveSetSolve solve;             // of the final pass (or the interrupted one)
  std::vector<TimeShiftScan> scans;
  std::vector<std::string> warnings;
  int iterations = 0;               // of every pass
  double initial_cost = 0.0;        // at the start of the final pass, in its sigma units
  // The final pass's cost roughness (fit/cost_roughness.h), measured where an experiment
  // asks for central differences; NaN otherwise.
  double cost_roughness = kNotGiven;
  bool interrupted = false;
  bool active_set_settled = true;
  bool converged = false;
  // Why not even the start values could be evaluated ("" if they could); then the other
  // fields are not meaningful.
  std::string failure;
};

// Solves from `layout`'s start values. `progress` gets the scan's and each iteration's
// lines (may be null). Never throws for a model that fails: see `failure`.
LocalSolve SolveLocally(const std::vector<Experiment>& experiments, Layout layout, const FitSettings& settings,
                        std::ostream* progress);

}  // namespace cablefit
