// cablefit fit: read experiments, fit them jointly, write fit.json and fit.h5.
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "apps/coefficient_selection.h"
#include "apps/command_line.h"
#include "apps/commands.h"
#include "apps/interrupt.h"
#include "fit/coefficient_table.h"
#include "fit/experiment.h"
#include "fit/fit.h"
#include "fit/fit_output.h"
#include "src/atomic_file.h"
#include "src/error.h"

namespace cablefit::app {

namespace {

double ParseBound(const std::string& text, const std::string& spec) {
  if (text.empty()) return kNotGiven;
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value)) throw UsageError("--bound " + spec + ": '" + text + "' is not a number");
  return value;
}


FitSettings MakeFitSettings(const FitOptions& options) {
  FitSettings settings;
  settings.free = SelectFreeCoefficients(options.free, options.fix, settings.free);
  for (const std::string& spec : options.bounds) {
    const size_t eq = spec.find('='), colon = spec.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos)
      throw UsageError("--bound " + spec + ": expected NAME=LOWER:UPPER");
    const int k = CoefficientIndex(spec.substr(0, eq), "--bound");
    settings.bounds[k] = {ParseBound(spec.substr(eq + 1, colon - eq - 1), spec), ParseBound(spec.substr(colon + 1), spec)};
  }
  settings.max_iterations = options.max_iterations;
  settings.threads = options.threads;
  settings.starts = options.starts;
  settings.profile = options.profile;
  settings.bootstrap = options.bootstrap;
  settings.numeric_jacobian = options.numeric_jacobian;
  settings.scan_time_shifts = !options.no_time_shift_scan;
  settings.progress = options.quiet ? nullptr : &std::cout;
  settings.stop_requested = &g_stop_requested;
  return settings;
}

}  // namespace

int RunFit(const FitOptions& options, const std::string& command_line) {
  FitSettings settings = MakeFitSettings(options);  // usage errors before any file is read
  CheckOutputDirectory(options.out_dir);             // and a bad --out before any work
  std::vector<Experiment> experiments;
  for (const std::string& path : options.experiment_paths) experiments.push_back(ReadExperimentFile(path));
  // The experiments' own default free set ([fit] free), now that they are read.
  settings.free = SelectFreeCoefficients(options.free, options.fix, DefaultFreeSet(experiments, FitSettings{}.free));
  for (const Experiment& e : experiments)
    for (const MeasuredHistory& h : e.histories)
      for (const std::string& w : h.warnings) std::cerr << "cablefit: warning: " << e.name << "/" << h.label << ": " << w << '\n';
  if (!options.quiet) std::cout << "fitting " << experiments.size() << " experiment(s)\n";
  const StopOnInterrupt stop_on_interrupt;
  const FitResult result = Fit(experiments, settings);
  std::cout << FormatFitSummary(result);
  WriteFitOutputs(options.out_dir, result, experiments, command_line);
  if (!options.quiet) std::cout << "wrote " << options.out_dir << "/fit.json and " << options.out_dir << "/fit.h5\n";
  if (result.interrupted) {
    std::cerr << "cablefit: error: the fit was interrupted after " << result.iterations
              << " iterations; the best parameters so far are written, marked \"interrupted\": true\n";
    return InterruptedExitCode();
  }
  if (!result.converged) {
    std::cerr << "cablefit: error: the fit did not converge: " << result.termination
              << " (the best parameters so far are written)\n";
    return kExitNumerical;
  }
  if (options.strict && !result.goodness.Passed()) {
    std::cerr << "cablefit: error: --strict: " << result.goodness.warnings.size()
              << " goodness-of-fit check(s) failed (the warnings above; the outputs are written)\n";
    return kExitNumerical;
  }
  return kExitOk;
}

}  // namespace cablefit::app
