// The `cablefit` command line, a thin layer over the libraries:
//   cablefit simulate CASE [--out RESULT.h5] [--csv RESULT.csv] [--quiet]
//   cablefit --version
// Each subcommand has an options struct, a function that adds it to the parser and a
// function that runs it (and throws); RunReportingErrors turns exceptions into one
// "cablefit: error: ..." line on stderr and the exit codes of src/error.h:
//   kExitUsage (bad arguments, CLI11's messages), kExitInput (InputError),
//   kExitNumerical (NumericalError), kExitIo (IoError and other system errors).
// Later subcommands (fit, report, validate) follow the same pattern.
#include <CLI/CLI.hpp>
#include <cmath>
#include <exception>
#include <filesystem>
#include <map>
#include <iostream>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include "fit/experiment.h"
#include "fit/experiment_cost.h"
#include "fit/fit.h"
#include "fit/fit_output.h"
#include "src/atomic_file.h"
#include "src/case_file.h"
#include "src/error.h"
#include "src/result_writer.h"
#include "src/simulation.h"
#include "src/summary.h"
#include "src/version.h"

namespace cablefit {
namespace {

// Arguments that parse but do not make sense together.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string VersionString() {
  return std::string("cablefit ") + kVersion + " (commit " + kGitCommit + ")";
}

// argv as one line that a POSIX shell would split back into the same words.
std::string JoinCommandLine(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i > 0) line += ' ';
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789-_./=:,+@%") == std::string::npos;
    if (plain) {
      line += arg;
    } else {
      line += '\'';
      for (char c : arg) line += (c == '\'') ? std::string("'\\''") : std::string(1, c);
      line += '\'';
    }
  }
  return line;
}

// Runs f; maps its exceptions to an exit code and one message on stderr.
template <typename F>
int RunReportingErrors(F&& f) {
  const auto report = [](const char* kind, const std::exception& e) {
    std::cerr << "cablefit: " << kind << e.what() << '\n';
  };
  try {
    f();
    return kExitOk;
  } catch (const UsageError& e) {
    report("error: ", e);
    return kExitUsage;
  } catch (const InputError& e) {
    report("error: ", e);
    return kExitInput;
  } catch (const NumericalError& e) {
    report("error: ", e);
    return kExitNumerical;
  } catch (const IoError& e) {
    report("error: ", e);
    return kExitIo;
  } catch (const std::system_error& e) {  // std::filesystem, iostreams
    report("error: ", e);
    return kExitIo;
  } catch (const std::bad_alloc& e) {
    report("error: out of memory: ", e);
    return kExitInternal;
  } catch (const std::exception& e) {
    report("internal error: ", e);
    return kExitInternal;
  } catch (...) {
    std::cerr << "cablefit: internal error: unknown exception\n";
    return kExitInternal;
  }
}

// ---------------------------------------------------------------------------------------
// cablefit simulate

struct SimulateOptions {
  std::string case_path;
  std::string out_path;  // empty: <case stem>.h5 in the current directory
  std::string csv_path;  // empty: no CSV
  bool quiet = false;
  // Numerics overrides for convergence studies (0 / empty: the case file's value).
  int nodes = 0;
  std::string integrator;
  double step_s = 0.0;
  double rtol = 0.0;
};

std::string DefaultOutputPath(const std::string& case_path) {
  return std::filesystem::path(case_path).stem().string() + ".h5";
}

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
  command->add_option("--nodes", options->nodes, "Override numerics.nodes (LGL nodes, ends included)")
      ->check(CLI::Range(3, 64));
  command->add_option("--integrator", options->integrator, "Override numerics.integrator")
      ->check(CLI::IsMember({"rk4", "bs3", "abm4", "sdirk3"}));
  command->add_option("--step-s", options->step_s, "Override numerics.step_s (fixed step, s)")
      ->check(CLI::PositiveNumber);
  command->add_option("--rtol", options->rtol, "Override numerics.rtol (adaptive schemes)")
      ->check(CLI::Range(1e-14, 0.1));
  command->footer("Exit codes: 0 ok, 1 usage, 2 input (case file), 3 numerical, 4 output I/O.");
  return command;
}

void ApplyNumericsOverrides(const SimulateOptions& options, CaseSpec* spec) {
  if (options.nodes > 0) spec->numerics.nodes = options.nodes;
  if (!options.integrator.empty()) {
    const std::map<std::string, IntegratorKind> kinds = {{"rk4", IntegratorKind::kRk4},
                                                         {"bs3", IntegratorKind::kBs3},
                                                         {"abm4", IntegratorKind::kAbm4},
                                                         {"sdirk3", IntegratorKind::kSdirk3}};
    spec->numerics.integrator = kinds.at(options.integrator);
  }
  if (options.step_s > 0) spec->numerics.step_s = options.step_s;
  if (options.rtol > 0) spec->numerics.rtol = options.rtol;
}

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
  const SimulationResult result = Simulate(spec);

  if (options.quiet) {
    for (const std::string& w : result.warnings) std::cerr << "cablefit: warning: " << w << '\n';
  } else {
    std::cout << FormatSummary(result);
  }
  WriteResultHdf5(result, out_path, command_line);
  if (!options.quiet) std::cout << "wrote " << out_path << '\n';
  if (!options.csv_path.empty()) {
    WriteResultCsv(result, options.csv_path);
    if (!options.quiet) std::cout << "wrote " << options.csv_path << '\n';
  }
}


// ---------------------------------------------------------------------------------------
// cablefit fit

struct FitOptions {
  std::vector<std::string> experiment_paths;
  std::vector<std::string> free;   // coefficient names to free
  std::vector<std::string> fix;    // coefficient names to fix
  std::vector<std::string> bounds; // NAME=LOWER:UPPER (either side may be empty)
  std::string out_dir = "fit_out";
  int max_iterations = 50;
  int threads = 2;
  bool quiet = false;
  bool numeric_jacobian = false;  // hidden: central-difference Jacobians (bench/fit_bench.py)
};

CLI::App* AddFitCommand(CLI::App* app, FitOptions* options) {
  CLI::App* command = app->add_subcommand(
      "fit", "Fit EA, Cn, Ct, Cm, CD (and optionally CLm, time shifts) to one or more experiments jointly");
  command->add_option("EXPERIMENT", options->experiment_paths, "Experiment files (docs/experiment-format.md)")
      ->required();
  command->add_option("--free", options->free, "Coefficients to fit, comma-separated (EA,Cn,Ct,Cm,CD,CLm)")
      ->delimiter(',');
  command->add_option("--fix", options->fix, "Coefficients to hold at the case file's values")->delimiter(',');
  command->add_option("--bound", options->bounds, "Bounds NAME=LOWER:UPPER, e.g. --bound CD=0.3:0.8");
  command->add_option("--out,-o", options->out_dir, "Output directory for fit.json and fit.h5 (default fit_out)");
  command->add_option("--max-iterations", options->max_iterations, "Solver iterations at most (default 50)")
      ->check(CLI::Range(1, 10000));
  command->add_option("--threads", options->threads, "Threads evaluating the experiments (default 2)")
      ->check(CLI::Range(1, 64));
  command->add_flag("--quiet,-q", options->quiet, "No per-iteration progress");
  // Hidden from --help (an empty group): Jacobians by central differences instead of the
  // exact ones, for cross-checks and bench/fit_bench.py only (fit/numeric_experiment_cost.h).
  command->add_flag("--numeric-jacobian", options->numeric_jacobian,
                    "Central-difference Jacobians instead of exact ones (benchmark only)")
      ->group("");
  command->footer(
      "Default: EA, Cn, Ct, Cm, CD free, CLm fixed, each from its case file's value, all >= 0.\n"
      "Exit codes: 0 converged, 1 usage, 2 input, 3 numerical (also: did not converge; the\n"
      "outputs are still written), 4 output I/O.");
  return command;
}

int CoefficientIndex(const std::string& name, const std::string& option) {
  for (int k = 0; k < kNumCoefficients; ++k)
    if (name == kCoefficientNames[k]) return k;
  throw UsageError(option + " " + name + ": unknown coefficient (one of EA, Cn, Ct, Cm, CD, CLm)");
}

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
  for (const std::string& name : options.free) settings.free[CoefficientIndex(name, "--free")] = true;
  for (const std::string& name : options.fix) {
    const int k = CoefficientIndex(name, "--fix");
    for (const std::string& f : options.free)
      if (f == name) throw UsageError("--free and --fix both name " + name);
    settings.free[k] = false;
  }
  for (const std::string& spec : options.bounds) {
    const size_t eq = spec.find('='), colon = spec.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos)
      throw UsageError("--bound " + spec + ": expected NAME=LOWER:UPPER");
    const int k = CoefficientIndex(spec.substr(0, eq), "--bound");
    settings.bounds[k] = {ParseBound(spec.substr(eq + 1, colon - eq - 1), spec), ParseBound(spec.substr(colon + 1), spec)};
  }
  settings.max_iterations = options.max_iterations;
  settings.threads = options.threads;
  settings.numeric_jacobian = options.numeric_jacobian;
  settings.progress = options.quiet ? nullptr : &std::cout;
  return settings;
}

int RunFit(const FitOptions& options, const std::string& command_line) {
  const FitSettings settings = MakeFitSettings(options);
  std::vector<Experiment> experiments;
  for (const std::string& path : options.experiment_paths) experiments.push_back(ReadExperimentFile(path));
  for (size_t a = 0; a < experiments.size(); ++a)
    for (size_t b = a + 1; b < experiments.size(); ++b)
      if (experiments[a].name == experiments[b].name)
        throw InputError(experiments[b].path + ": experiment name '" + experiments[b].name + "' is also used by " +
                         experiments[a].path);
  for (const Experiment& e : experiments)
    for (const MeasuredHistory& h : e.histories)
      for (const std::string& w : h.warnings) std::cerr << "cablefit: warning: " << e.name << "/" << h.label << ": " << w << '\n';
  if (!options.quiet) std::cout << "fitting " << experiments.size() << " experiment(s)\n";
  const FitResult result = Fit(experiments, settings);
  std::cout << FormatFitSummary(result);
  WriteFitOutputs(options.out_dir, result, experiments, command_line);
  if (!options.quiet) std::cout << "wrote " << options.out_dir << "/fit.json and " << options.out_dir << "/fit.h5\n";
  if (!result.converged) {
    std::cerr << "cablefit: error: the fit did not converge: " << result.termination
              << " (the best parameters so far are written)\n";
    return kExitNumerical;
  }
  return kExitOk;
}

// ---------------------------------------------------------------------------------------

int Main(int argc, char** argv) {
  const std::string command_line = JoinCommandLine(argc, argv);
  CLI::App app(
      "cablefit: simulate an underwater cable with an end sphere and fit its "
      "coefficients to tank data.",
      "cablefit");
  app.set_version_flag("--version", VersionString(), "Print the version and commit and exit");
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  cablefit simulate CASE [--out RESULT.h5] [--csv RESULT.csv] [--quiet]\n"
      "  cablefit fit EXPERIMENT [EXPERIMENT ...] [--free Cn,CD] [--fix EA] [--out DIR]\n"
      "  cablefit simulate --help, cablefit fit --help");

  SimulateOptions simulate_options;
  CLI::App* simulate = AddSimulateCommand(&app, &simulate_options);
  FitOptions fit_options;
  CLI::App* fit = AddFitCommand(&app, &fit_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and version are "errors" with exit code 0; app.exit prints them.
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (simulate->parsed()) {
    return RunReportingErrors([&] { RunSimulate(simulate_options, command_line); });
  }
  if (fit->parsed()) {
    int code = kExitOk;
    const int error = RunReportingErrors([&] { code = RunFit(fit_options, command_line); });
    return error != kExitOk ? error : code;
  }
  std::cerr << "cablefit: error: no subcommand\n";
  return kExitUsage;
}

}  // namespace
}  // namespace cablefit

int main(int argc, char** argv) {
  // Main reports the errors of a subcommand; this catches anything thrown while setting
  // up or parsing options, so that no exception escapes.
  try {
    return cablefit::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "cablefit: internal error: " << e.what() << '\n';
  } catch (...) {
    std::cerr << "cablefit: internal error: unknown exception\n";
  }
  return cablefit::kExitInternal;
}
