// cablefit simulate: read a case, run it, print the summary, write HDF5 (and CSV).
#include <filesystem>
#include <iostream>
#include <string>

#include "apps/command_line.h"
#include "apps/commands.h"
#include "src/atomic_file.h"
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

CLI::App* AddSimulateCommand(CLI::App* app, SimulateOptions* options) {
  CLI::App* command = app->add_subcommand(
      "simulate", "Simulate the case file CASE and write the result (HDF5, optionally CSV)");
  command->add_option("CASE", options->case_path, "Case file (TOML, docs/case-format.md)")
      ->required();
  command->add_option("--out,-o", options->out_path,
                      "HDF5 result file (default: <CASE stem>.h5 in the current directory)");
  command->add_option("--csv", options->csv_path,
                      "Also write the per-sample scalars to this CSV file");
  command->add_flag("--quiet,-q", options->quiet,
                    "Print nothing but errors and warnings (no summary)");
  CLI::Option* nodes =
      command->add_option("--nodes", options->nodes, "Override numerics.nodes (one element of LGL nodes, ends included)")
          ->check(CLI::Range(3, 64));
  command->add_option("--elements", options->elements,
                      "Override numerics.elements (spectral elements; with --degree, or the case's degree)")
      ->check(CLI::Range(1, 320))
      ->excludes(nodes);
  command->add_option("--degree", options->degree, "Override numerics.degree (polynomial degree per element)")
      ->check(CLI::Range(2, 63))
      ->excludes(nodes);
  command->add_option("--integrator", options->integrator, "Override numerics.integrator")
      ->check(CLI::IsMember(Spellings(kIntegratorNames)));
  command->add_option("--step-s", options->step_s, "Override numerics.step_s (fixed step, s)")
      ->check(CLI::PositiveNumber);
  command->add_option("--rtol", options->rtol, "Override numerics.rtol (adaptive schemes)")
      ->check(CLI::Range(1e-14, 0.1));
  command->footer("Exit codes: 0 ok, 1 usage, 2 input (case file), 3 numerical, 4 output I/O.");
  return command;
}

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
  // CLI11 has checked the spelling (IsMember above).
  if (!options.integrator.empty())
    spec->numerics.integrator = ParseName(kIntegratorNames, options.integrator).value();
  if (options.step_s > 0) spec->numerics.step_s = options.step_s;
  if (options.rtol > 0) spec->numerics.rtol = options.rtol;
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
