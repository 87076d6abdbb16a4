// Reads DIR/fit.json (written by fit/fit_output.h) back into typed data: the one place
// that parses it, so that the writer and its readers (the report) cannot drift apart.
// fit.json files of earlier versions lack some fields; those are optional here (absent:
// std::nullopt, an empty string or vector, or NaN for a number), and so are the fields
// the report does not need. A number fit.json gives as null (one it could not give) is
// NaN. A field that is present but of the wrong shape is an InputError naming the file
// and the field.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fit/fit.h"
#include "src/cable_system.h"
#include "src/case_spec.h"
#include "src/quantity.h"

namespace cablefit {

struct RecordedHistory {
  std::string label;
  std::string file;                  // absolute; empty if absent
  std::optional<Quantity> quantity;  // absent if not recorded
  std::string unit;
  std::optional<int> samples;
  double sigma = kNotGiven;  // SI (the fit's estimate where it estimated it)
  std::optional<bool> sigma_estimated;
  double rms_residual = kNotGiven, rms_normalised_residual = kNotGiven;
  double time_shift_s = kNotGiven;  // fitted or fixed
  std::optional<int> bootstrap_block_length;  // absent before the bootstrap (0: none ran)
  std::optional<HistoryGoodness> goodness;  // absent before goodness-of-fit tests
};

// An input as it was when fitted: its role ("experiment", "case", "table", "data"), its
// absolute path, and its SHA-256 (none where the file could not be read at the fit).
struct RecordedInput {
  std::string role, path;
  std::optional<std::string> sha256;
};

// The numerics the model was integrated with at the optimum (the model case's).
struct RecordedNumerics {
  IntegratorKind integrator = IntegratorKind::kRk4;
  double step_s = kNotGiven;     // NaN: not fixed (an adaptive scheme)
  int elements = 1, degree = 0;  // checked to be a mesh cablefit makes
  double duration_s = kNotGiven;
  double safety = kNotGiven, rtol = kNotGiven, atol = kNotGiven;
  double smooth_strain_scale = kNotGiven;  // the smooth law's delta (NaN: another law)
};

struct RecordedExperiment {
  std::string name;                          // empty if absent
  std::string path;                          // the experiment file, absolute
  std::string case_path;                     // empty if absent
  // At the optimum, all finite but the friction of a fit.json from before it was a
  // coefficient: NaN there (the case file's holds, as the report takes it).
  Coefficients<double> coefficients;
  std::optional<RecordedNumerics> numerics;  // absent (or null) before they were recorded
  std::vector<RecordedHistory> histories;
  std::optional<std::vector<RecordedInput>> files;  // absent before digests were recorded
};

// How the 95% intervals were formed: value +- factor * std_error.
struct RecordedInterval {
  double level = kNotGiven;
  std::string distribution;  // "student_t" or "normal"
  double dof = kNotGiven;    // NaN for the normal distribution
  double factor = kNotGiven;
};

struct RecordedSolver {
  double initial_cost = kNotGiven, final_cost = kNotGiven;
  int iterations = 0;
  std::string termination;
  bool converged = false;
  std::optional<bool> interrupted;  // absent before Ctrl-C stopped fits
  double wall_time_s = kNotGiven;
};

struct FitRecord {
  std::string path;  // the fit.json read
  std::optional<int> format_version;
  std::string cablefit_version, git_commit, command_line, created_utc;  // empty if absent
  // As FitResult's; start, value and the bounds NaN where null or absent, bounds also
  // where fit.json has none.
  std::vector<FittedParameter> parameters;
  // Among the free identifiable parameters, by name; both empty if fit.json has none.
  std::vector<std::string> correlation_names;
  std::vector<std::vector<double>> correlation;
  std::optional<RecordedInterval> interval;  // absent before Student's t intervals
  // The combined goodness-of-fit test (its warnings are in `warnings`); absent before it.
  // Not read: thresholds (fixed by the version) and `passed` (no "goodness of fit: " warning).
  std::optional<GoodnessOfFit> goodness;
  std::vector<TimeShiftScan> time_shift_scans;  // empty if absent (or no shift was free)
  // The multi-start: absent (nullopt, and no minima) before it; each minimum's values in
  // the order of `parameters` (NaN for a name it lacks).
  std::optional<int> starts;
  std::vector<LocalMinimum> minima;
  // The bootstrap's replicates and failed fits; absent before it.
  std::optional<int> bootstrap_replicates, bootstrap_failed;
  RecordedSolver solver;
  std::vector<RecordedExperiment> experiments;  // at least one
  std::vector<std::string> warnings;
};

// Throws InputError naming `path` (missing or unreadable, not JSON, not a cablefit fit,
// a missing or malformed field: named with where it is, e.g. "experiment X: numerics").
FitRecord ReadFitJson(const std::string& path);

}  // namespace cablefit
