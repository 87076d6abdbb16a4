// The fit's driver (see fit.h): checks the experiments, freezes their explicit steps, lays
// out the parameters (fit/parameter_layout.h), solves locally from each start
// (fit/local_solve.h, fit/multi_start.h) and keeps the best, then takes the uncertainty at
// its optimum (fit/uncertainty.h) and collects the results per parameter and per history.
#include "fit/fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <exception>
#include <mutex>
#include <system_error>
#include <limits>
#include <thread>

#include "fit/active_set.h"
#include "fit/bootstrap.h"
#include "fit/local_solve.h"
#include "fit/multi_start.h"
#include "fit/spare_threads.h"
#include "fit/experiment_cost.h"
#include "fit/fit_problem.h"
#include "fit/parameter_layout.h"
#include "fit/profile_likelihood.h"
#include "fit/sigma_estimate.h"
#include "fit/steady_state_check.h"
#include "fit/cost_roughness.h"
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
// for EA to double before the explicit stability limit. With several starts, EA may start
// anywhere in its search box (fit/multi_start.h): the step shrinks as the explicit limit
// does, by sqrt(EA_start / EA_upper), so that every start runs.
std::vector<Experiment> WithFrozenSteps(std::vector<Experiment> experiments, const Layout& layout, int starts) {
  for (size_t k = 0; k < experiments.size(); ++k) {
    Experiment& e = experiments[k];
    NumericsSpec& numerics = e.spec.numerics;
    if (IsGiven(numerics.step_s) || numerics.integrator == IntegratorKind::kSdirk3) continue;
    // BS3 stays adaptive: its steps follow the error estimate, so its residuals are only
    // piecewise smooth in the coefficients; prefer rk4 or sdirk3 in an experiment's [numerics].
    if (numerics.integrator == IntegratorKind::kBs3) continue;
    const SimulationResult start = Simulate(e.spec);
    double factor = 1.0;
    const Parameter& ea = layout.parameters[layout.blocks[k][0]];
    if (starts > 1 && ea.free && ea.start > 0) factor = std::min(1.0, std::sqrt(ea.start / SearchBoxOf(ea).upper));
    numerics.step_s = 0.7 * factor * start.stats.min_step_s;
  }
  return experiments;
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
    for (int k = 0; k < kNumCoefficients; ++k) c[k] = fit.Physical(ids[k]);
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
    if (ok) {
      try {
        for (const std::string& w :
             SteadyStateWarnings(experiments[e], CheckSteadyState(experiments[e], c, requests, model)))
          result->warnings.push_back(w);
      } catch (const std::exception& error) {
        result->warnings.push_back(experiments[e].name + ": whether the model is periodic at steady_state_from_s "
                                   "could not be checked: " + error.what());
      }
    }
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
      hf.time_shift_s = fit.Physical(ids[cost->shift_block(static_cast<int>(h))]);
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


// The local solves of every start (fit/multi_start.h) on up to settings.threads threads,
// one start each (then each solve's own Ceres runs on one thread: its results do not
// depend on the thread count, fit/experiment_cost.h). A worker that finds no start left
// lends its thread to the solves still running (fit/spare_threads.h), so that the last
// long start does not leave a core idle. A single start keeps every thread and prints its
// iterations; several print one line per finished start instead.
std::vector<LocalSolve> SolveFromEveryStart(const std::vector<Experiment>& experiments, const Layout& layout,
                                            const FitSettings& settings, SpareThreads* spare) {
  const std::vector<Layout> layouts = StartLayouts(layout, settings.starts);
  std::vector<LocalSolve> solves(layouts.size());
  if (layouts.size() == 1) {
    solves[0] = SolveLocally(experiments, layouts[0], settings, settings.progress);
    return solves;
  }
  FitSettings one = settings;
  one.threads = 1;
  one.spare_threads = spare;
  std::atomic<size_t> next{0};
  std::mutex progress_mutex;
  std::exception_ptr failure;
  auto work = [&] {
    for (size_t k = next++; k < layouts.size(); k = next++) {
      try {
        solves[k] = SolveLocally(experiments, layouts[k], one, nullptr);
      } catch (...) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        if (!failure) failure = std::current_exception();
        continue;
      }
      if (settings.progress == nullptr) continue;
      std::lock_guard<std::mutex> lock(progress_mutex);
      const LocalSolve& s = solves[k];
      *settings.progress << "start " << k + 1 << "/" << layouts.size() << ": "
                         << (!s.failure.empty() ? "failed: " + s.failure
                                                : "cost " + FormatNumber(s.solve.summary.final_cost) + " after " +
                                                      std::to_string(s.iterations) + " iterations" +
                                                      (s.converged ? "" : " (not converged)"))
                         << '\n';
      settings.progress->flush();
    }
    spare->Give();  // no start left: the solves still running may use this thread
  };
  const int workers = std::clamp(settings.threads, 1, static_cast<int>(layouts.size()));
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) {
    try {
      threads.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // no thread to be had: the others, or this one, do the work
    }
  }
  work();
  for (std::thread& t : threads) t.join();
  // What follows runs on this thread, with the best solve's costs, which were built for
  // one thread: they borrow the others, so that its covariance, profiles and adjusted
  // errors use settings.threads as a single start's do.
  spare->Reset(std::max(1, settings.threads) - 1);
  if (failure) std::rethrow_exception(failure);
  return solves;
}

}  // namespace

std::vector<Experiment> ExperimentsAsFitted(const std::vector<Experiment>& experiments, const FitSettings& settings) {
  return WithFrozenSteps(experiments, MakeLayout(experiments, settings), settings.starts);
}

namespace {

// Fit() from here on: the starts' outcomes (every start's, in order), and `solves` either
// every start's solve (in process) or empty (the outcomes come from elsewhere; the best
// start is then solved again, to the same numbers).
// experiments: as fitted (ExperimentsAsFitted), layout: theirs.
FitResult FinishFit(const std::vector<Experiment>& experiments, const Layout& layout, const FitSettings& settings,
                    std::vector<StartOutcome> outcomes, std::vector<LocalSolve> solves,
                    std::chrono::steady_clock::time_point start_time);

}  // namespace

FitResult Fit(const std::vector<Experiment>& experiments_in, const FitSettings& settings) {
  const auto start_time = std::chrono::steady_clock::now();
  if (experiments_in.empty()) throw InputError("fit: no experiment given");
  if (settings.starts < 1) throw InputError("fit: starts = " + std::to_string(settings.starts) + ": at least 1");
  CheckNamesAreDistinct(experiments_in);
  // The layout depends on the case files' coefficients and the histories, not on the steps.
  const std::vector<Experiment> experiments = ExperimentsAsFitted(experiments_in, settings);
  const Layout layout = MakeLayout(experiments, settings);
  SpareThreads spare;  // outlives the solves, whose costs point to it
  std::vector<LocalSolve> solves = SolveFromEveryStart(experiments, layout, settings, &spare);
  std::vector<StartOutcome> outcomes;
  for (LocalSolve& solve : solves) outcomes.push_back(OutcomeOf(solve));
  return FinishFit(experiments, layout, settings, std::move(outcomes), std::move(solves), start_time);
}

StartOutcome SolveStart(const std::vector<Experiment>& experiments_in, const FitSettings& settings, int k) {
  if (k < 0 || k >= settings.starts)
    throw InputError("fit: start " + std::to_string(k + 1) + " of " + std::to_string(settings.starts));
  CheckNamesAreDistinct(experiments_in);
  const std::vector<Experiment> experiments = ExperimentsAsFitted(experiments_in, settings);
  const Layout layout = MakeLayout(experiments, settings);
  // As SolveFromEveryStart runs each of several starts: one thread, no progress lines.
  FitSettings one = settings;
  one.threads = 1;
  one.spare_threads = nullptr;
  LocalSolve solve = SolveLocally(experiments, StartLayouts(layout, settings.starts)[static_cast<size_t>(k)],
                                  settings.starts == 1 ? settings : one, settings.starts == 1 ? settings.progress : nullptr);
  return OutcomeOf(solve);
}

FitResult FitFromStarts(const std::vector<Experiment>& experiments_in, const FitSettings& settings,
                        const std::vector<StartOutcome>& outcomes) {
  const auto start_time = std::chrono::steady_clock::now();
  if (experiments_in.empty()) throw InputError("fit: no experiment given");
  if (static_cast<int>(outcomes.size()) != settings.starts)
    throw InputError("fit: " + std::to_string(outcomes.size()) + " start outcomes for " +
                     std::to_string(settings.starts) + " starts");
  CheckNamesAreDistinct(experiments_in);
  const std::vector<Experiment> experiments = ExperimentsAsFitted(experiments_in, settings);
  const Layout layout = MakeLayout(experiments, settings);
  for (size_t k = 0; k < outcomes.size(); ++k)
    if (outcomes[k].failure.empty() && outcomes[k].values.size() != layout.parameters.size())
      throw InputError("fit: start " + std::to_string(k + 1) + "'s outcome has " +
                       std::to_string(outcomes[k].values.size()) + " values for " +
                       std::to_string(layout.parameters.size()) + " parameters (another fit's?)");
  return FinishFit(experiments, layout, settings, outcomes, {}, start_time);
}

namespace {

FitResult FinishFit(const std::vector<Experiment>& experiments, const Layout& layout, const FitSettings& settings,
                    std::vector<StartOutcome> outcomes, std::vector<LocalSolve> solves,
                    std::chrono::steady_clock::time_point start_time) {
  FitResult result;
  result.warnings = layout.warnings;
  result.starts = settings.starts;

  // The best by its likelihood (ties: the lowest start).
  size_t best = 0;
  for (size_t k = 0; k < outcomes.size(); ++k) {
    if (!outcomes[k].failure.empty()) outcomes[k].negative_log_likelihood = std::numeric_limits<double>::infinity();
    if (outcomes[k].negative_log_likelihood < outcomes[best].negative_log_likelihood || !outcomes[best].failure.empty())
      best = k;
  }
  if (!outcomes[best].failure.empty()) throw NumericalError("fit: " + outcomes[0].failure);
  const std::vector<Layout> start_layouts = StartLayouts(layout, settings.starts);
  int failed = 0;
  for (size_t k = 0; k < outcomes.size(); ++k) {
    if (outcomes[k].failure.empty()) continue;
    if (failed++ > 0) continue;
    std::string at;
    for (const Parameter& p : start_layouts[k].parameters)
      if (p.free && p.coefficient != "time_shift") at += (at.empty() ? "" : ", ") + p.coefficient + " " + FormatNumber(p.start);
    result.warnings.push_back("start " + std::to_string(k + 1) + " of " + std::to_string(outcomes.size()) + " (" + at +
                              ") failed: " + outcomes[k].failure);
  }
  if (failed > 1)
    result.warnings.push_back(std::to_string(failed) + " of " + std::to_string(outcomes.size()) +
                              " starts failed (the model could not be evaluated at their start values)");
  // The threads that the best start's solve, run again here, may borrow: as in Fit(), where
  // the finished workers lend theirs (the numbers do not depend on it).
  SpareThreads spare;
  if (solves.empty()) {
    solves.resize(best + 1);
    FitSettings one = settings;
    if (settings.starts > 1) one.threads = 1, one.spare_threads = &spare, one.progress = nullptr;
    spare.Reset(std::max(1, settings.threads) - 1);
    solves[best] = SolveLocally(experiments, start_layouts[best], one, one.progress);
  }
  LocalSolve& local = solves[best];
  FitProblem& fit = *local.fit;
  const HistorySigmas& sigmas = local.sigmas;
  result.time_shift_scans = local.scans;
  result.warnings.insert(result.warnings.end(), local.warnings.begin(), local.warnings.end());
  result.iterations = local.iterations;
  result.initial_cost = local.initial_cost;
  result.interrupted = local.interrupted;
  result.final_cost = local.solve.summary.final_cost;
  result.termination = local.solve.summary.message;
  result.converged = local.converged;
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
    result.warnings.push_back("the fit did not converge (" + local.solve.summary.message +
                              "): the standard errors and intervals of these parameters are not valid");
  result.cost_roughness = local.cost_roughness;
  result.stopped_on_roughness = local.solve.stopped_on_roughness;
  // cost = 1/2 sum r^2: a change of epsilon is sqrt(2 epsilon) standard errors along one
  // parameter, which is how well a rough cost locates its optimum; below 0.01 of one (a
  // smooth cost, whose "roughness" is its curvature over the probe) that is no news.
  if (result.stopped_on_roughness && std::sqrt(2.0 * result.cost_roughness) >= 0.01) {
    result.warnings.push_back(
        "the cost is rough: a change of " + FormatNumber(kRoughnessProbe) + " in one scaled parameter moves it by up to " +
        FormatNumber(result.cost_roughness, 3) + ", and the fit stopped where a step's predicted gain fell below that: "
        "each parameter is located only to within about " + FormatNumber(std::sqrt(2.0 * result.cost_roughness), 2) +
        " standard errors (before any allowance for autocorrelation)");
  }

  const int threads = std::max(1, settings.threads);
  const Uncertainty u = EstimateUncertainty(fit, local.solve.held_at_bound, threads, sigmas, &result.warnings);
  result.correlation = u.correlation;
  result.correlation_index = u.correlation_index;
  result.interval_factor = u.interval_factor;
  result.interval_dof = u.interval_dof;
  result.parameters = FittedParameters(fit, u, &result.warnings);
  result.minima = DistinctMinima(outcomes, best, local, result.parameters, &result.warnings);
  AddProfileIntervals(fit, sigmas, u, local.solve.held_at_bound, settings, UsesCentralDifferences(experiments), &result);
  AddExperimentResults(fit, sigmas, &result);
  result.goodness = AssessGoodnessOfFit(result.histories, local.layout->FreeCount());
  result.warnings.insert(result.warnings.end(), result.goodness.warnings.begin(), result.goodness.warnings.end());
  AddAutocorrelatedErrors(fit, local.solve.held_at_bound, threads, sigmas, &result);
  if (settings.bootstrap > 0 && !result.interrupted) AddBootstrap(experiments, *local.layout, settings, &result);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

}  // namespace

}  // namespace cablefit
