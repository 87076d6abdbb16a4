// A fit's solve with parameters held on their bounds (see active_set.h).
#include "fit/active_set.h"

#include <algorithm>
#include <cstddef>

#include "src/error.h"

namespace cablefit {
namespace {

constexpr char kHolding[] = "holding parameters on their bounds; solving the rest\n";

// The free parameters of a built problem, j = 0 .. size() - 1, with their scaled bounds
// and which of them are held.
class ActiveSet {
 public:
  ActiveSet(FitProblem& fit, int num_threads) : fit_(fit), num_threads_(num_threads) {
    const Layout& layout = fit.layout();
    held_.assign(layout.parameters.size(), false);
    for (int i : fit.FreeIndices()) {
      values_.push_back(fit.value(i));
      bounds_.push_back({fit.ScaledBound(i, layout.parameters[i].bounds.lower),
                         fit.ScaledBound(i, layout.parameters[i].bounds.upper)});
      ids_.push_back(i);
    }
  }

  std::size_t size() const { return values_.size(); }
  double* value(std::size_t j) const { return values_[j]; }
  const ParameterBounds& bounds(std::size_t j) const { return bounds_[j]; }
  bool held(std::size_t j) const { return held_[ids_[j]]; }
  bool any_held() const { return std::find(held_.begin(), held_.end(), true) != held_.end(); }
  const std::vector<bool>& held_at_bound() const { return held_; }
  int Side(std::size_t j) const { return BoundTouchWatcher::Side(*values_[j], bounds_[j]); }

  void Hold(std::size_t j) {
    *values_[j] = Side(j) > 0 ? bounds_[j].lower : bounds_[j].upper;
    fit_.problem()->SetParameterBlockConstant(values_[j]);
    held_[ids_[j]] = true;
  }
  void Release(std::size_t j) {
    fit_.problem()->SetParameterBlockVariable(values_[j]);
    held_[ids_[j]] = false;
  }

  // The gradient with respect to all of them, the held ones made variable for the
  // evaluation; false if the model failed.
  bool Gradient(std::vector<double>* gradient) {
    ceres::Problem* problem = fit_.problem();
    for (std::size_t j = 0; j < size(); ++j)
      if (held(j)) problem->SetParameterBlockVariable(values_[j]);
    ceres::Problem::EvaluateOptions options;
    options.num_threads = num_threads_;
    for (std::size_t j = 0; j < size(); ++j) options.parameter_blocks.push_back(values_[j]);
    double ignored_cost = 0;
    const bool ok = problem->Evaluate(options, &ignored_cost, nullptr, gradient, nullptr);
    for (std::size_t j = 0; j < size(); ++j)
      if (held(j)) problem->SetParameterBlockConstant(values_[j]);
    return ok;
  }

  // The same for one parameter from inside a solve, where Problem::Evaluate may not be
  // called: from the problem's cost functions themselves. With exact Jacobians their last
  // evaluation (Ceres's, at the point just accepted) answers it without a simulation;
  // with numeric ones it takes the same central differences Ceres takes.
  double GradientInSolve(std::size_t j) {
    const int i = ids_[j];
    double g = 0;
    for (std::size_t e = 0; e < fit_.experiments().size(); ++e) {
      const std::vector<int>& ids = fit_.layout().blocks[e];
      const auto at = std::find(ids.begin(), ids.end(), i);
      if (at == ids.end()) continue;
      const std::vector<double*> blocks = fit_.Blocks(e);
      std::vector<double> r(fit_.cost(e)->num_residuals()), column(r.size());
      std::vector<double*> jacobians(ids.size(), nullptr);
      jacobians[at - ids.begin()] = column.data();
      if (!fit_.problem_cost(e)->Evaluate(blocks.data(), r.data(), jacobians.data())) return kNotGiven;
      for (std::size_t k = 0; k < r.size(); ++k) g += r[k] * column[k];
    }
    return g;
  }

 private:
  FitProblem& fit_;
  int num_threads_;
  std::vector<double*> values_;
  std::vector<ParameterBounds> bounds_;
  std::vector<int> ids_;    // the parameters' indices in the layout
  std::vector<bool> held_;  // by layout index
};

}  // namespace

std::string RoughnessStopMessage(double roughness) {
  return "a step's predicted gain fell below the cost's roughness (" + FormatNumber(roughness, 3) + ")";
}

ActiveSetSolve SolveWithActiveSet(FitProblem& fit, const ceres::Solver::Options& options,
                                  const StopRequestWatcher& stop, bool release_at_end, std::ostream* progress,
                                  std::vector<std::string>* warnings, CostRoughnessWatcher* roughness) {
  ActiveSet set(fit, options.num_threads);
  ActiveSetSolve solve;
  {  // The start: hold what sits on a bound with the gradient pushing outward.
    std::vector<double> gradient;
    bool held_any = false;
    if (set.Gradient(&gradient))
      for (std::size_t j = 0; j < set.size(); ++j)
        if (set.Side(j) * gradient[j] > 0) set.Hold(j), held_any = true;
    if (held_any && progress != nullptr) *progress << kHolding;
  }
  // Every round holds or releases at least one parameter; the limit guards against a
  // cycle of the two (never seen).
  const int max_rounds = 2 * static_cast<int>(set.size()) + 2;
  bool settled = false;
  // A round after one that a bound stopped goes on where that one was: from its trust
  // region, not the solver's first (which took Lindahl's five rejected steps, each a
  // simulation, to shrink again). A round after convergence starts afresh: its last
  // region may have shrunk to nothing over the rejected steps that ended it.
  double radius = options.initial_trust_region_radius;
  for (int round = 0; round < max_rounds; ++round) {
    std::vector<double*> watched;
    std::vector<ParameterBounds> watched_bounds;
    std::vector<std::size_t> watched_ids;
    for (std::size_t j = 0; j < set.size(); ++j)
      if (!set.held(j)) {
        watched.push_back(set.value(j));
        watched_bounds.push_back(set.bounds(j));
        watched_ids.push_back(j);
      }
    BoundTouchWatcher touch(watched, watched_bounds,
                            [&](std::size_t w) { return set.GradientInSolve(watched_ids[w]); });
    ceres::Solver::Options round_options = options;
    round_options.initial_trust_region_radius = radius;
    round_options.callbacks.push_back(&touch);
    if (roughness != nullptr) {
      roughness->Reset();
      round_options.callbacks.push_back(roughness);
    }
    ceres::Solve(round_options, fit.problem(), &solve.summary);
    solve.stopped_on_roughness = roughness != nullptr && roughness->fired() && !touch.stalled() &&
                                 solve.summary.termination_type == ceres::USER_SUCCESS;
    if (solve.stopped_on_roughness) {  // an optimum to within the noise: converged, as far as it can
      solve.summary.termination_type = ceres::CONVERGENCE;
      solve.summary.message = RoughnessStopMessage(roughness->roughness());
    }
    if (round == 0) solve.first_cost = solve.summary.initial_cost;
    solve.iterations += static_cast<int>(solve.summary.iterations.size()) - 1;
    // Stopped by a request (not by convergence that a late request merely followed).
    if (stop.Requested() && solve.summary.termination_type == ceres::USER_SUCCESS) {
      settled = true;
      break;
    }
    radius = options.initial_trust_region_radius;
    if (touch.stalled()) {
      if (!solve.summary.iterations.empty())
        radius = std::min(options.initial_trust_region_radius, solve.summary.iterations.back().trust_region_radius);
      for (std::size_t w = 0; w < watched.size(); ++w)
        if (touch.PushedOut(w)) set.Hold(watched_ids[w]);
      if (progress != nullptr) *progress << kHolding;
      continue;
    }
    // Converged: in the final pass, release held parameters the data now pull inward.
    // The gradient is taken over all free parameters, so that the identifiability check
    // (fit/uncertainty.h), which wants the same derivatives at the same point, finds them
    // cached. (A solve that ended otherwise, NO_CONVERGENCE or FAILURE, is reported as such.)
    settled = true;
    if (!release_at_end || solve.summary.termination_type != ceres::CONVERGENCE || !set.any_held()) break;
    std::vector<double> gradient;
    if (!set.Gradient(&gradient)) break;
    bool released_any = false;
    for (std::size_t j = 0; j < set.size(); ++j)
      if (set.held(j) && set.Side(j) * gradient[j] < 0) {
        set.Release(j);
        released_any = true;
      }
    if (!released_any) break;
    settled = false;
    if (progress != nullptr)
      *progress << "releasing parameters the data pull off their bounds; solving again\n";
  }
  if (!settled) {
    solve.settled = false;
    warnings->push_back("the set of parameters held on their bounds did not settle in " +
                        std::to_string(max_rounds) +
                        " rounds (the data kept pushing parameters onto their bounds and pulling them off): "
                        "the result is not an optimum");
  }
  solve.held_at_bound = set.held_at_bound();
  return solve;
}

}  // namespace cablefit
