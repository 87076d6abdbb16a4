// The `cablefit` command line, a thin layer over the libraries:
//   cablefit simulate CASE [--out RESULT.h5] [--csv RESULT.csv] [--quiet]
//   cablefit fit EXPERIMENT... [--free ...] [--fix ...] [--out DIR]
//   cablefit report FIT_DIR... [--out DIR] [--handbook FILE]
//   cablefit validate [--experiments DIR] [--only NAME...] [--out DIR]
//   cablefit --version
// Each subcommand has an options struct, a function that adds it to the parser and a
// function that runs it (and throws); RunReportingErrors turns exceptions into one
// "cablefit: error: ..." line on stderr and the exit codes of src/error.h:
//   kExitUsage (bad arguments, CLI11's messages), kExitInput (InputError),
//   kExitNumerical (NumericalError), kExitIo (IoError and other system errors); fit and
//   validate also 128 + signal (130 for Ctrl-C, 143 for SIGTERM: the best parameters so
//   far are written).
#include <CLI/CLI.hpp>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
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
#include "apps/report_builder.h"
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
  int elements = 0;
  int degree = 0;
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
      ->check(CLI::IsMember({"rk4", "bs3", "abm4", "sdirk3"}));
  command->add_option("--step-s", options->step_s, "Override numerics.step_s (fixed step, s)")
      ->check(CLI::PositiveNumber);
  command->add_option("--rtol", options->rtol, "Override numerics.rtol (adaptive schemes)")
      ->check(CLI::Range(1e-14, 0.1));
  command->footer("Exit codes: 0 ok, 1 usage, 2 input (case file), 3 numerical, 4 output I/O.");
  return command;
}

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


// ---------------------------------------------------------------------------------------
// Ctrl-C during a fit: the first SIGINT (or SIGTERM) asks the fit to stop after the
// iteration under way and write the best parameters so far, marked as interrupted; the
// handler then restores the default action, so a second Ctrl-C ends the process at once
// (the outputs are written atomically, so that leaves no partial file either).

std::atomic<bool> g_stop_requested{false};
std::atomic<int> g_stop_signal{0};  // the signal that asked, for the exit code 128 + signal
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free flags");

extern "C" void RequestStop(int signal_number) {
  const int saved_errno = errno;  // write(2) may change it under the interrupted code
  g_stop_signal.store(signal_number);
  g_stop_requested.store(true);
  constexpr char kMessage[] =
      "\ncablefit: interrupted: stopping after this iteration (Ctrl-C again to abort)\n";
  [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
  errno = saved_errno;
}

// 128 + the signal (130 for SIGINT, 143 for SIGTERM), the shells' convention.
int InterruptedExitCode() { return 128 + g_stop_signal.load(); }

// Installs RequestStop for SIGINT and SIGTERM while it lives, except for a signal the
// process was started with ignored (nohup, a background job): that one stays ignored.
class StopOnInterrupt {
 public:
  StopOnInterrupt() {
    Install(SIGINT, &previous_int_);
    Install(SIGTERM, &previous_term_);
  }
  ~StopOnInterrupt() {
    ::sigaction(SIGINT, &previous_int_, nullptr);
    ::sigaction(SIGTERM, &previous_term_, nullptr);
  }
  StopOnInterrupt(const StopOnInterrupt&) = delete;
  StopOnInterrupt& operator=(const StopOnInterrupt&) = delete;

 private:
  static void Install(int signal_number, struct sigaction* previous) {
    ::sigaction(signal_number, nullptr, previous);
    if (previous->sa_handler == SIG_IGN) return;
    struct sigaction action {};
    action.sa_handler = RequestStop;
    sigemptyset(&action.sa_mask);
    // The second signal takes the default action; a write to a full pipe is resumed, not
    // failed with EINTR (which would leave std::cout bad and lose the summary).
    action.sa_flags = SA_RESETHAND | SA_RESTART;
    ::sigaction(signal_number, &action, nullptr);
  }

  struct sigaction previous_int_ {}, previous_term_ {};
};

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
      "outputs are still written), 4 output I/O, 130 interrupted by Ctrl-C (143 by SIGTERM;\n"
      "the best parameters so far are written, marked \"interrupted\": true).");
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
  settings.stop_requested = &g_stop_requested;
  return settings;
}

int RunFit(const FitOptions& options, const std::string& command_line) {
  const FitSettings settings = MakeFitSettings(options);
  std::vector<Experiment> experiments;
  for (const std::string& path : options.experiment_paths) experiments.push_back(ReadExperimentFile(path));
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
  return kExitOk;
}

// ---------------------------------------------------------------------------------------
// cablefit report / validate

struct ReportOptions {
  std::vector<std::string> fit_dirs;
  std::string out_dir = "reports/out";
  std::string handbook = std::string(kDataDir) + "/handbook.toml";
  bool quiet = false;
};

CLI::App* AddReportCommand(CLI::App* app, ReportOptions* options) {
  CLI::App* command = app->add_subcommand(
      "report", "Write a validation report (index.html, report.md, metrics.json) for one or more fit directories");
  command->add_option("FIT_DIR", options->fit_dirs, "Output directories of `cablefit fit` (with fit.json)")->required();
  command->add_option("--out,-o", options->out_dir, "Report directory (default reports/out)");
  command->add_option("--handbook", options->handbook, "Handbook coefficients (default: the bundled data/handbook.toml)")
      ->capture_default_str();
  command->add_flag("--quiet,-q", options->quiet, "No progress lines");
  command->footer("Exit codes: 0 written, 1 usage, 2 input, 3 numerical, 4 output I/O.");
  return command;
}

void RunReport(const ReportOptions& options, const std::string& command_line,
               const std::vector<std::string>& notes = {}) {
  ReportInputs inputs;
  inputs.notes = notes;
  inputs.fit_dirs = options.fit_dirs;
  inputs.handbook_path = options.handbook;
  inputs.command_line = command_line;
  inputs.progress = options.quiet ? nullptr : &std::cout;
  const Report report = BuildReport(inputs);
  WriteReport(options.out_dir, report);
  if (!options.quiet) std::cout << "wrote " << options.out_dir << "/index.html, report.md and metrics.json\n";
}

struct ValidateOptions {
  std::string experiments_dir = std::string(kDataDir) + "/experiments";
  std::vector<std::string> only;
  std::string out_dir = "reports/out";
  std::string handbook = std::string(kDataDir) + "/handbook.toml";
  int threads = 2;
  bool quiet = false;
};

CLI::App* AddValidateCommand(CLI::App* app, ValidateOptions* options) {
  CLI::App* command = app->add_subcommand(
      "validate", "Fit the bundled experiments one by one and jointly, and write the validation report");
  command->add_option("--experiments", options->experiments_dir,
                      "Directory of experiment files (default: the bundled data/experiments)")
      ->capture_default_str();
  command->add_option("--only", options->only, "Only these experiments (names), comma-separated")->delimiter(',');
  command->add_option("--out,-o", options->out_dir, "Report directory; fits go to its fits/ (default reports/out)");
  command->add_option("--handbook", options->handbook, "Handbook coefficients (default: the bundled data/handbook.toml)")
      ->capture_default_str();
  command->add_option("--threads", options->threads, "Threads evaluating the experiments (default 2)")
      ->check(CLI::Range(1, 64));
  command->add_flag("--quiet,-q", options->quiet, "No progress lines");
  command->footer(
      "Experiments are grouped by the last word of their names (synthetic, moordyn): each is\n"
      "fitted alone, and every group of two or more jointly. Exit codes: 0 all fits converged,\n"
      "3 some did not (the report is still written and says so), 1/2/4 as for fit, 130\n"
      "interrupted by Ctrl-C, 143 by SIGTERM (the report covers the fits done).");
  return command;
}

int RunValidate(const ValidateOptions& options, const std::string& command_line) {
  std::vector<std::string> paths;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(options.experiments_dir, ec))
    if (entry.path().extension() == ".toml") paths.push_back(entry.path().string());
  if (ec) throw InputError(options.experiments_dir + ": cannot list experiments: " + ec.message());
  std::sort(paths.begin(), paths.end());
  std::vector<Experiment> experiments;
  for (const std::string& path : paths) {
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

  FitSettings settings;
  settings.threads = options.threads;
  settings.stop_requested = &g_stop_requested;
  const StopOnInterrupt stop_on_interrupt;
  const std::filesystem::path fits = std::filesystem::path(options.out_dir) / "fits";
  std::vector<std::string> fit_dirs, failures;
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
      const FitResult result = Fit(set, settings);
      const std::string dir = (fits / name).string();
      WriteFitOutputs(dir, result, set, command_line);
      if (!options.quiet) std::cout << FormatFitSummary(result);
      all_converged = all_converged && result.converged;
      fit_dirs.push_back(dir);
    } catch (const NumericalError& e) {
      failed(e);
    } catch (const IoError& e) {  // e.g. an input gone since it was read
      failed(e);
    }
  };
  std::map<std::string, std::vector<Experiment>> groups;
  for (const Experiment& e : experiments) {
    fit({e}, e.name);
    const size_t at = e.name.rfind('_');
    groups[at == std::string::npos ? e.name : e.name.substr(at + 1)].push_back(e);
  }
  for (const auto& [group, set] : groups)
    if (set.size() > 1) fit(set, "joint_" + group);

  if (fit_dirs.empty()) throw NumericalError("validate: every fit failed; no report written");
  ReportOptions report;
  report.fit_dirs = fit_dirs;
  report.out_dir = options.out_dir;
  report.handbook = options.handbook;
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

// ---------------------------------------------------------------------------------------

int Main(int argc, char** argv) {
  const std::string command_line = JoinCommandLine(argc, argv);
  CLI::App app(
      "cablefit: simulate an underwater cable with an end sphere and fit its "
      "coefficients to tank data.",
      "cablefit");
  app.set_version_flag("--version", VersionString(), "Print the version and commit and exit");
  app.require_subcommand(1);
  // CLI11's messages in the form of every other error (docs/bad-inputs.md).
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "cablefit: error: " + std::string(e.what()) + "\nRun with --help for more information.\n";
  });
  app.footer(
      "Examples:\n"
      "  cablefit simulate CASE [--out RESULT.h5] [--csv RESULT.csv] [--quiet]\n"
      "  cablefit fit EXPERIMENT [EXPERIMENT ...] [--free Cn,CD] [--fix EA] [--out DIR]\n"
      "  cablefit report FIT_DIR [FIT_DIR ...] [--out DIR]\n"
      "  cablefit validate [--only NAME,...] [--out reports/out]\n"
      "  cablefit simulate --help, cablefit fit --help, ...");

  SimulateOptions simulate_options;
  CLI::App* simulate = AddSimulateCommand(&app, &simulate_options);
  FitOptions fit_options;
  CLI::App* fit = AddFitCommand(&app, &fit_options);
  ReportOptions report_options;
  CLI::App* report = AddReportCommand(&app, &report_options);
  ValidateOptions validate_options;
  CLI::App* validate = AddValidateCommand(&app, &validate_options);

  // CLI11 would say only "A subcommand is required" for `cablefit simlate case.toml`.
  const std::vector<std::string> subcommands = {"simulate", "fit", "report", "validate"};
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(subcommands.begin(), subcommands.end(), argv[1]) == subcommands.end()) {
    std::cerr << "cablefit: error: unknown subcommand '" << Excerpt(argv[1])
              << "' (one of simulate, fit, report, validate)\nRun with --help for more information.\n";
    return kExitUsage;
  }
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
  if (report->parsed()) return RunReportingErrors([&] { RunReport(report_options, command_line); });
  if (validate->parsed()) {
    int code = kExitOk;
    const int error = RunReportingErrors([&] { code = RunValidate(validate_options, command_line); });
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
