// The `cablefit` command line, a thin layer over the libraries: the parser and the
// dispatch to the subcommands of apps/commands.h. Exit codes (src/error.h): 0 ok,
// kExitUsage (bad arguments, CLI11's messages), kExitInput (InputError), kExitNumerical
// (NumericalError), kExitIo (IoError and other system errors); fit and validate also
// 128 + signal (130 for Ctrl-C, 143 for SIGTERM: the best parameters so far are written).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "apps/command_line.h"
#include "apps/commands.h"
#include "src/error.h"

namespace cablefit::app {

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

}  // namespace cablefit::app

int main(int argc, char** argv) {
  // Main reports the errors of a subcommand; this catches anything thrown while setting
  // up or parsing options, so that no exception escapes.
  try {
    return cablefit::app::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "cablefit: internal error: " << e.what() << '\n';
  } catch (...) {
    std::cerr << "cablefit: internal error: unknown exception\n";
  }
  return cablefit::kExitInternal;
}
