// cablefit simulate: read a case, run it, print the summary, write HDF5 (and CSV).
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "apps/command_line.h"
#include "apps/commands.h"
#include "fit/fit_json.h"
#include "fit/fitted_coefficients.h"
#include "src/atomic_file.h"
#include "src/case_checks.h"
#include "src/case_file.h"
#include "src/enum_names.h"
#include "src/error.h"
#include "src/result_writer.h"
#include "src/simulation.h"
#include "src/summary.h"

namespace cablefit::app {

namespace {

std::string DefaultOutputPath(const std::string& case_path) {
  return std::filesystem::path(case_path).stem().string() + ".h5";
}

}  // namespace

namespace {

void ApplyNumericsOverrides(const SimulateOptions& options, CaseSpec* spec) {
  NumericsSpec& numerics = spec->numerics;
  if (options.nodes > 0) {
    numerics.nodes = options.nodes;
    numerics.elements = 1;
    numerics.degree = 0;
  }
  if (options.elements > 0 || options.degree > 0) {
    const int degree = options.degree > 0 ? options.degree : numerics.Degree();
    if (options.elements > 0) numerics.elements = options.elements;
    numerics.degree = degree;
    numerics.nodes = numerics.elements * numerics.degree + 1;
  }
  // The parser has checked the spelling (CLI::IsMember, apps/cablefit_main.cc).
  if (!options.integrator.empty())
    spec->numerics.integrator = ParseName(kIntegratorNames, options.integrator).value();
  if (options.step_s > 0) spec->numerics.step_s = options.step_s;
  if (options.rtol > 0) spec->numerics.rtol = options.rtol;
  // The case file's limits (src/case_checks.h) on the changed numerics, named by the option
  // that changed them.
  const std::optional<SpecProblem> problem = FindNumericsProblem(*spec);
  if (!problem) return;
  for (const std::string& key : problem->keys) {
    std::string given;  // the option that set this key, with its value
    if (key == "numerics.step_s" && options.step_s > 0) given = "--step-s " + problem->value;  // step_s is the problem's first key
    if (key == "numerics.nodes" && options.nodes > 0) given = "--nodes " + std::to_string(options.nodes);
    if (key == "numerics.elements" && options.elements > 0) given = "--elements " + std::to_string(options.elements);
    if (key == "numerics.degree" && options.degree > 0) given = "--degree " + std::to_string(options.degree);
    if (!given.empty())
      throw UsageError(given + ": " + problem->message + " (the case file is " + options.case_path + ")");
  }
  throw InputError(options.case_path + ": " + Describe(*problem));
}

}  // namespace

void RunSimulate(const SimulateOptions& options, const std::string& command_line) {
  const std::string out_path =
      options.out_path.empty() ? DefaultOutputPath(options.case_path) : options.out_path;
  if (!options.csv_path.empty() && std::filesystem::path(options.csv_path).lexically_normal() ==
                                       std::filesystem::path(out_path).lexically_normal()) {
    throw UsageError("--out and --csv name the same file '" + out_path + "'");
  }
  // Fail before a long run if an output cannot be written.
  CheckOutputPath(out_path);
  if (!options.csv_path.empty()) CheckOutputPath(options.csv_path);

  CaseSpec spec = ReadCaseFile(options.case_path);
  ApplyNumericsOverrides(options, &spec);
  std::vector<std::string> coefficient_lines;
  if (!options.coefficients_path.empty()) {
    std::string fit_json = options.coefficients_path;
    if (std::filesystem::is_directory(fit_json)) fit_json = (std::filesystem::path(fit_json) / "fit.json").string();
    coefficient_lines = ApplyFittedCoefficients(ReadFitJson(fit_json), {options.cable_group, options.sphere_group}, &spec);
  }
  const SimulationResult result = [&] {
    try {
      return Simulate(spec);
    } catch (const NumericalError& e) {  // say which case diverged
      throw NumericalError(options.case_path + ": " + e.what());
    }
  }();

  if (options.quiet) {
    for (const std::string& w : result.warnings) std::cerr << "cablefit: warning: " << w << '\n';
  } else {
    if (!coefficient_lines.empty()) {
      std::cout << "coefficients from " << options.coefficients_path << ":\n";
      for (const std::string& line : coefficient_lines) std::cout << "  " << line << '\n';
    }
    std::cout << FormatSummary(result);
  }
  WriteResultHdf5(result, out_path, command_line);
  if (!options.quiet) std::cout << "wrote " << out_path << '\n';
  if (!options.csv_path.empty()) {
    WriteResultCsv(result, options.csv_path, command_line);
    if (!options.quiet) std::cout << "wrote " << options.csv_path << '\n';
  }
}

}  // namespace cablefit::app
