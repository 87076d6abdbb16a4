// cablefit check: the identifiability pre-check (fit/identifiability_check.h) of experiments,
// with fit's free-set rules (apps/coefficient_selection.h). Fits and writes nothing.
#include <iostream>
#include <string>
#include <vector>

#include "apps/coefficient_selection.h"
#include "apps/commands.h"
#include "fit/experiment.h"
#include "fit/fit.h"
#include "fit/identifiability_check.h"
#include "src/error.h"

namespace cablefit::app {

int RunCheck(const CheckOptions& options, const std::string&) {
  SelectFreeCoefficients(options.free, options.fix, FitSettings{}.free);  // usage errors before any file is read
  std::vector<Experiment> experiments;
  for (const std::string& path : options.experiment_paths) experiments.push_back(ReadExperimentFile(path));
  for (const Experiment& e : experiments)
    for (const MeasuredHistory& h : e.histories)
      for (const std::string& w : h.warnings) std::cerr << "cablefit: warning: " << e.name << "/" << h.label << ": " << w << '\n';
  FitSettings settings;
  settings.free = SelectFreeCoefficients(options.free, options.fix, DefaultFreeSet(experiments, FitSettings{}.free));
  settings.threads = options.threads;
  std::cout << experiments.size() << " experiment(s) read: the case and data files are valid\n";
  std::cout << FormatIdentifiabilityCheck(CheckIdentifiability(experiments, settings));
  return kExitOk;
}

}  // namespace cablefit::app
