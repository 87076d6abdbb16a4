// cablefit campaign plan|run|status|merge: the command line over campaign/ (docs/campaigns.md).
#include <linux/limits.h>
#include <unistd.h>

#include <iostream>
#include <string>

#include "apps/command_line.h"
#include "apps/commands.h"
#include "campaign/campaign_merge.h"
#include "campaign/campaign_plan.h"
#include "campaign/campaign_spec.h"
#include "campaign/campaign_task.h"
#include "src/error.h"

namespace cablefit::app {
namespace {

// The light `cablefit` beside this executable: what the launchers call.
std::string CablefitExecutable() {
  char self[PATH_MAX + 1];
  const ssize_t length = readlink("/proc/self/exe", self, PATH_MAX);
  if (length <= 0) throw IoError("cannot find this executable (/proc/self/exe)");
  self[length] = '\0';
  const std::string path(self);
  return path.substr(0, path.rfind('/') + 1) + "cablefit";
}

// "1-3,5,9": the ids as Slurm's --array list.
std::string ArrayList(const std::vector<int>& ids) {
  std::string list;
  for (size_t i = 0; i < ids.size();) {
    size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!list.empty()) list += ',';
    list += std::to_string(ids[i]);
    if (j > i) list.append("-").append(std::to_string(ids[j]));
    i = j + 1;
  }
  return list;
}

}  // namespace

int RunCampaign(const CampaignOptions& options, const std::string&) {
  if (options.action == "plan") {
    const CampaignSpec spec = ReadCampaignFile(options.campaign_path);
    const std::string dir = !options.dir.empty() ? options.dir : spec.results_dir;
    if (dir.empty())
      throw UsageError("campaign plan: no --out, and " + options.campaign_path + " names no [campaign] results");
    PlanCampaign(spec, dir, CablefitExecutable());
    const size_t tasks = ExpandTasks(spec).size();
    std::cout << "planned " << tasks << " tasks of campaign " << spec.name << " in " << dir << "\n"
              << "  run them:  sbatch " << dir << "/slurm.sh   or   bash " << dir << "/parallel.sh\n"
              << "  then:      cablefit campaign merge " << dir << "\n";
    return kExitOk;
  }
  if (options.action == "run") {
    // No SIGINT/SIGTERM handler here (fit's writes the best parameters so far): a task
    // that is stopped (Ctrl-C, scancel, Slurm's time limit) must end at once and leave
    // nothing that looks finished, so that a resubmission runs it whole.
    if (!options.all && options.task == 0) throw UsageError("campaign run: give --task ID or --all");
    std::vector<int> ids{options.task};
    if (options.all) {
      ids.clear();
      for (const TaskStatus& s : CampaignStatus(options.dir))
        if (s.state != TaskState::kDone) ids.push_back(s.task.id);
    }
    for (int id : ids) {
      const bool ran = RunCampaignTask(options.dir, id, options.quiet ? nullptr : &std::cout);
      if (!options.quiet) std::cout << "task " << id << (ran ? ": done\n" : ": already done\n");
    }
    return kExitOk;
  }
  if (options.action == "status") {
    const std::vector<TaskStatus> states = CampaignStatus(options.dir);
    std::vector<int> resubmit;  // missing or failed: a running task is left to finish
    int counts[4] = {0, 0, 0, 0};
    for (const TaskStatus& s : states) {
      ++counts[static_cast<int>(s.state)];
      if (s.state == TaskState::kMissing || s.state == TaskState::kFailed) resubmit.push_back(s.task.id);
      if (!options.unfinished)
        std::cout << s.task.id << "\t" << TaskStateName(s.state) << "\t" << s.task.name
                  << (s.message.empty() ? "" : "\t" + s.message) << "\n";
    }
    if (options.unfinished) {
      if (!resubmit.empty()) std::cout << ArrayList(resubmit) << "\n";  // nothing at all when none
    } else {
      std::cout << counts[0] << " done, " << counts[1] << " running, " << counts[2] << " failed, " << counts[3]
                << " missing of " << states.size() << "\n";
    }
    return counts[static_cast<int>(TaskState::kDone)] == static_cast<int>(states.size()) ? kExitOk : kExitNumerical;
  }
  if (options.action == "merge") {
    const MergeSummary summary = MergeCampaign(options.dir);
    if (!options.quiet)
      std::cout << "merged " << summary.done << " of " << summary.tasks << " tasks into " << options.dir
                << "/merged (campaign.json, campaign.csv, campaign.h5, index.html)\n";
    for (const TaskStatus& s : summary.unfinished)
      std::cerr << "cablefit: warning: task " << s.task.id << " (" << s.task.name << ") is " << TaskStateName(s.state)
                << (s.message.empty() ? "" : ": " + s.message) << "; the merged results leave it out\n";
    return summary.unfinished.empty() ? kExitOk : kExitNumerical;
  }
  throw UsageError("campaign: no action (plan, run, status or merge)");
}

}  // namespace cablefit::app
