// Problem assembly, solution, identifiability and covariance (see fit.h).
#include "fit/fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <algorithm>
#include <deque>
#include <functional>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>

#include "fit/experiment_cost.h"
#include "fit/numeric_experiment_cost.h"
#include "fit/parameter_layout.h"
#include "fit/solver_callbacks.h"
#include "fit/student_t.h"
#include "src/error.h"
#include "src/simulation.h"

namespace cablefit {
namespace {

// With explicit schemes the default step follows omega_max, which depends on EA and on the
// state, so the residuals would be only piecewise smooth in the coefficients and
// disagree with the Jets, which hold the steps (the solver then crawls). Freeze each
// experiment's steps: 0.7 of the smallest step of a run at the start values, leaving room
// for EA to double before the explicit stability limit.
std::vector<Experiment> WithFrozenSteps(std::vector<Experiment> experiments) {
  for (Experiment& e : experiments) {
    NumericsSpec& numerics = e.spec.numerics;
    if (IsGiven(numerics.step_s) || numerics.integrator == IntegratorKind::kSdirk3) continue;
    // BS3 stays adaptive: its steps follow the error estimate, so its residuals are only
    // piecewise smooth in the coefficients; prefer rk4 or sdirk3 in an experiment's [numerics].
    if (numerics.integrator == IntegratorKind::kBs3) continue;
    const SimulationResult start = Simulate(e.spec);
    numerics.step_s = 0.7 * start.stats.min_step_s;
  }
  return experiments;
}

}  // namespace

FitResult Fit(const std::vector<Experiment>& experiments_in, const FitSettings& settings) {
  const auto start_time = std::chrono::steady_clock::now();
  if (experiments_in.empty()) throw InputError("fit: no experiment given");
  // The default sphere group is the experiment's name: two experiments of one name would
  // silently share their sphere's coefficients.
  for (size_t a = 0; a < experiments_in.size(); ++a)
    for (size_t b = a + 1; b < experiments_in.size(); ++b)
      if (experiments_in[a].name == experiments_in[b].name)
        throw InputError(experiments_in[b].path + ": experiment name '" + experiments_in[b].name +
                         "' is also used by " + experiments_in[a].path);
  const std::vector<Experiment> experiments = WithFrozenSteps(experiments_in);
  Layout layout = MakeLayout(experiments, settings);
  FitResult result;
  result.warnings = layout.warnings;
  // The solver's variables are u = p / scale (scale: the start value, or 0.01 for a start
  // of 0), so that all are of order 1 and the solver's step and parameter tolerances mean
  // the same for EA (1000 N) as for Ct (0.01).
  std::vector<double> scale;
  std::deque<double> values;  // u; stable addresses for Ceres
  for (const Parameter& p : layout.parameters) {
    scale.push_back(TypicalScale(p.coefficient, p.start));
    values.push_back(p.start / scale.back());
  }
  auto physical = [&](size_t i) { return scale[i] * values[i]; };
  auto scaled_bound = [&](size_t i, double bound) { return IsGiven(bound) ? bound / scale[i] : bound; };

  // Per-history sigma: given, or estimated (start from 1% of the data's range).
  std::vector<std::vector<double>> sigma(experiments.size());
  std::vector<std::vector<bool>> estimated(experiments.size());
  bool any_estimated = false;
  for (size_t e = 0; e < experiments.size(); ++e)
    for (const MeasuredHistory& h : experiments[e].histories) {
      const bool estimate = !IsGiven(h.sigma);
      double s = h.sigma;
      if (estimate) {
        double lo = h.value.front(), hi = h.value.front();
        for (double v : h.value) lo = std::min(lo, v), hi = std::max(hi, v);
        s = std::max(0.01 * (hi - lo), 1e-12);
      }
      sigma[e].push_back(s);
      estimated[e].push_back(estimate);
      any_estimated = any_estimated || estimate;
    }

  // Residual degrees of freedom per history, dof_h = n_h - p n_h / n (at least 1): the
  // free parameters' share of the dof, for the sigma estimate and the interval factor.
  std::vector<std::vector<double>> history_dof(experiments.size());
  {
    int free_count = 0, total = 0;
    for (const Parameter& p : layout.parameters) free_count += p.free;
    for (const Experiment& e : experiments)
      for (const MeasuredHistory& h : e.histories) total += static_cast<int>(h.time_s.size());
    for (size_t e = 0; e < experiments.size(); ++e)
      for (const MeasuredHistory& h : experiments[e].histories) {
        const double n = static_cast<double>(h.time_s.size());
        history_dof[e].push_back(std::max(1.0, n - free_count * n / total));
      }
  }

  // Threads beyond one per experiment go to splitting each Jacobian's directions in two
  // (the Jacobian is the same either way, so results do not depend on the thread count).
  const bool parallel_directions = settings.threads >= 2 * static_cast<int>(experiments.size());
  // costs: the experiments' costs; problem_costs: what the problem evaluates (the same, or
  // with numeric Jacobians their central-difference wrappers).
  auto build = [&](ceres::Problem* problem, std::vector<ExperimentCost*>* costs,
                   std::vector<ceres::CostFunction*>* problem_costs) {
    for (size_t e = 0; e < experiments.size(); ++e) {
      std::vector<double> block_scales;
      for (int b : layout.blocks[e]) block_scales.push_back(scale[b]);
      auto* cost = new ExperimentCost(experiments[e], sigma[e], block_scales, parallel_directions);
      costs->push_back(cost);  // with numeric Jacobians, owned by the wrapper (as long as the problem)
      std::vector<double*> blocks;
      for (int b : layout.blocks[e]) blocks.push_back(&values[b]);
      problem_costs->push_back(settings.numeric_jacobian ? MakeNumericExperimentCost(cost) : cost);
      problem->AddResidualBlock(problem_costs->back(), nullptr, blocks);
    }
    for (size_t i = 0; i < layout.parameters.size(); ++i) {
      const Parameter& p = layout.parameters[i];
      if (!problem->HasParameterBlock(&values[i])) continue;
      if (!p.free) {
        problem->SetParameterBlockConstant(&values[i]);
        continue;
      }
      problem->SetParameterLowerBound(&values[i], 0, scaled_bound(i, p.bounds.lower));
      if (IsGiven(p.bounds.upper)) problem->SetParameterUpperBound(&values[i], 0, scaled_bound(i, p.bounds.upper));
    }
  };

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = settings.max_iterations;
  options.num_threads = std::max(1, settings.threads);
  // Stop when a step changes the cost by less than 1e-8 of itself: near an optimum with
  // cost C that is a parameter change of sqrt(2e-8 C) ~ 1e-3 standard errors, and below it
  // the implicit scheme's Newton tolerance makes the cost noisy. A noise-free fit (C -> 0)
  // keeps going until its coefficients are exact to ~1e-8.
  options.function_tolerance = 1e-8;
  options.parameter_tolerance = 1e-10;
  options.gradient_tolerance = 1e-16;
  // With bounds Ceres by default follows each trust-region step with a projected line
  // search that evaluates the Jacobian at its trial point: a second full Jet simulation
  // per iteration. The step is still clamped onto the box (ParameterBlock::Plus), and the
  // active-set holding below handles parameters that settle on a bound.
  options.max_num_line_search_step_size_iterations = 0;
  // The bound-touch watcher reads the parameter values in its callback.
  options.update_state_every_iteration = true;
  ProgressPrinter printer(settings.progress);
  options.callbacks.push_back(&printer);
  StopRequestWatcher stop(settings.stop_requested);
  options.callbacks.push_back(&stop);

  ceres::Solver::Summary summary;
  const int passes = any_estimated ? 2 : 1;
  std::unique_ptr<ceres::Problem> problem;
  std::vector<ExperimentCost*> costs;
  std::vector<ceres::CostFunction*> problem_costs;
  std::vector<bool> held_at_bound(layout.parameters.size(), false);
  bool active_set_settled = true;
  for (int pass = 0; pass < passes; ++pass) {
    problem = std::make_unique<ceres::Problem>();
    costs.clear();
    problem_costs.clear();
    build(problem.get(), &costs, &problem_costs);
    if (settings.progress != nullptr && passes > 1)
      *settings.progress << (pass == 0 ? "pass 1: sigma from 1% of each history's range\n"
                                       : "pass 2: sigma estimated from the pass-1 residuals\n");
    std::vector<double*> free_values;
    std::vector<ParameterBounds> free_bounds;
    std::vector<int> free_ids;
    for (size_t i = 0; i < layout.parameters.size(); ++i)
      if (layout.parameters[i].free && problem->HasParameterBlock(&values[i])) {
        free_values.push_back(&values[i]);
        free_bounds.push_back({scaled_bound(i, layout.parameters[i].bounds.lower), scaled_bound(i, layout.parameters[i].bounds.upper)});
        free_ids.push_back(static_cast<int>(i));
      }
    // Solve with an active set: a parameter on its bound whose gradient points out of the
    // box is held there and the rest are solved for. The set is chosen at the start, grows
    // when a step leaves a parameter on its bound (BoundTouchWatcher), and at the end of
    // the final pass loses every held parameter whose gradient points back into the box
    // (then the rest are solved again), so that the result meets the bound-constrained
    // optimality conditions.
    std::fill(held_at_bound.begin(), held_at_bound.end(), false);
    auto bound_side = [&](size_t j) { return BoundTouchWatcher::Side(*free_values[j], free_bounds[j]); };
    auto hold = [&](size_t j) {
      *free_values[j] = bound_side(j) > 0 ? free_bounds[j].lower : free_bounds[j].upper;
      problem->SetParameterBlockConstant(free_values[j]);
      held_at_bound[free_ids[j]] = true;
    };
    // The gradient with respect to the parameters `which` (indices into free_values), the
    // held ones among them made variable for the evaluation; false if the model failed.
    auto gradient_of = [&](const std::vector<size_t>& which, std::vector<double>* gradient) {
      for (size_t j : which)
        if (held_at_bound[free_ids[j]]) problem->SetParameterBlockVariable(free_values[j]);
      ceres::Problem::EvaluateOptions gradient_options;
      gradient_options.num_threads = options.num_threads;
      for (size_t j : which) gradient_options.parameter_blocks.push_back(free_values[j]);
      double ignored_cost = 0;
      const bool ok = problem->Evaluate(gradient_options, &ignored_cost, nullptr, gradient, nullptr);
      for (size_t j : which)
        if (held_at_bound[free_ids[j]]) problem->SetParameterBlockConstant(free_values[j]);
      return ok;
    };
    // The same for one parameter from inside a solve, where Problem::Evaluate may not be
    // called: from the problem's cost functions themselves. With exact Jacobians their
    // last evaluation (Ceres's, at the point just accepted) answers it without a
    // simulation; with numeric ones it takes the same central differences Ceres takes.
    auto gradient_in_solve = [&](size_t j) {
      const int i = free_ids[j];
      double g = 0;
      for (size_t e = 0; e < experiments.size(); ++e) {
        const std::vector<int>& ids = layout.blocks[e];
        const auto at = std::find(ids.begin(), ids.end(), i);
        if (at == ids.end()) continue;
        std::vector<double*> blocks;
        for (int b : ids) blocks.push_back(&values[b]);
        std::vector<double> r(costs[e]->num_residuals()), column(r.size());
        std::vector<double*> jacobians(ids.size(), nullptr);
        jacobians[at - ids.begin()] = column.data();
        if (!problem_costs[e]->Evaluate(blocks.data(), r.data(), jacobians.data())) return kNotGiven;
        for (size_t k = 0; k < r.size(); ++k) g += r[k] * column[k];
      }
      return g;
    };
    {  // The start: hold what sits on a bound with the gradient pushing outward.
      std::vector<size_t> all;
      for (size_t j = 0; j < free_values.size(); ++j) all.push_back(j);
      std::vector<double> gradient;
      bool held_any = false;
      if (gradient_of(all, &gradient))
        for (size_t j = 0; j < free_values.size(); ++j)
          if (bound_side(j) * gradient[j] > 0) hold(j), held_any = true;
      if (held_any && settings.progress != nullptr)
        *settings.progress << "holding parameters on their bounds; solving the rest\n";
    }
    double first_cost = -1.0;
    // Every round holds or releases at least one parameter; the limit guards against a
    // cycle of the two (never seen).
    const int max_rounds = 2 * static_cast<int>(free_values.size()) + 2;
    bool settled = false;
    for (int round = 0; round < max_rounds; ++round) {
      std::vector<double*> watched;
      std::vector<ParameterBounds> watched_bounds;
      std::vector<size_t> watched_ids;
      for (size_t j = 0; j < free_values.size(); ++j)
        if (!held_at_bound[free_ids[j]]) {
          watched.push_back(free_values[j]);
          watched_bounds.push_back(free_bounds[j]);
          watched_ids.push_back(j);
        }
      BoundTouchWatcher touch(watched, watched_bounds, [&](size_t w) { return gradient_in_solve(watched_ids[w]); });
      ceres::Solver::Options pass_options = options;
      pass_options.callbacks.push_back(&touch);
      // A pass that only prepares the sigma estimate stops at a relative cost change of
      // 1e-5 per iteration instead of 1e-8. That is the floor of what it can resolve: the
      // anchor-last's cost is not smooth below ~5e-6 of itself (steps along well-determined
      // directions are rejected at that size), where a tighter tolerance only collects
      // rejected steps and creeps. It moves the sigmas by far less than their own spread
      // (1/sqrt(2 n), 4% for n = 300), and the final values by < 0.05 standard errors
      // against 1e-6 (docs/performance.md).
      if (pass + 1 < passes) pass_options.function_tolerance = std::max(options.function_tolerance, 1e-5);
      ceres::Solve(pass_options, problem.get(), &summary);
      if (round == 0) first_cost = summary.initial_cost;
      result.iterations += static_cast<int>(summary.iterations.size()) - 1;
      // Stopped by a request (not by convergence that a late request merely followed).
      const bool stopped = stop.Requested() && summary.termination_type == ceres::USER_SUCCESS;
      if (stopped) {
        settled = true;
        break;
      }
      if (touch.stalled()) {
        for (size_t w = 0; w < watched.size(); ++w)
          if (touch.PushedOut(w)) hold(watched_ids[w]);
        if (settings.progress != nullptr) *settings.progress << "holding parameters on their bounds; solving the rest\n";
        continue;
      }
      // Converged: in the final pass, release held parameters the data now pull inward.
      // The gradient is taken over all free parameters, so that the identifiability check
      // below, which wants the same derivatives at the same point, finds them cached.
      // (A solve that ended otherwise, NO_CONVERGENCE or FAILURE, is reported as such.)
      settled = true;
      const bool any_held = std::find(held_at_bound.begin(), held_at_bound.end(), true) != held_at_bound.end();
      if (pass + 1 < passes || summary.termination_type != ceres::CONVERGENCE || !any_held) break;
      std::vector<size_t> all;
      for (size_t j = 0; j < free_values.size(); ++j) all.push_back(j);
      std::vector<double> gradient;
      if (!gradient_of(all, &gradient)) break;
      bool released_any = false;
      for (size_t j = 0; j < free_values.size(); ++j)
        if (held_at_bound[free_ids[j]] && bound_side(j) * gradient[j] < 0) {
          problem->SetParameterBlockVariable(free_values[j]);
          held_at_bound[free_ids[j]] = false;
          released_any = true;
        }
      if (!released_any) break;
      settled = false;
      if (settings.progress != nullptr)
        *settings.progress << "releasing parameters the data pull off their bounds; solving again\n";
    }
    if (!settled) {
      active_set_settled = false;
      result.warnings.push_back("the set of parameters held on their bounds did not settle in " + std::to_string(max_rounds) +
                                " rounds (the data kept pushing parameters onto their bounds and pulling them off): "
                                "the result is not an optimum");
    }
    summary.initial_cost = first_cost;
    if (summary.initial_cost < 0 || !std::isfinite(summary.initial_cost)) {
      // Not a single evaluation at the start values succeeded: nothing to report.
      std::string reasons;
      for (ExperimentCost* cost : costs)
        if (!cost->last_error().empty()) reasons += "; " + cost->last_error();
      throw NumericalError("fit: the model cannot be evaluated at the start values" + reasons);
    }
    // The final pass's start: its cost is in the same sigma units as the final cost.
    result.initial_cost = summary.initial_cost;
    if (stop.Requested() && summary.termination_type == ceres::USER_SUCCESS) {
      result.interrupted = true;
      if (pass + 1 < passes)
        result.warnings.push_back("interrupted in pass 1: the sigmas to be estimated from the residuals are "
                                  "still 1% of each history's range");
      break;
    }
    if (pass + 1 < passes) {
      // s_h^2 = RSS_h / dof_h.
      for (size_t e = 0; e < experiments.size(); ++e) {
        std::vector<double*> blocks;
        for (int b : layout.blocks[e]) blocks.push_back(&values[b]);
        std::vector<double> r(costs[e]->num_residuals());
        if (!costs[e]->Evaluate(blocks.data(), r.data(), nullptr)) {
          result.warnings.push_back(experiments[e].name + ": sigma could not be estimated (the model failed at the "
                                    "pass-1 optimum: " + costs[e]->last_error() + "); it stays at 1% of each range");
          continue;
        }
        for (size_t h = 0; h < experiments[e].histories.size(); ++h) {
          if (!estimated[e][h]) continue;
          const int n = static_cast<int>(experiments[e].histories[h].time_s.size());
          double rss = 0;
          for (int k = 0; k < n; ++k) rss += std::pow(r[costs[e]->offset(h) + k] * sigma[e][h], 2);
          sigma[e][h] = std::max(std::sqrt(rss / history_dof[e][h]), 1e-12);
        }
      }
    }
  }
  result.final_cost = summary.final_cost;
  result.termination = summary.message;
  result.converged = summary.termination_type == ceres::CONVERGENCE && !result.interrupted && active_set_settled;
  if (result.interrupted) {
    result.termination = "interrupted after " + std::to_string(result.iterations) +
                         " iterations: the best parameters so far";
    result.warnings.push_back("the fit was interrupted (SIGINT) after " + std::to_string(result.iterations) +
                              " iterations: these are the best parameters so far, not an optimum");
  }
  for (ExperimentCost* cost : costs)
    if (!cost->last_error().empty()) result.warnings.push_back("a trial step failed: " + cost->last_error());
  if (!result.converged && !result.interrupted)
    result.warnings.push_back("the fit did not converge: " + summary.message);

  // ---- Identifiability: scaled Jacobian of the free parameters at the optimum.
  std::vector<int> free_index;
  for (size_t i = 0; i < layout.parameters.size(); ++i)
    if (layout.parameters[i].free && problem->HasParameterBlock(&values[i])) free_index.push_back(static_cast<int>(i));
  std::vector<bool> identifiable(layout.parameters.size(), true);
  std::vector<bool> at_bound(layout.parameters.size(), false);
  for (size_t i = 0; i < held_at_bound.size(); ++i)
    if (held_at_bound[i]) problem->SetParameterBlockVariable(&values[i]);
  {
    ceres::Problem::EvaluateOptions eval;
    for (int i : free_index) eval.parameter_blocks.push_back(&values[i]);
    double cost = 0;
    ceres::CRSMatrix crs;
    if (!problem->Evaluate(eval, &cost, nullptr, nullptr, &crs)) {
      std::string reasons;
      for (ExperimentCost* c : costs)
        if (!c->last_error().empty()) reasons += "; " + c->last_error();
      throw NumericalError("fit: the Jacobian at the optimum could not be evaluated" + reasons);
    }
    Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) jac(r, crs.cols[k]) = crs.values[k];
    // The columns are already with respect to the scaled variables.
    Eigen::VectorXd norms(free_index.size());
    for (size_t j = 0; j < free_index.size(); ++j) norms[j] = jac.col(j).norm();
    const double largest = norms.size() ? norms.maxCoeff() : 0.0;
    for (size_t j = 0; j < free_index.size(); ++j) {
      const int i = free_index[j];
      const Parameter& p = layout.parameters[i];
      if (!(norms[j] > 1e-8 * largest)) {
        identifiable[i] = false;
        result.warnings.push_back(p.Name() + " is not identifiable: it has no effect on these data "
                                  "(its Jacobian column is zero); it stays at " + FormatNumber(physical(i)));
        continue;
      }
      const double tol = 1e-9 * std::max(1.0, std::fabs(values[i]));
      const double lower = scaled_bound(i, p.bounds.lower), upper = scaled_bound(i, p.bounds.upper);
      if (std::fabs(values[i] - lower) < tol || (IsGiven(upper) && std::fabs(values[i] - upper) < tol)) {
        at_bound[i] = true;
        result.warnings.push_back(p.Name() + " ended at its bound " + FormatNumber(physical(i)) +
                                  ": the data push it beyond; no standard error is given (a Gaussian interval "
                                  "does not apply at an active bound)");
      }
    }
    // Near-singular directions among the rest.
    std::vector<int> kept;
    for (size_t j = 0; j < free_index.size(); ++j)
      if (identifiable[free_index[j]] && !at_bound[free_index[j]]) kept.push_back(static_cast<int>(j));
    if (!kept.empty()) {
      Eigen::MatrixXd jk(jac.rows(), kept.size());
      for (size_t c = 0; c < kept.size(); ++c) jk.col(c) = jac.col(kept[c]) / norms[kept[c]];
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(jk, Eigen::ComputeThinV);
      const Eigen::VectorXd s = svd.singularValues();
      for (int m = static_cast<int>(s.size()) - 1; m >= 0 && s[m] < 1e-6 * s[0]; --m) {
        std::string names;
        for (size_t c = 0; c < kept.size(); ++c)
          if (std::fabs(svd.matrixV()(c, m)) > 0.3) {
            const int i = free_index[kept[c]];
            identifiable[i] = false;
            names += (names.empty() ? "" : ", ") + layout.parameters[i].Name();
          }
        result.warnings.push_back("not identifiable together: " + names + " (a combination of them leaves the "
                                  "fit unchanged: scaled singular value " + FormatNumber(s[m] / s[0], 3) + "); they are fixed "
                                  "at their fitted values for the uncertainty");
      }
    }
  }

  // ---- Covariance over the identifiable free parameters, the others held fixed.
  std::vector<int> cov_index;
  for (int i : free_index)
    if (identifiable[i] && !at_bound[i]) cov_index.push_back(i);
  std::vector<double> std_error(layout.parameters.size(), kNotGiven);
  Eigen::MatrixXd covariance;
  if (!cov_index.empty()) {
    for (int i : free_index)
      if (!identifiable[i] || at_bound[i]) problem->SetParameterBlockConstant(&values[i]);
    ceres::Covariance::Options cov_options;
    cov_options.algorithm_type = ceres::DENSE_SVD;
    cov_options.num_threads = options.num_threads;
    ceres::Covariance cov(cov_options);
    std::vector<const double*> blocks;
    for (int i : cov_index) blocks.push_back(&values[i]);
    if (cov.Compute(blocks, problem.get())) {
      covariance.resize(cov_index.size(), cov_index.size());
      if (!cov.GetCovarianceMatrix(blocks, covariance.data())) {
        covariance.resize(0, 0);
      } else {  // back to physical units: cov(p) = S cov(u) S
        for (size_t a = 0; a < cov_index.size(); ++a)
          for (size_t b = 0; b < cov_index.size(); ++b) covariance(a, b) *= scale[cov_index[a]] * scale[cov_index[b]];
      }
    }
    if (covariance.size() == 0) {
      result.warnings.push_back("the covariance could not be computed (near-singular J^T J): no standard errors");
    } else {
      for (size_t a = 0; a < cov_index.size(); ++a)
        if (covariance(a, a) > 0 && std::isfinite(covariance(a, a))) std_error[cov_index[a]] = std::sqrt(covariance(a, a));
      result.correlation.resize(cov_index.size(), cov_index.size());
      for (size_t a = 0; a < cov_index.size(); ++a)
        for (size_t b = 0; b < cov_index.size(); ++b)
          result.correlation(a, b) = (covariance(a, a) > 0 && covariance(b, b) > 0)
                                         ? covariance(a, b) / std::sqrt(covariance(a, a) * covariance(b, b))
                                         : kNotGiven;
      result.correlation_index = cov_index;
      for (size_t a = 0; a < cov_index.size(); ++a) {
        const int i = cov_index[a];
        if (layout.parameters[i].coefficient != "time_shift" && std_error[i] > std::fabs(physical(i)))
          result.warnings.push_back(layout.parameters[i].Name() + " is weakly determined: its standard error " +
                                    FormatNumber(std_error[i], 3) + " exceeds its value " + FormatNumber(physical(i), 4) +
                                    " (the data barely see it; fix it or add data that excite it)");
      }
      for (size_t a = 0; a < cov_index.size(); ++a)
        for (size_t b = a + 1; b < cov_index.size(); ++b)
          if (std::fabs(result.correlation(a, b)) > 0.95)
            result.warnings.push_back("strongly correlated: " + layout.parameters[cov_index[a]].Name() + " and " +
                                      layout.parameters[cov_index[b]].Name() + " (correlation " +
                                      FormatNumber(result.correlation(a, b), 3) + "): the data constrain mainly a "
                                      "combination of them; treat their individual intervals with care");
    }
  }

  // ---- Interval factor: the sigmas estimated from n - p residual degrees of freedom
  // make value / standard error Student-t distributed, not normal (the estimated
  // histories' dof_h, as in their sigma estimate).
  {
    double dof = 0.0;
    for (size_t e = 0; e < experiments.size(); ++e)
      for (size_t h = 0; h < experiments[e].histories.size(); ++h)
        if (estimated[e][h]) dof += history_dof[e][h];
    result.interval_dof = any_estimated ? dof : kNotGiven;
    result.interval_factor = any_estimated ? StudentTQuantile(0.975, dof) : NormalQuantile(0.975);
  }

  // ---- Results.
  for (size_t i = 0; i < layout.parameters.size(); ++i) {
    const Parameter& p = layout.parameters[i];
    FittedParameter f;
    f.name = p.Name();
    f.coefficient = p.coefficient;
    f.group = p.group;
    f.experiments = p.experiments;
    f.unit = p.unit;
    f.free = p.free;
    f.identifiable = !p.free || (identifiable[i] && !at_bound[i]);
    f.start = p.start;
    f.value = physical(i);
    f.lower = p.bounds.lower;
    f.upper = p.bounds.upper;
    f.std_error = std_error[i];
    if (IsGiven(f.std_error)) {
      f.ci95_low = f.value - result.interval_factor * f.std_error;
      f.ci95_high = f.value + result.interval_factor * f.std_error;
    }
    result.parameters.push_back(f);
  }
  for (size_t e = 0; e < experiments.size(); ++e) {
    Coefficients<double> c;
    double* fields[kNumCoefficients] = {&c.EA, &c.Cn, &c.Ct, &c.Cm, &c.CD, &c.CLm};
    for (int k = 0; k < kNumCoefficients; ++k) *fields[k] = physical(layout.blocks[e][k]);
    result.coefficients.push_back(c);
    std::vector<double*> blocks;
    for (int b : layout.blocks[e]) blocks.push_back(&values[b]);
    std::vector<double> r(costs[e]->num_residuals()), model;
    std::vector<SampleRequest> requests;
    const bool ok = costs[e]->Evaluate(blocks.data(), r.data(), nullptr) &&
                    costs[e]->ModelValues(blocks.data(), &requests, &model);
    double last = 0.0;
    for (const SampleRequest& q : requests) last = std::max(last, q.time_s);
    result.model_cases.push_back(ModelCase(experiments[e].spec, c, last));
    for (size_t h = 0; h < experiments[e].histories.size(); ++h) {
      const MeasuredHistory& history = experiments[e].histories[h];
      HistoryFit hf;
      hf.experiment = experiments[e].name;
      hf.label = history.label;
      hf.file = history.file;
      hf.quantity = history.quantity;
      hf.samples = static_cast<int>(history.time_s.size());
      hf.sigma = sigma[e][h];
      hf.sigma_estimated = estimated[e][h];
      hf.time_shift_s = physical(layout.blocks[e][kNumCoefficients + h]);
      double ss = 0;
      for (int k = 0; k < hf.samples; ++k) ss += std::pow(ok ? r[costs[e]->offset(h) + k] : NAN, 2);
      hf.rms_normalised_residual = std::sqrt(ss / hf.samples);
      hf.rms_residual = hf.rms_normalised_residual * hf.sigma;
      if (ok) {
        const auto first = static_cast<std::ptrdiff_t>(costs[e]->offset(static_cast<int>(h)));
        hf.model_value.assign(model.begin() + first, model.begin() + first + hf.samples);
        for (int k = 0; k < hf.samples; ++k) hf.model_time_s.push_back(requests[first + k].time_s);
      }
      result.histories.push_back(hf);
    }
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

}  // namespace cablefit
