// The subcommands of `cablefit`: for each an options struct (filled by the parser in
// apps/cablefit_main.cc) and a function that runs it (and throws; Main reports through
// RunReportingErrors).
//   cablefit simulate CASE [--out RESULT.h5] [--csv RESULT.csv] [--quiet]  (simulate_command.cc)
//   cablefit fit EXPERIMENT... [--free ...] [--fix ...] [--out DIR]           (fit_command.cc)
//   cablefit report FIT_DIR... [--out DIR] [--handbook FILE]                  (report_command.cc)
//   cablefit validate [--experiments DIR] [--only NAME...] [--out DIR]        (report_command.cc)
//   cablefit campaign plan|run|status|merge ...                               (campaign_command.cc)
//   cablefit check EXPERIMENT... [--free ...] [--fix ...]                     (check_command.cc)
//   cablefit init KIND --out DIR                                              (init_command.cc)
#pragma once

#include <string>
#include <vector>

#include "src/version.h"  // kDataDir, the default data directory

namespace cablefit::app {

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
  // A fit's coefficients instead of the case file's (fit/fitted_coefficients.h): its
  // fit.json or its directory; the groups to take them from (empty: the case's own).
  std::string coefficients_path;
  std::string cable_group, sphere_group;
};

void RunSimulate(const SimulateOptions& options, const std::string& command_line);

struct FitOptions {
  std::vector<std::string> experiment_paths;
  std::vector<std::string> free;   // coefficient names to free
  std::vector<std::string> fix;    // coefficient names to fix
  std::vector<std::string> bounds; // NAME=LOWER:UPPER (either side may be empty)
  std::string out_dir = "fit_out";
  int max_iterations = 50;
  int threads = 2;
  int starts = 1;                 // multi-start (fit/multi_start.h)
  bool profile = false;           // profile-likelihood intervals for every free parameter
  int bootstrap = 0;              // moving-block bootstrap replicates
  bool quiet = false;
  bool strict = false;            // a failed goodness-of-fit check exits kExitNumerical
  bool numeric_jacobian = false;  // hidden: central-difference Jacobians (bench/fit_bench.py)
  bool no_time_shift_scan = false;  // hidden: the local solve alone (what the scan costs)
};

// The exit code: 0, kExitNumerical (no convergence, or with --strict a failed
// goodness-of-fit check; the outputs are written either way) or 128 + signal.
int RunFit(const FitOptions& options, const std::string& command_line);

struct ReportOptions {
  std::vector<std::string> fit_dirs;
  std::vector<std::string> predict;  // experiment files to predict with the (one) fit's coefficients
  std::vector<std::vector<std::string>> fit_predictions;  // or per fit_dirs entry (validate)
  std::string out_dir = "reports/out";
  std::string handbook = std::string(kDataDir) + "/handbook.toml";
  std::string tolerance = "5%";  // of the verdicts: reports/verdict.h ParseTolerance
  bool quiet = false;
};

void RunReport(const ReportOptions& options, const std::string& command_line,
               const std::vector<std::string>& notes = {});

struct ValidateOptions {
  std::string experiments_dir = std::string(kDataDir) + "/experiments";
  std::vector<std::string> only;
  std::vector<std::string> free, fix;  // as fit's --free / --fix, for every fit (apps/coefficient_selection.h)
  std::string out_dir = "reports/out";
  std::string handbook = std::string(kDataDir) + "/handbook.toml";
  std::string tolerance = "5%";
  int threads = 2;
  bool quiet = false;
};

int RunValidate(const ValidateOptions& options, const std::string& command_line);

struct InitOptions {
  std::string kind;  // a directory of templates_dir
  std::string out_dir;
  std::string templates_dir = std::string(kDataDir) + "/templates";
};

// Copies the template of a kind of test into out_dir (not over existing files).
void RunInit(const InitOptions& options, const std::string& command_line);

struct CheckOptions {
  std::vector<std::string> experiment_paths;
  std::vector<std::string> free, fix;  // as fit's
  int threads = 2;
};

// Reads the experiments and prints what they can determine (fit/identifiability_check.h);
// fits nothing, writes nothing. The exit code: 0.
int RunCheck(const CheckOptions& options, const std::string& command_line);

struct CampaignOptions {
  std::string action;         // plan, run, status, merge
  std::string campaign_path;  // plan: the campaign file
  std::string dir;            // plan: --out; the others: DIR
  int task = 0;               // run: --task
  bool all = false;           // run: --all, every task not done, in this process
  bool quiet = false;
  bool unfinished = false;    // status: print only the unfinished tasks' ids, as Slurm's --array list
};

// The exit code: 0; for merge and status kExitNumerical while some task is not done
// (merge still writes what there is); for run, that of the task's error.
int RunCampaign(const CampaignOptions& options, const std::string& command_line);

}  // namespace cablefit::app
