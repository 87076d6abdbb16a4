// One task of a planned campaign (campaign_plan.h), run in a process of its own (what each
// Slurm array element or GNU parallel job calls), and the state of every task.
//
// Each task writes into DIR/tasks/.<task dir>.tmp.<pid> and renames that directory to
// DIR/tasks/<task dir> when complete, so a task killed part-way leaves nothing that looks
// finished; its result.json holds only what the task computed (no times, hosts or paths of
// the run), so that the same task gives the same bytes wherever it runs. While it runs it
// holds an flock on DIR/tasks/<task dir>.lock; a failure leaves DIR/tasks/<task dir>.failed
// with the message (removed when a later run succeeds). The kinds:
//   start      start k of a multi-start fit (fit/fit.h SolveStart): its outcome;
//   fit        `cablefit fit` of the [[fit]]'s experiments: fit.json, fit.h5 and result.json
//              (with several starts, from its start tasks' outcomes: FitFromStarts);
//   bootstrap  replicate b of that fit (fit/bootstrap.h, the same numbers as
//              `cablefit fit --bootstrap N`'s replicate b): result.json with its values;
//   predict    an experiment predicted with the fit's coefficients (as `report --predict`:
//              free clocks scanned, nothing fitted): per history the RMS and largest error;
//   sweep      the case file with the key at one grid value, simulated: summary values.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "campaign/campaign_plan.h"

namespace cablefit {

enum class TaskState { kDone, kRunning, kFailed, kMissing };

const char* TaskStateName(TaskState state);

struct TaskStatus {
  CampaignTask task;
  TaskState state = TaskState::kMissing;
  std::string message;  // a failed task's error
};

// DIR/tasks/<task dir>.
std::string TaskDirectory(const std::string& dir, const CampaignTask& task);

// Runs task `id` of the campaign planned in `dir`, unless it is done (then returns false at
// once). A task whose inputs are not done (a fit's starts; the fit of a bootstrap or
// predict task) runs them first, each under its own lock: one that another process is
// running is waited for, not repeated. Throws InputError
// for an unknown id or changed inputs, and the task's own error (recorded in .failed).
bool RunCampaignTask(const std::string& dir, int id, std::ostream* progress);

std::vector<TaskStatus> CampaignStatus(const std::string& dir);

}  // namespace cablefit
