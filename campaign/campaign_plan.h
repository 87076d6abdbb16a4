// A campaign expanded into numbered independent tasks, and the directory that holds them
// (docs/campaigns.md):
//   DIR/manifest.json   the campaign file and every input with its SHA-256, and the tasks
//   DIR/tasks.tsv       the task list: id, name, kind
//   DIR/slurm.sh        a Slurm job-array script: `sbatch DIR/slurm.sh`, one task per index
//   DIR/parallel.sh     the same with GNU parallel (local cores, or --sshlogin machines)
//   DIR/tasks/          each task's outputs, in a directory of its own (campaign_task.h)
// Task ids run from 1: first the starts of every multi-start fit (one task per start),
// then every fit (which gathers its starts' outcomes), then every sweep point, then the
// bootstrap replicates and predictions, which use a fit's result. A task whose inputs are
// not done runs them first, each under its own task's lock, so tasks may run in any order.
#pragma once

#include <string>
#include <vector>

#include "campaign/campaign_spec.h"

namespace cablefit {

enum class TaskKind { kStart, kFit, kSweep, kBootstrap, kPredict };

struct CampaignTask {
  int id = 0;            // 1-based: the array index
  std::string name;      // "start.payout.3", "fit.payout", "sweep.cd.2", "bootstrap.payout.1", "predict.x.1"
  TaskKind kind = TaskKind::kFit;
  std::string group;     // the [[fit]], [[sweep]] or [[predict]] name
  int index = 0;         // 1-based: start, sweep point, bootstrap replicate, predicted experiment
  std::string fit;       // start, bootstrap and predict: the fit they belong to or use
};

const char* TaskKindName(TaskKind kind);

std::vector<CampaignTask> ExpandTasks(const CampaignSpec& spec);

// "0007-bootstrap.payout.1": the task's directory under DIR/tasks.
std::string TaskDirectoryName(const CampaignTask& task);

struct CampaignInput {
  std::string role;  // "campaign", "experiment", "case", "data"
  std::string path;  // absolute
  std::string sha256;
};

struct CampaignManifest {
  std::string campaign_path;
  std::string name;
  std::vector<CampaignInput> inputs;
  std::vector<CampaignTask> tasks;
};

// The manifest of `spec`: its inputs read and hashed now.
CampaignManifest MakeManifest(const CampaignSpec& spec);

// DIR/manifest.json; InputError naming it if absent or malformed.
CampaignManifest ReadManifest(const std::string& dir);

// InputError unless every input still has its recorded SHA-256 (a task must not run on
// changed inputs: the finished ones would not match).
void CheckInputsUnchanged(const CampaignManifest& manifest, const std::string& dir);

// Writes DIR/manifest.json, DIR/tasks.tsv, DIR/slurm.sh and DIR/parallel.sh (and DIR/tasks, DIR/logs).
// A DIR planned before for the same campaign with the same inputs and tasks is kept (its
// finished tasks stay finished); one with another campaign's manifest, or this campaign's
// with other inputs or tasks, is an InputError naming DIR. `cablefit` is the executable
// the launchers call (absolute).
void PlanCampaign(const CampaignSpec& spec, const std::string& dir, const std::string& cablefit);

}  // namespace cablefit
