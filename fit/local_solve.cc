// One local solve of a fit (see local_solve.h).
#include "fit/local_solve.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <glog/logging.h>  // FLAGS_minloglevel: Ceres logs through glog

#include "fit/cost_roughness.h"
#include "fit/solver_callbacks.h"
#include "fit/time_shift_scan.h"
#include "src/error.h"

namespace cablefit {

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
  // A solve's end is the fit's to report: its message goes to fit.json and, for a start
  // that failed or did not converge, to the warnings. Ceres also logs a failed evaluation
  // at glog's ERROR level, whatever logging_type says ("E... Terminating: Residual and
  // Jacobian evaluation failed.", after "WARNING: Logging before InitGoogleLogging()"):
  // only FATAL reaches stderr. Set once, before this thread's first solve; every thread
  // that solves passes through here first.
  static const bool glog_quiet = [] {
    FLAGS_minloglevel = google::GLOG_FATAL;
    return true;
  }();
  (void)glog_quiet;
  options.logging_type = ceres::SILENT;
  return options;
}

namespace {

// The one-history fit's sigma estimated from its residuals where the solve ended, set in
// the problem (its caches kept), and the costs (x sigma_before^2 / sigma_after^2) and the
// roughness in its units, as a second pass would have stated them.
void RestateInEstimatedSigma(LocalSolve& local) {
  std::size_t e = 0;
  while (local.sigmas.sigma[e].empty()) ++e;
  const double before = local.sigmas.sigma[e][0];
  EstimateSigmasFromResiduals(*local.fit, &local.sigmas, &local.warnings);
  const double factor = std::pow(before / local.sigmas.sigma[e][0], 2);
  local.fit->SetSigmas(local.sigmas.sigma);
  local.initial_cost *= factor;
  local.solve.first_cost *= factor;
  local.solve.summary.initial_cost *= factor;
  local.solve.summary.final_cost *= factor;
  if (IsGiven(local.cost_roughness)) local.cost_roughness *= factor;
  if (local.solve.stopped_on_roughness) local.solve.summary.message = RoughnessStopMessage(local.cost_roughness);
}

}  // namespace

LocalSolve SolveLocally(const std::vector<Experiment>& experiments, Layout layout_in, const FitSettings& settings,
                        std::ostream* progress) {
  LocalSolve local;
  local.layout = std::make_unique<Layout>(std::move(layout_in));
  Layout& layout = *local.layout;
  local.sigmas = StartingSigmas(experiments, layout);
  if (settings.scan_time_shifts) local.scans = ScanTimeShifts(experiments, local.sigmas, &layout, progress);
  local.fit = std::make_unique<FitProblem>(experiments, layout, settings);
  FitProblem& fit = *local.fit;

  ceres::Solver::Options options = SolverOptions(settings);
  ProgressPrinter printer(progress);
  options.callbacks.push_back(&printer);
  StopRequestWatcher stop(settings.stop_requested);
  options.callbacks.push_back(&stop);

  const bool rough = UsesCentralDifferences(experiments);
  // One history in the whole fit, its sigma estimated: that sigma scales the whole cost, so
  // a second pass would find the first one's minimum again, for dozens of simulations (on
  // Lindahl's rough cost, its trust region shrank over eight rejected steps). The one pass
  // is then the final one, and its sigma and costs are restated after it.
  std::size_t histories = 0;
  for (const Experiment& e : experiments) histories += e.histories.size();
  const bool rescale_after = local.sigmas.any_estimated && histories == 1;
  const int passes = local.sigmas.any_estimated && !rescale_after ? 2 : 1;
  for (int pass = 0; pass < passes; ++pass) {
    const bool final_pass = pass + 1 == passes;
    fit.Build(local.sigmas.sigma);
    if (progress != nullptr && passes > 1)
      *progress << (pass == 0 ? "pass 1: sigma from 1% of each history's range\n"
                              : "pass 2: sigma estimated from the pass-1 residuals\n");
    // A model the experiments call rough: its cost's roughness in this pass's units.
    std::unique_ptr<CostRoughnessWatcher> roughness;
    if (rough) {
      roughness = std::make_unique<CostRoughnessWatcher>(MeasureCostRoughness(fit, options.num_threads));
      if (progress != nullptr)
        *progress << "cost roughness " << FormatNumber(roughness->roughness(), 3) << " (the largest change of "
                  << "the cost under a change of " << FormatNumber(kRoughnessProbe) << " in one scaled parameter)\n";
      if (final_pass) local.cost_roughness = roughness->roughness();
    }
    ceres::Solver::Options pass_options = options;
    // A pass that only prepares the sigma estimate stops at a relative cost change of
    // 1e-5 per iteration instead of 1e-8. That is the floor of what it can resolve: the
    // anchor-last's cost is not smooth below ~5e-6 of itself (steps along well-determined
    // directions are rejected at that size), where a tighter tolerance only collects
    // rejected steps and creeps. It moves the sigmas by far less than their own spread
    // (1/sqrt(2 n), 4% for n = 300), and the final values by < 0.05 standard errors
    // against 1e-6 (docs/performance.md).
    if (!final_pass) pass_options.function_tolerance = std::max(options.function_tolerance, 1e-5);
    local.solve = SolveWithActiveSet(fit, pass_options, stop, final_pass, progress, &local.warnings, roughness.get());
    local.iterations += local.solve.iterations;
    local.active_set_settled = local.active_set_settled && local.solve.settled;
    if (local.solve.first_cost < 0 || !std::isfinite(local.solve.first_cost)) {
      // Not a single evaluation at the start values succeeded: nothing to report.
      local.failure = "the model cannot be evaluated at the start values";
      for (const std::string& error : fit.CostErrors()) local.failure += "; " + error;
      return local;
    }
    // The final pass's start: its cost is in the same sigma units as the final cost.
    local.initial_cost = local.solve.first_cost;
    if (stop.Requested() && local.solve.summary.termination_type == ceres::USER_SUCCESS) {
      local.interrupted = true;
      if (!final_pass)
        local.warnings.push_back(
            "interrupted in pass 1: the sigmas to be estimated from the residuals are "
            "still 1% of each history's range");
      break;
    }
    if (!final_pass) EstimateSigmasFromResiduals(fit, &local.sigmas, &local.warnings);
  }
  if (rescale_after) {
    RestateInEstimatedSigma(local);
    if (local.interrupted) {
      local.warnings.push_back("interrupted: the sigma to be estimated is from the residuals where the fit stopped");
    } else if (rough) {
      // The roughness the solve stopped on was measured at the start; a second pass would
      // have measured it at the optimum, where the cost may be smoother. Measured there,
      // and where it is less than half, the solve goes on with it.
      const double at_optimum = MeasureCostRoughness(fit, options.num_threads);
      if (std::isfinite(at_optimum)) {
        const bool go_on = local.solve.stopped_on_roughness && at_optimum < 0.5 * local.cost_roughness;
        if (progress != nullptr)
          *progress << "cost roughness at the optimum " << FormatNumber(at_optimum, 3)
                    << (go_on ? ", under half the start's: solving on\n" : "\n");
        local.cost_roughness = at_optimum;
        if (go_on) {
          CostRoughnessWatcher watcher(at_optimum);
          ActiveSetSolve more = SolveWithActiveSet(fit, options, stop, true, progress, &local.warnings, &watcher);
          more.first_cost = local.solve.first_cost;
          local.iterations += more.iterations;
          local.active_set_settled = local.active_set_settled && more.settled;
          local.solve = std::move(more);
        } else if (local.solve.stopped_on_roughness) {
          local.solve.summary.message = RoughnessStopMessage(at_optimum);
        }
      }
    }
  }
  local.converged = local.solve.summary.termination_type == ceres::CONVERGENCE && !local.interrupted &&
                    local.active_set_settled;
  return local;
}

}  // namespace cablefit
