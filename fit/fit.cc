// The fit's driver (see fit.h): checks the experiments, freezes their explicit steps, lays
// out the parameters (fit/parameter_layout.h), solves in one pass, or two where a sigma is
// estimated (fit/sigma_estimate.h), each with an active set (fit/active_set.h), then
// takes the uncertainty at the optimum (fit/uncertainty.h) and collects the results per
// parameter and per history.
#include "fit/fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>

#include "fit/active_set.h"
#include "fit/experiment_cost.h"
#include "fit/fit_problem.h"
#include "fit/parameter_layout.h"
#include "fit/sigma_estimate.h"
#include "fit/solver_callbacks.h"
#include "fit/time_shift_scan.h"
#include "fit/uncertainty.h"
#include "src/error.h"
#include "src/simulation.h"

namespace cablefit {
namespace {

// The default sphere group is the experiment's name: two experiments of one name would
// silently share their sphere's coefficients.
void CheckNamesAreDistinct(const std::vector<Experiment>& experiments) {
  for (size_t a = 0; a < experiments.size(); ++a)
    for (size_t b = a + 1; b < experiments.size(); ++b)
      if (experiments[a].name == experiments[b].name)
        throw InputError(experiments[b].path + ": experiment name '" + experiments[b].name +
                         "' is also used by " + experiments[a].path);
}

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

ceres::Solver::Options SolverOptions(const FitSettings& settings) {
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
  // active set (fit/active_set.h) handles parameters that settle on a bound.
  options.max_num_line_search_step_size_iterations = 0;
  // The bound-touch watcher reads the parameter values in its callback.
  options.update_state_every_iteration = true;
  return options;
}

// The 95% intervals are value +- interval_factor * std_error, cut at the parameter's
// bounds (a drag's interval never reaches below 0), with a warning where it was cut.
std::vector<FittedParameter> FittedParameters(const FitProblem& fit, const Uncertainty& u,
                                              std::vector<std::string>* warnings) {
  std::vector<FittedParameter> fitted;
  for (size_t i = 0; i < fit.layout().parameters.size(); ++i) {
    const Parameter& p = fit.layout().parameters[i];
    FittedParameter f;
    f.name = p.Name();
    f.coefficient = p.coefficient;
    f.group = p.group;
    f.experiments = p.experiments;
    f.unit = p.unit;
    f.free = p.free;
    f.identifiable = !p.free || (u.identifiable[i] && !u.at_bound[i]);
    f.start = p.start;
    f.value = fit.Physical(i);
    f.lower = p.bounds.lower;
    f.upper = p.bounds.upper;
    f.std_error = u.std_error[i];
    if (IsGiven(f.std_error)) {
      const double low = f.value - u.interval_factor * f.std_error;
      const double high = f.value + u.interval_factor * f.std_error;
      f.ci95_low = std::max(low, f.lower);
      f.ci95_high = IsGiven(f.upper) ? std::min(high, f.upper) : high;
      if (f.ci95_low != low || f.ci95_high != high)
        warnings->push_back(f.name + ": its 95% interval value +- " + FormatNumber(u.interval_factor) +
                            " standard errors, [" + FormatNumber(low) + ", " + FormatNumber(high) +
                            "], reaches past its bounds and is cut to [" + FormatNumber(f.ci95_low) + ", " +
                            FormatNumber(f.ci95_high) +
                            "]; so near a bound the normal approximation behind it is rough");
    }
    fitted.push_back(f);
  }
  return fitted;
}

// Per experiment at the optimum: its coefficients, the case its model was integrated as,
// and per history the residuals and the model values they were computed from.
void AddExperimentResults(FitProblem& fit, const HistorySigmas& sigmas, FitResult* result) {
  const std::vector<Experiment>& experiments = fit.experiments();
  // The goodness-of-fit test's nu_h: n_h less its share of the p free parameters.
  const int free_parameters = fit.layout().FreeCount();
  int all_samples = 0;
  for (const Experiment& e : experiments)
    for (const MeasuredHistory& h : e.histories) all_samples += static_cast<int>(h.time_s.size());
  for (size_t e = 0; e < experiments.size(); ++e) {
    const std::vector<int>& ids = fit.layout().blocks[e];
    Coefficients<double> c;
    double* fields[kNumCoefficients] = {&c.EA, &c.Cn, &c.Ct, &c.Cm, &c.CD, &c.CLm};
    for (int k = 0; k < kNumCoefficients; ++k) *fields[k] = fit.Physical(ids[k]);
    result->coefficients.push_back(c);
    ExperimentCost* cost = fit.cost(e);
    const std::vector<double*> blocks = fit.Blocks(e);
    std::vector<double> r(cost->num_residuals()), model;
    std::vector<SampleRequest> requests;
    const bool ok = cost->Evaluate(blocks.data(), r.data(), nullptr) &&
                    cost->ModelValues(blocks.data(), &requests, &model);
    double last = 0.0;
    for (const SampleRequest& q : requests) last = std::max(last, q.time_s);
    result->model_cases.push_back(ModelCase(experiments[e].spec, c, last));
    for (size_t h = 0; h < experiments[e].histories.size(); ++h) {
      const MeasuredHistory& history = experiments[e].histories[h];
      HistoryFit hf;
      hf.experiment = experiments[e].name;
      hf.label = history.label;
      hf.file = history.file;
      hf.quantity = history.quantity;
      hf.samples = static_cast<int>(history.time_s.size());
      hf.sigma = sigmas.sigma[e][h];
      hf.sigma_estimated = sigmas.estimated[e][h];
      hf.time_shift_s = fit.Physical(ids[kNumCoefficients + h]);
      const int first = cost->offset(static_cast<int>(h));
      double ss = 0;
      for (int k = 0; k < hf.samples; ++k) ss += std::pow(ok ? r[first + k] : NAN, 2);
      hf.rms_normalised_residual = std::sqrt(ss / hf.samples);
      hf.rms_residual = hf.rms_normalised_residual * hf.sigma;
      if (ok) {
        hf.model_value.assign(model.begin() + first, model.begin() + first + hf.samples);
        for (int k = 0; k < hf.samples; ++k) hf.model_time_s.push_back(requests[first + k].time_s);
        const std::vector<double> normalised(r.begin() + first, r.begin() + first + hf.samples);
        const double dof = hf.samples - static_cast<double>(free_parameters) * hf.samples / all_samples;
        hf.goodness = AssessHistory(normalised, dof, !hf.sigma_estimated);
      }
      result->histories.push_back(hf);
    }
  }
}

// The standard errors allowing for the residuals' autocorrelation: each history's sigma
// times sqrt(AutocorrelationInflation(rho_h)), the covariance formed again at the optimum
// (its warnings are the first pass's, so they are dropped). Only when some history's
// rho_h is beyond 3 standard deviations of white noise's (3 / sqrt(n_h)): a second
// covariance costs a Jacobian of every experiment (about a fifth of a bundled fit), and
// for independent noise the factors are 1 within the estimate's own spread. Leaves the
// problem built with `sigmas` again.
void AddAutocorrelatedErrors(FitProblem& fit, const std::vector<bool>& held_at_bound, int threads,
                             const HistorySigmas& sigmas, FitResult* result) {
  HistorySigmas inflated = sigmas;
  bool significant = false;
  size_t k = 0;
  for (auto& experiment_sigmas : inflated.sigma)
    for (double& sigma : experiment_sigmas) {
      const HistoryFit& h = result->histories.at(k++);
      const double rho = h.goodness.lag1_autocorrelation;
      sigma *= std::sqrt(AutocorrelationInflation(rho));
      significant = significant || (IsGiven(rho) && rho > 3.0 / std::sqrt(h.samples));
    }
  if (!significant) return;
  fit.Build(inflated.sigma);
  std::vector<std::string> repeated_warnings;
  try {
    const Uncertainty u = EstimateUncertainty(fit, held_at_bound, threads, inflated, &repeated_warnings);
    for (size_t i = 0; i < result->parameters.size(); ++i) {
      FittedParameter& p = result->parameters[i];
      if (!IsGiven(p.std_error) || !IsGiven(u.std_error[i])) continue;
      p.std_error_autocorrelated = u.std_error[i];
      p.ci95_autocorrelated_low = std::max(p.value - u.interval_factor * u.std_error[i], p.lower);
      const double high = p.value + u.interval_factor * u.std_error[i];
      p.ci95_autocorrelated_high = IsGiven(p.upper) ? std::min(high, p.upper) : high;
    }
  } catch (const NumericalError& e) {
    result->warnings.push_back(std::string("the autocorrelation-adjusted standard errors could not be formed: ") +
                               e.what());
  }
  fit.Build(sigmas.sigma);
}

}  // namespace

FitResult Fit(const std::vector<Experiment>& experiments_in, const FitSettings& settings) {
  const auto start_time = std::chrono::steady_clock::now();
  if (experiments_in.empty()) throw InputError("fit: no experiment given");
  CheckNamesAreDistinct(experiments_in);
  const std::vector<Experiment> experiments = WithFrozenSteps(experiments_in);
  Layout layout = MakeLayout(experiments, settings);
  FitResult result;
  result.warnings = layout.warnings;
  if (settings.scan_time_shifts) result.time_shift_scans = ScanTimeShifts(experiments, &layout, settings.progress);
  FitProblem fit(experiments, layout, settings);
  HistorySigmas sigmas = StartingSigmas(experiments, layout);

  ceres::Solver::Options options = SolverOptions(settings);
  ProgressPrinter printer(settings.progress);
  options.callbacks.push_back(&printer);
  StopRequestWatcher stop(settings.stop_requested);
  options.callbacks.push_back(&stop);

  const int passes = sigmas.any_estimated ? 2 : 1;
  ActiveSetSolve solve;
  bool active_set_settled = true;
  for (int pass = 0; pass < passes; ++pass) {
    const bool final_pass = pass + 1 == passes;
    fit.Build(sigmas.sigma);
    if (settings.progress != nullptr && passes > 1)
      *settings.progress << (pass == 0 ? "pass 1: sigma from 1% of each history's range\n"
                                       : "pass 2: sigma estimated from the pass-1 residuals\n");
    ceres::Solver::Options pass_options = options;
    // A pass that only prepares the sigma estimate stops at a relative cost change of
    // 1e-5 per iteration instead of 1e-8. That is the floor of what it can resolve: the
    // anchor-last's cost is not smooth below ~5e-6 of itself (steps along well-determined
    // directions are rejected at that size), where a tighter tolerance only collects
    // rejected steps and creeps. It moves the sigmas by far less than their own spread
    // (1/sqrt(2 n), 4% for n = 300), and the final values by < 0.05 standard errors
    // against 1e-6 (docs/performance.md).
    if (!final_pass) pass_options.function_tolerance = std::max(options.function_tolerance, 1e-5);
    solve = SolveWithActiveSet(fit, pass_options, stop, final_pass, settings.progress, &result.warnings);
    result.iterations += solve.iterations;
    active_set_settled = active_set_settled && solve.settled;
    if (solve.first_cost < 0 || !std::isfinite(solve.first_cost)) {
      // Not a single evaluation at the start values succeeded: nothing to report.
      std::string reasons;
      for (const std::string& error : fit.CostErrors()) reasons += "; " + error;
      throw NumericalError("fit: the model cannot be evaluated at the start values" + reasons);
    }
    // The final pass's start: its cost is in the same sigma units as the final cost.
    result.initial_cost = solve.first_cost;
    if (stop.Requested() && solve.summary.termination_type == ceres::USER_SUCCESS) {
      result.interrupted = true;
      if (!final_pass)
        result.warnings.push_back(
            "interrupted in pass 1: the sigmas to be estimated from the residuals are "
            "still 1% of each history's range");
      break;
    }
    if (!final_pass) EstimateSigmasFromResiduals(fit, &sigmas, &result.warnings);
  }
  result.final_cost = solve.summary.final_cost;
  result.termination = solve.summary.message;
  result.converged =
      solve.summary.termination_type == ceres::CONVERGENCE && !result.interrupted && active_set_settled;
  if (result.interrupted) {
    result.termination =
        "interrupted after " + std::to_string(result.iterations) + " iterations: the best parameters so far";
    result.warnings.push_back("the fit was interrupted (SIGINT) after " + std::to_string(result.iterations) +
                              " iterations: these are the best parameters so far, not an optimum, and their "
                              "standard errors and intervals are not valid");
  }
  for (const std::string& error : fit.CostErrors())
    result.warnings.push_back("a trial step failed: " + error);
  if (!result.converged && !result.interrupted)
    result.warnings.push_back("the fit did not converge (" + solve.summary.message +
                              "): the standard errors and intervals of these parameters are not valid");

  const Uncertainty u =
      EstimateUncertainty(fit, solve.held_at_bound, options.num_threads, sigmas, &result.warnings);
  result.correlation = u.correlation;
  result.correlation_index = u.correlation_index;
  result.interval_factor = u.interval_factor;
  result.interval_dof = u.interval_dof;
  result.parameters = FittedParameters(fit, u, &result.warnings);
  AddExperimentResults(fit, sigmas, &result);
  result.goodness = AssessGoodnessOfFit(result.histories, layout.FreeCount());
  result.warnings.insert(result.warnings.end(), result.goodness.warnings.begin(), result.goodness.warnings.end());
  AddAutocorrelatedErrors(fit, solve.held_at_bound, options.num_threads, sigmas, &result);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

}  // namespace cablefit
