// Campaign files (docs/campaign-format.md): the TOML description of a tank campaign's
// work, read into a validated CampaignSpec. A campaign names
//   [[fit]]      fits of experiment files (one or several jointly), each with its free set,
//                its starts and a number of bootstrap replicates (each replicate a task);
//   [[predict]]  predictions of experiments with the coefficients of one of those fits
//                (cross-validation: fit on some tests, predict the others);
//   [[sweep]]    a case file simulated at every value of a grid of one of its keys.
// Paths are relative to the campaign file. Every mistake (unknown key, an experiment or
// case file that does not read, a sweep over a key the case file does not set, an empty
// grid, a grid value the case file refuses, two tasks of one name, a prediction of an
// unknown fit) is an InputError naming the file, line and key.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "fit/coefficient_table.h"

namespace cablefit {

struct CampaignFit {
  std::string name;
  std::vector<std::string> experiment_paths;  // absolute
  std::vector<std::string> free;              // coefficient names; empty: the experiments' default
  int starts = 1;
  int bootstrap = 0;  // replicates, one task each
  int max_iterations = 50;
};

struct CampaignPrediction {
  std::string name;
  std::string fit;                            // a CampaignFit's name
  std::vector<std::string> experiment_paths;  // absolute; one task each
};

struct CampaignSweep {
  std::string name;
  std::string case_path;  // absolute
  std::string key;        // dotted, "sphere.CD"; the case file must set it
  std::vector<double> values;
};

struct CampaignSpec {
  std::string path;  // the campaign file, absolute
  std::string name;
  std::string description;
  // Where the campaign's directory goes when `plan` is given no --out: [campaign] results,
  // relative to the campaign file, absolute here; empty if not given.
  std::string results_dir;
  // Per task, for the launchers (a fit task uses this many threads).
  int threads_per_task = 1;
  int memory_per_task_mb = 2048;
  int minutes_per_task = 60;
  std::vector<CampaignFit> fits;
  std::vector<CampaignPrediction> predictions;
  std::vector<CampaignSweep> sweeps;
};

// Throws InputError (see above). read_inputs = false skips reading every experiment file
// and parsing the case file at every grid value (the files must still exist): what a task
// does, whose campaign was checked when planned and whose inputs are checked by their
// SHA-256 (campaign_plan.h), so that a task's cost does not grow with the campaign.
CampaignSpec ReadCampaignFile(const std::string& path, bool read_inputs = true);

// The case file's text with `key` (dotted) set to `value`; InputError naming the sweep if
// the case file does not set the key or sets it to something other than a number.
std::string CaseTextWithValue(const std::string& case_path, const std::string& key, double value,
                              const std::string& where);

}  // namespace cablefit
