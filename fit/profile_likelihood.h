// Profile-likelihood intervals (issue 13). For a free parameter p_j, the 95% interval is
//   { v : 2 (C_j(v) - C_min) <= f^2 },
// C_j(v) the fit's cost (its final sigmas) minimised over the other free parameters with
// p_j held at v, and f the covariance intervals' factor (1.96; Student's t where a sigma
// was estimated, when f^2 is the F(1, dof) quantile). Where the cost is quadratic in the
// parameters this is the covariance interval; where it is not (a weakly determined drag,
// a parameter near its bound, a strongly non-linear EA) it follows the cost instead of its
// curvature at the optimum. Each end is bracketed by steps of 1, 2, 4, 8 times f standard
// errors from the optimum (the first is the end where the cost is quadratic, and is kept
// if it is within the tolerance), then found by regula falsi (Illinois) on sqrt(2 dC) - f,
// which is linear in v for a quadratic cost, to 1% of f. An end that would lie past the
// parameter's bound is the bound (said so); one not bracketed within 8 f standard errors
// is not given (the cost is too flat there to bound the parameter).
#pragma once

#include <atomic>
#include <ostream>
#include <string>
#include <vector>

#include "fit/fit.h"
#include "fit/fit_problem.h"
#include "fit/sigma_estimate.h"
#include "fit/uncertainty.h"

namespace cablefit {

struct ProfileInterval {
  double low = kNotGiven, high = kNotGiven;  // physical; kNotGiven where not found
  bool low_at_bound = false, high_at_bound = false;
  int solves = 0;       // constrained local solves it took
  std::string failure;  // why it could not be formed ("" if it was)
};

// For each parameter i with which[i] (free, with a standard error), at fit's current
// values, which are the optimum and are restored afterwards (the problem is built again
// with `sigma`). std_error: per parameter (physical). held_at_bound: the fit's active set
// at the end (fit/active_set.h), held there in every constrained solve too. stop: the
// fit's SIGINT flag (may be null): once set, the solve under way ends and the intervals
// not yet complete say "interrupted (SIGINT)". roughness: the fit's final-pass cost
// roughness (fit/cost_roughness.h) for a rough model, whose constrained solves then stop
// as its own did, where a step's predicted gain falls below it; NaN for a smooth one.
std::vector<ProfileInterval> ProfileIntervals(FitProblem& fit, const std::vector<std::vector<double>>& sigma,
                                              const std::vector<double>& std_error, double factor,
                                              const std::vector<bool>& which, const std::vector<bool>& held_at_bound,
                                              int threads, const std::atomic<bool>* stop, std::ostream* progress,
                                              double roughness = kNotGiven);

// Fills FitResult::parameters' ci95_profile (above) for the parameters asked for
// (settings.profile) or flagged by the covariance (an interval cut at a bound, a standard
// error above the value), at fit's optimum, and warns where a profile interval is not
// complete or differs from the covariance's by more than a quarter of its half-width.
// costly: the experiments' derivatives are central differences (fit/cost_roughness.h), whose
// profiles take tens of minutes: then only --profile computes them, and the flagged ones are
// named in a warning instead.
void AddProfileIntervals(FitProblem& fit, const HistorySigmas& sigmas, const Uncertainty& u,
                         const std::vector<bool>& held_at_bound, const FitSettings& settings, bool costly,
                         FitResult* result);

}  // namespace cablefit
