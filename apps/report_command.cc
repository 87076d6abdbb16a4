// cablefit report (fit directories -> validation report) and cablefit validate (fit the
// bundled experiments, then report them).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "apps/command_line.h"
#include "apps/coefficient_selection.h"
#include "apps/commands.h"
#include "apps/interrupt.h"
#include "apps/report_builder.h"
#include "fit/experiment.h"
#include "fit/fit.h"
#include "fit/fit_output.h"
#include "fit/parameter_layout.h"
#include "reports/tolerance.h"
#include "src/atomic_file.h"
#include "src/error.h"

namespace cablefit::app {
namespace {

// A cable group's name as a directory name: "cable d=1.5 mm, 1.18 g/m" -> "cable_d_1.5_mm_1.18_g_m".
std::string DirectoryName(const std::string& group) {
  std::string name;
  for (char ch : group) {
    const bool keep = std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-';
    if (keep) {
      name += ch;
    } else if (!name.empty() && name.back() != '_') {
      name += '_';
    }
  }
  while (!name.empty() && name.back() == '_') name.pop_back();
  return name.empty() ? "cable" : name;
}

}  // namespace

void RunReport(const ReportOptions& options, const std::string& command_line,
               const std::vector<std::string>& notes) {
  if (!options.predict.empty() && options.fit_dirs.size() != 1)
    throw UsageError("--predict takes one fit directory, whose coefficients predict; got " +
                     std::to_string(options.fit_dirs.size()));
  CheckOutputDirectory(options.out_dir);  // before the report's simulations
  ReportInputs inputs;
  inputs.notes = notes;
  inputs.fit_dirs = options.fit_dirs;
  inputs.predictions = options.predict;
  inputs.fit_predictions = options.fit_predictions;
  inputs.handbook_path = options.handbook;
  inputs.tolerance = ParseTolerance(options.tolerance);
  inputs.command_line = command_line;
  inputs.progress = options.quiet ? nullptr : &std::cout;
  const Report report = BuildReport(inputs);
  WriteReport(options.out_dir, report);
  if (!options.quiet) std::cout << "wrote " << options.out_dir << "/index.html, report.md and metrics.json\n";
}


int RunValidate(const ValidateOptions& options, const std::string& command_line) {
  std::vector<std::string> paths;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(options.experiments_dir, ec))
    if (entry.path().extension() == ".toml") paths.push_back(entry.path().string());
  if (ec) throw InputError(options.experiments_dir + ": cannot list experiments: " + ec.message());
  std::sort(paths.begin(), paths.end());
  // Usage errors before any file is read: the names in --free and --fix; then a bad --out.
  SelectFreeCoefficients(options.free, options.fix, FitSettings{}.free);
  CheckOutputDirectory(options.out_dir);
  std::vector<Experiment> experiments;
  for (const std::string& path : paths) {
    // A case file kept beside its experiments, a campaign file, another TOML file.
    if (const std::string what = NotAnExperimentFile(path); !what.empty()) {
      std::cerr << "cablefit: note: validate: skipping " << path << ": " << what << ", not an experiment file\n";
      continue;
    }
    Experiment e = ReadExperimentFile(path);
    if (options.only.empty() || std::find(options.only.begin(), options.only.end(), e.name) != options.only.end())
      experiments.push_back(std::move(e));
  }
  for (const std::string& name : options.only) {
    bool found = false;
    for (const Experiment& e : experiments) found = found || e.name == name;
    if (!found) throw UsageError("--only " + name + ": no such experiment in " + options.experiments_dir);
  }
  if (experiments.empty()) throw InputError(options.experiments_dir + ": no experiment files (*.toml)");
  // The experiments a fit predicts ([fit] predict of its experiments, in order, once
  // each), read now so that a bad one stops validate before its fits, not after.
  auto predictions_of = [](const std::vector<Experiment>& set) {
    std::vector<std::string> paths;
    for (const Experiment& e : set)
      for (const std::string& path : e.predictions)
        if (std::find(paths.begin(), paths.end(), path) == paths.end()) paths.push_back(path);
    return paths;
  };
  for (const std::string& path : predictions_of(experiments)) {
    try {
      ReadExperimentFile(path);
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (named by [fit] predict)");
    }
  }

  FitSettings settings;
  settings.threads = options.threads;
  settings.stop_requested = &g_stop_requested;
  const StopOnInterrupt stop_on_interrupt;
  const std::filesystem::path fits = std::filesystem::path(options.out_dir) / "fits";
  std::vector<std::string> fit_dirs, failures;
  std::vector<std::vector<std::string>> fit_predictions;  // per fit_dirs entry
  bool all_converged = true;
  // A fit that fails (a model that cannot be evaluated at its start, say) is named at the
  // top of the report; the others are still fitted and reported.
  auto fit = [&](const std::vector<Experiment>& set, const std::string& name) {
    if (g_stop_requested.load()) {  // interrupted: report what is done
      failures.push_back("The fit " + name + " was not run: validate was interrupted.");
      return;
    }
    if (!options.quiet) std::cout << "validate: fitting " << name << '\n';
    auto failed = [&](const std::exception& e) {
      std::cerr << "cablefit: error: fit " << name << " failed: " << e.what() << '\n';
      failures.push_back("The fit " + name + " failed and is not in this report: " + e.what());
      all_converged = false;
    };
    try {
      // Each fit frees its experiments' own default set ([fit] free, or the standard one),
      // as --free and --fix change it.
      FitSettings these = settings;
      these.free = SelectFreeCoefficients(options.free, options.fix, DefaultFreeSet(set, FitSettings{}.free));
      const FitResult result = Fit(set, these);
      const std::string dir = (fits / name).string();
      WriteFitOutputs(dir, result, set, command_line);
      if (!options.quiet) std::cout << FormatFitSummary(result);
      all_converged = all_converged && result.converged;
      fit_dirs.push_back(dir);
      fit_predictions.push_back(predictions_of(set));
    } catch (const NumericalError& e) {
      failed(e);
    } catch (const IoError& e) {  // e.g. an input gone since it was read
      failed(e);
    }
  };
  // Joint fits (docs/experiment-format.md, [fit] joint): each name an experiment's [fit]
  // joint gives, or, for one that gives none, its cable group (the records that share its
  // cable coefficients); every group of two or more is fitted as joint_<name>.
  std::map<std::string, std::vector<Experiment>> named, by_cable;
  for (const Experiment& e : experiments) {
    fit({e}, e.name);
    if (e.joint.empty()) {
      const std::string cable = DirectoryName(CableGroup(e));
      by_cable[cable.rfind("cable", 0) == 0 ? cable : "cable_" + cable].push_back(e);
    } else {
      for (const std::string& name : e.joint) named[name].push_back(e);
    }
  }
  for (const auto& [group, set] : named)
    if (set.size() > 1) fit(set, "joint_" + group);
  for (const auto& [group, set] : by_cable)  // its own directory, whatever the [fit] joint names
    if (set.size() > 1) fit(set, "joint_" + group + (named.count(group) ? "_by_cable" : ""));

  if (fit_dirs.empty()) throw NumericalError("validate: every fit failed; no report written");
  ReportOptions report;
  report.fit_dirs = fit_dirs;
  report.fit_predictions = fit_predictions;
  report.out_dir = options.out_dir;
  report.handbook = options.handbook;
  report.tolerance = options.tolerance;
  report.quiet = options.quiet;
  RunReport(report, command_line, failures);
  if (g_stop_requested.load()) {
    std::cerr << "cablefit: error: validate was interrupted (the report covers the fits done)\n";
    return InterruptedExitCode();
  }
  if (!all_converged) {
    std::cerr << "cablefit: error: some fits did not converge (see the report)\n";
    return kExitNumerical;
  }
  return kExitOk;
}

}  // namespace cablefit::app
