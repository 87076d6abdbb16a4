// Builds a validation report (reports/report.h) from `cablefit fit` output directories:
// where fit/ (experiments, the model sampled at data times) meets reports/ (metrics,
// figures, handbook). For every experiment of every fit it simulates twice, with the
// case file's coefficients (the handbook / paper values the fit starts from) and with
// the fitted ones, samples both on a uniform grid over each history's window, and
// compares each with the data resampled linearly onto the same grid (docs/metrics.md).
#pragma once

#include <string>
#include <vector>

#include "reports/report.h"

namespace cablefit {

struct ReportInputs {
  std::vector<std::string> fit_dirs;  // each with fit.json (and fit.h5)
  // Experiments to predict with the coefficients of the one fit (report --predict): each
  // is reported with the fit's experiments, marked as a prediction.
  std::vector<std::string> predictions;
  // Or, for several fits (validate: each experiment's [fit] predict), one list per fit_dirs
  // entry; empty: `predictions` for the one fit.
  std::vector<std::vector<std::string>> fit_predictions;
  std::string handbook_path;          // data/handbook.toml
  std::string title = "cablefit validation report";
  std::string command_line;
  std::ostream* progress = nullptr;
  std::vector<std::string> notes;  // shown at the top (e.g. fits that failed)
  double tolerance = kDefaultTolerance;  // of the verdicts (reports/verdict.h)
};

// Throws InputError (bad fit.json, experiment or handbook file, naming it), IoError,
// NumericalError (a simulation that fails).
Report BuildReport(const ReportInputs& inputs);

}  // namespace cablefit
