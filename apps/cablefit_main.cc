// The `cablefit` command line, a thin layer over the libraries: the parser, every
// subcommand's options, and the dispatch to the subcommands of apps/commands.h. The only
// file that includes CLI11 (header-only, and a tenth of the build wherever it is
// included), so the subcommands' files see only their option structs. Exit codes (src/error.h): 0 ok,
// kExitUsage (bad arguments, CLI11's messages), kExitInput (InputError), kExitNumerical
// (NumericalError), kExitIo (IoError and other system errors); fit and validate also
// 128 + signal (130 for Ctrl-C, 143 for SIGTERM: the best parameters so far are written).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "apps/command_line.h"
#include "apps/commands.h"
#include "apps/huge_page_heap.h"
#include "reports/tolerance.h"
#include "src/enum_names.h"
#include "src/error.h"
#include "src/spectral_mesh.h"  // the mesh limits of the numerics overrides

namespace cablefit::app {
namespace {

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
          ->check(CLI::Range(kMinNodes, kMaxNodes));
  command->add_option("--elements", options->elements,
                      "Override numerics.elements (spectral elements; with --degree, or the case's degree)")
      ->check(CLI::Range(1, kMaxMeshNodes - 1))
      ->excludes(nodes);
  command->add_option("--degree", options->degree, "Override numerics.degree (polynomial degree per element)")
      ->check(CLI::Range(kMinNodes - 1, kMaxNodes - 1))
      ->excludes(nodes);
  command->add_option("--integrator", options->integrator, "Override numerics.integrator")
      ->check(CLI::IsMember(Spellings(kIntegratorNames)));
  command->add_option("--step-s", options->step_s, "Override numerics.step_s (fixed step, s)")
      ->check(CLI::PositiveNumber);
  command->add_option("--rtol", options->rtol, "Override numerics.rtol (adaptive schemes)")
      ->check(CLI::Range(1e-14, 0.1));
  CLI::Option* coefficients = command->add_option(
      "--coefficients", options->coefficients_path,
      "Predict with a fit's coefficients: FIT_DIR or FIT_DIR/fit.json; its free, identifiable values replace the "
      "case file's where their cable or sphere group is the case's");
  command->add_option("--cable-group", options->cable_group,
                      "With --coefficients: the fit's cable group to take (default: the case's cable, 'cable d=... mm, "
                      "... g/m')")
      ->needs(coefficients);
  command->add_option("--sphere-group", options->sphere_group,
                      "With --coefficients: the fit's sphere group to take (default: that of a fitted experiment on "
                      "this case file)")
      ->needs(coefficients);
  command->footer("Exit codes: 0 ok, 1 usage, 2 input (case file, fit.json), 3 numerical, 4 output I/O.");
  return command;
}

CLI::App* AddFitCommand(CLI::App* app, FitOptions* options) {
  CLI::App* command = app->add_subcommand(
      "fit", "Fit EA, Cn, Ct, Cm, CD (and optionally CLm, the seabed's friction, time shifts) to one or more experiments jointly");
  command->add_option("EXPERIMENT", options->experiment_paths, "Experiment files (docs/experiment-format.md)")
      ->required();
  command->add_option("--free", options->free,
                      "Exactly the coefficients to fit, comma-separated (EA,Cn,Ct,Cm,CD,CLm,friction: the "
                      "seabed's Coulomb friction); the others are held at the case file's values")
      ->delimiter(',');
  command->add_option("--fix", options->fix,
                      "Coefficients to hold at the case file's values; the rest of the default set (or of --free) "
                      "stays free")
      ->delimiter(',');
  command->add_option("--bound", options->bounds, "Bounds NAME=LOWER:UPPER, e.g. --bound CD=0.3:0.8");
  command->add_option("--out,-o", options->out_dir, "Output directory for fit.json and fit.h5 (default fit_out)");
  command->add_option("--max-iterations", options->max_iterations, "Solver iterations at most (default 50)")
      ->check(CLI::Range(1, 10000));
  command->add_option("--threads", options->threads, "Threads evaluating the experiments (default 2)")
      ->check(CLI::Range(1, 64));
  command->add_option("--starts", options->starts,
                      "Local solves from this many start points, the best kept: the case files' values, then "
                      "points spread over each free coefficient's bounds (or 4x either side of its start, "
                      "log-scaled), run on --threads; fit.json lists the distinct minima (default 1)")
      ->check(CLI::Range(1, 10000));
  command->add_flag("--profile", options->profile,
                    "Profile-likelihood 95% intervals for every free parameter (fit.json ci95_profile; without "
                    "it, only where the covariance interval is cut at a bound or the standard error exceeds the value, "
                    "and not for central-difference experiments)");
  command->add_option("--bootstrap", options->bootstrap,
                      "Moving-block bootstrap replicates, each fitted again from the optimum, on --threads "
                      "(fit.json std_error_bootstrap, ci95_bootstrap; a few hundred for its quantiles; default 0)")
      ->check(CLI::Range(0, 100000));
  command->add_flag("--quiet,-q", options->quiet, "No per-iteration progress");
  command->add_flag("--strict", options->strict,
                    "Exit 3 when a goodness-of-fit check fails (residuals far from the stated noise, strongly "
                    "autocorrelated, or fewer samples than free parameters)");
  // Hidden from --help (an empty group): Jacobians by central differences instead of the
  // exact ones, for cross-checks and bench/fit_bench.py only (fit/numeric_experiment_cost.h).
  command->add_flag("--numeric-jacobian", options->numeric_jacobian,
                    "Central-difference Jacobians instead of exact ones (benchmark only)")
      ->group("");
  command->add_flag("--no-time-shift-scan", options->no_time_shift_scan,
                    "No scan of the free time shifts before the local solve (benchmark only)")
      ->group("");
  command->footer(
      "Default: EA, Cn, Ct, Cm, CD free, CLm and friction fixed, each from its case file's value, all >= 0.\n"
      "Exit codes: 0 converged, 1 usage, 2 input, 3 numerical (also: did not converge, or a\n"
      "failed check with --strict; the outputs are still written), 4 output I/O, 130\n"
      "interrupted by Ctrl-C (143 by SIGTERM; the best parameters so far are written, marked\n"
      "\"interrupted\": true).");
  return command;
}

// --tolerance of report and validate, read as reports/tolerance.h reads it: a bad value is a
// usage error (exit 1) quoting the text.
void AddToleranceOption(CLI::App* command, std::string* tolerance) {
  command
      ->add_option("--tolerance", *tolerance,
                   "Each history's verdict: its RMS error within this share of its amplitude reference "
                   "(steady tension, else the data's range), as 5% or 0.05 (default 5%)")
      ->check(CLI::Validator(
          [](std::string& text) {
            try {
              ParseTolerance(text);
              return std::string();
            } catch (const InputError& e) {
              return std::string(e.what());
            }
          },
          "TOLERANCE"));
}

CLI::App* AddReportCommand(CLI::App* app, ReportOptions* options) {
  CLI::App* command = app->add_subcommand(
      "report", "Write a validation report (index.html, report.md, metrics.json) for one or more fit directories");
  command->add_option("FIT_DIR", options->fit_dirs, "Output directories of `cablefit fit` (with fit.json)")->required();
  command->add_option("--out,-o", options->out_dir, "Report directory (default reports/out)");
  command->add_option("--predict", options->predict,
                      "Experiment files that were not in the fit, to predict with its coefficients (one FIT_DIR; "
                      "the fit's free, identifiable values where their cable or sphere group is the experiment "
                      "case's; free clocks scanned, nothing else fitted)");
  command->add_option("--handbook", options->handbook, "Handbook coefficients (default: the bundled data/handbook.toml)")
      ->capture_default_str();
  AddToleranceOption(command, &options->tolerance);
  command->add_flag("--quiet,-q", options->quiet, "No progress lines");
  command->footer("Exit codes: 0 written, 1 usage, 2 input, 3 numerical, 4 output I/O.");
  return command;
}

CLI::App* AddValidateCommand(CLI::App* app, ValidateOptions* options) {
  CLI::App* command = app->add_subcommand(
      "validate", "Fit the bundled experiments one by one and jointly, and write the validation report");
  command->add_option("--experiments", options->experiments_dir,
                      "Directory of experiment files (default: the bundled data/experiments)")
      ->capture_default_str();
  command->add_option("--only", options->only, "Only these experiments (names), comma-separated")->delimiter(',');
  command->add_option("--free", options->free,
                      "Exactly the coefficients every fit frees, comma-separated (as for fit; default: each "
                      "experiment's [fit] free, the union for a joint fit, else EA,Cn,Ct,Cm,CD)")
      ->delimiter(',');
  command->add_option("--fix", options->fix, "Coefficients every fit holds at the case file's values (as for fit)")
      ->delimiter(',');
  command->add_option("--out,-o", options->out_dir, "Report directory; fits go to its fits/ (default reports/out)");
  command->add_option("--handbook", options->handbook, "Handbook coefficients (default: the bundled data/handbook.toml)")
      ->capture_default_str();
  AddToleranceOption(command, &options->tolerance);
  command->add_option("--threads", options->threads, "Threads evaluating the experiments (default 2)")
      ->check(CLI::Range(1, 64));
  command->add_flag("--quiet,-q", options->quiet, "No progress lines");
  command->footer(
      "Reads the experiment files of the folder (other TOML files there are skipped). Each experiment\n"
      "is fitted alone, and jointly with the others that name the same [fit] joint, or, where it\n"
      "names none, with those on the same cable (cable group). Exit codes: 0 all fits converged,\n"
      "3 some did not (the report is still written and says so), 1/2/4 as for fit, 130\n"
      "interrupted by Ctrl-C, 143 by SIGTERM (the report covers the fits done).");
  return command;
}

CLI::App* AddInitCommand(CLI::App* app, InitOptions* options) {
  CLI::App* command = app->add_subcommand(
      "init", "Write a commented template case file, experiment file and example record for a kind of test "
              "(payout, reelin, tow, release, mooring) that simulate and fit as they stand");
  command->add_option("KIND", options->kind, "The kind of test: payout, reelin, tow, release or mooring")->required();
  command->add_option("--out,-o", options->out_dir, "Directory for case.toml, experiment.toml and the CSVs")
      ->required();
  command->footer("Existing files are not overwritten. Exit codes: 0 written, 1 usage (an unknown kind), 4 output I/O.");
  return command;
}

CLI::App* AddCheckCommand(CLI::App* app, CheckOptions* options) {
  CLI::App* command = app->add_subcommand(
      "check", "Check experiments without fitting: what their data can determine, and roughly how well, from the "
               "sensitivities at the case files' values");
  command->add_option("EXPERIMENT", options->experiment_paths, "Experiment files (docs/experiment-format.md)")
      ->required();
  command->add_option("--free", options->free, "Exactly the coefficients a fit would free (as for fit)")->delimiter(',');
  command->add_option("--fix", options->fix, "Coefficients a fit would hold (as for fit)")->delimiter(',');
  command->add_option("--threads", options->threads, "Threads (default 2)")->check(CLI::Range(1, 64));
  command->footer("Fits nothing and writes nothing. Exit codes: 0 checked, 1 usage, 2 input, 3 numerical (the model\n"
                  "cannot be evaluated at the start values).");
  return command;
}

CLI::App* AddCampaignCommand(CLI::App* app, CampaignOptions* options) {
  CLI::App* command = app->add_subcommand(
      "campaign", "Plan a campaign of many fits, bootstrap replicates, predictions and sweeps; run its tasks "
                  "(Slurm, GNU parallel, a loop); merge them (docs/campaigns.md)");
  command->require_subcommand(1);
  CLI::App* plan = command->add_subcommand("plan", "Expand CAMPAIGN into numbered tasks and launchers in DIR");
  plan->add_option("CAMPAIGN", options->campaign_path, "Campaign file (TOML, docs/campaigns.md)")->required();
  plan->add_option("--out,-o", options->dir,
                   "Campaign directory (manifest.json, tasks.tsv, slurm.sh, parallel.sh, tasks/); default: the "
                   "campaign file's [campaign] results");
  CLI::App* run = command->add_subcommand("run", "Run one task (what each array element calls); a done task is a no-op");
  run->add_option("DIR", options->dir, "Campaign directory")->required();
  CLI::Option* task = run->add_option("--task", options->task, "Task id (1, 2, ...; Slurm: $SLURM_ARRAY_TASK_ID)")
                          ->check(CLI::PositiveNumber);
  CLI::Option* all = run->add_flag("--all", options->all, "Every task not done, in id order, in this one process");
  task->excludes(all);
  run->add_flag("--quiet,-q", options->quiet, "No progress lines");
  CLI::App* status = command->add_subcommand("status", "Each task: done, running, failed or missing");
  status->add_option("DIR", options->dir, "Campaign directory")->required();
  status->add_flag("--unfinished", options->unfinished,
                   "Print only the missing and failed tasks' ids, as an array list (sbatch --array=$(...)); nothing if none");
  CLI::App* merge = command->add_subcommand("merge", "Collect every done task into DIR/merged (JSON, CSV, HDF5, report)");
  merge->add_option("DIR", options->dir, "Campaign directory")->required();
  merge->add_flag("--quiet,-q", options->quiet, "No summary");
  for (CLI::App* action : {plan, run, status, merge})
    action->parse_complete_callback([options, action] { options->action = action->get_name(); });
  command->footer("Exit codes: 0 ok, 1 usage, 2 input (campaign file, manifest, changed inputs), 3 a task failed or,\n"
                  "for status and merge, some task is not done (merge writes what there is), 4 output I/O.");
  return command;
}

}  // namespace


int Main(int argc, char** argv) {
  KeepArguments(argv);
  if (const int code = RunReportingErrors(CheckCallerVersion); code != kExitOk) return code;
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
      "  cablefit init payout --out my_test        (a template that simulates and fits as it stands)\n"
      "  cablefit simulate CASE [--out RESULT.h5] [--csv RESULT.csv] [--quiet]\n"
      "  cablefit fit EXPERIMENT [EXPERIMENT ...] [--free Cn,CD] [--fix EA] [--out DIR]\n"
      "  cablefit report FIT_DIR [FIT_DIR ...] [--predict EXPERIMENT ...] [--out DIR]\n"
      "  cablefit validate [--only NAME,...] [--out reports/out]\n"
      "  cablefit check EXPERIMENT [EXPERIMENT ...] [--free Cn,CD]   (what the data can determine)\n"
      "  cablefit campaign plan CAMPAIGN --out DIR; sbatch DIR/slurm.sh; cablefit campaign merge DIR\n"
      "  cablefit simulate --help, cablefit fit --help, ...");

  SimulateOptions simulate_options;
  CLI::App* simulate = AddSimulateCommand(&app, &simulate_options);
  FitOptions fit_options;
  CLI::App* fit = AddFitCommand(&app, &fit_options);
  ReportOptions report_options;
  CLI::App* report = AddReportCommand(&app, &report_options);
  ValidateOptions validate_options;
  CLI::App* validate = AddValidateCommand(&app, &validate_options);
  InitOptions init_options;
  CLI::App* init = AddInitCommand(&app, &init_options);
  CheckOptions check_options;
  CLI::App* check = AddCheckCommand(&app, &check_options);
  CampaignOptions campaign_options;
  CLI::App* campaign = AddCampaignCommand(&app, &campaign_options);

  // CLI11 would say only "A subcommand is required" for `cablefit simlate case.toml`.
  const std::vector<std::string> subcommands = {"init", "simulate", "fit", "report", "validate", "check", "campaign"};
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(subcommands.begin(), subcommands.end(), argv[1]) == subcommands.end()) {
    std::cerr << "cablefit: error: unknown subcommand '" << Excerpt(argv[1])
              << "' (one of init, simulate, fit, report, validate, check, campaign)\nRun with --help for more information.\n";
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
  if (init->parsed()) return RunReportingErrors([&] { RunInit(init_options, command_line); });
  if (check->parsed()) {
    int code = kExitOk;
    const int error = RunReportingErrors([&] { code = RunCheck(check_options, command_line); });
    return error != kExitOk ? error : code;
  }
  if (campaign->parsed()) {
    int code = kExitOk;
    const int error = RunReportingErrors([&] { code = RunCampaign(campaign_options, command_line); });
    return error != kExitOk ? error : code;
  }
  std::cerr << "cablefit: error: no subcommand\n";
  return kExitUsage;
}

}  // namespace cablefit::app

int main(int argc, char** argv) {
  // First, before the heap is in use; a process handed on by `cablefit` (analysis_exec.cc)
  // has had its environment's warning printed already.
  cablefit::app::BackTheHeapWithHugePages(std::getenv(cablefit::app::kCallerVersionVariable) == nullptr);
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
