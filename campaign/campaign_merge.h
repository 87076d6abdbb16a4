// A campaign's results in one place (`cablefit campaign merge DIR`): every finished task's
// result.json collected, in task order, into DIR/merged/
//   campaign.json  the fits (coefficients with their intervals, and the bootstrap's
//                  replicates, standard errors and percentile intervals), the predictions'
//                  errors per history, the sweeps' summaries with their sensitivities, and
//                  the tasks that are missing or failed;
//   campaign.csv   the same as one long table, a row per number;
//   campaign.h5    the same as datasets (no time stamps: the same bytes for the same results);
//   index.html     the campaign report.
// Nothing in them depends on where, when or in which order the tasks ran, so merging after
// a Slurm array, GNU parallel or a loop of `campaign run` gives the same bytes.
//
// Sensitivity of a sweep's summary y to the swept value x, at each grid point: dy/dx by
// differences on the sorted grid (central inside, one-sided at the ends: the slope of the
// neighbouring points), and the elasticity (x / y) dy/dx where y != 0.
#pragma once

#include <string>
#include <vector>

#include "campaign/campaign_task.h"

namespace cablefit {

struct MergeSummary {
  int tasks = 0, done = 0;
  std::vector<TaskStatus> unfinished;  // missing, running or failed, in task order
};

// Throws InputError for a directory that is not a planned campaign or a result.json that
// does not read; writes the merged files whatever is missing (and says so in them).
MergeSummary MergeCampaign(const std::string& dir);

// dy/dx on the grid x (any order, distinct values) as above.
std::vector<double> GridDerivative(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace cablefit
