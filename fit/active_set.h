// One pass of a fit's solve with an active set (fit/fit.h): a free parameter on its bound
// whose cost gradient points out of the box (Side * gradient > 0, fit/solver_callbacks.h)
// is held there and the rest are solved for. The set is chosen at the start, grows when a
// step leaves a parameter on its bound (BoundTouchWatcher), and at the end of the final
// pass loses every held parameter whose gradient points back into the box (then the rest
// are solved again), so that the result meets the bound-constrained optimality conditions.
#pragma once

#include <ceres/ceres.h>

#include <ostream>
#include <string>
#include <vector>

#include "fit/fit_problem.h"
#include "fit/solver_callbacks.h"

namespace cablefit {

struct ActiveSetSolve {
  ceres::Solver::Summary summary;  // of the last solve
  double first_cost = -1.0;        // the cost at the start of the first solve
  int iterations = 0;              // of all its solves
  // False if holds and releases did not settle within 2 n + 2 rounds (n free parameters).
  bool settled = true;
  std::vector<bool> held_at_bound;  // per parameter of the layout, at the end
  bool stopped_on_roughness = false;  // the last solve ended by the roughness watcher
};

// The termination message of a solve that stopped where a step's predicted gain fell
// below the cost's roughness (fit/cost_roughness.h), in the cost's units.
std::string RoughnessStopMessage(double roughness);

// Solves fit's problem (built) from its current values with options (plus the watcher).
// release_at_end: the final pass, which releases parameters the data pull inward.
// Progress lines go to progress (if not null); a set that did not settle adds a warning.
// roughness (may be null): a watcher of a rough cost; a solve it ends counts as converged.
ActiveSetSolve SolveWithActiveSet(FitProblem& fit, const ceres::Solver::Options& options,
                                  const StopRequestWatcher& stop, bool release_at_end, std::ostream* progress,
                                  std::vector<std::string>* warnings, CostRoughnessWatcher* roughness = nullptr);

}  // namespace cablefit
