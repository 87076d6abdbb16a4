// Tasks, the manifest and the launchers of a campaign (see campaign_plan.h).
#include "campaign/campaign_plan.h"

#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "fit/experiment.h"
#include "src/atomic_file.h"
#include "src/case_file.h"
#include "src/error.h"
#include "src/sha256.h"

namespace cablefit {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kManifestFormat = "cablefit-campaign-manifest";

const std::map<std::string, TaskKind>& KindsByName() {
  static const std::map<std::string, TaskKind> kinds = {
      {"start", TaskKind::kStart}, {"fit", TaskKind::kFit}, {"sweep", TaskKind::kSweep}, {"bootstrap", TaskKind::kBootstrap}, {"predict", TaskKind::kPredict}};
  return kinds;
}

std::string Absolute(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  return (ec ? fs::path(path) : absolute).lexically_normal().string();
}

// Single quotes for a shell word.
std::string ShellQuoted(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

json TaskJson(const CampaignTask& t) {
  json j = {{"id", t.id}, {"name", t.name}, {"kind", TaskKindName(t.kind)}, {"group", t.group}, {"index", t.index}};
  if (!t.fit.empty()) j["fit"] = t.fit;
  return j;
}

json ManifestJson(const CampaignManifest& m) {
  json inputs = json::array(), tasks = json::array();
  for (const CampaignInput& input : m.inputs)
    inputs.push_back({{"role", input.role}, {"path", input.path}, {"sha256", input.sha256}});
  for (const CampaignTask& t : m.tasks) tasks.push_back(TaskJson(t));
  return {{"format", kManifestFormat}, {"format_version", 1}, {"campaign", m.campaign_path},
          {"name", m.name}, {"inputs", inputs}, {"tasks", tasks}};
}

std::string SlurmScript(const CampaignSpec& spec, const std::string& dir, const std::string& cablefit, int tasks) {
  const std::string d = Absolute(dir);
  return "#!/bin/bash\n"
         "# cablefit campaign " + spec.name + ": one task per array index (written by `cablefit campaign plan`).\n"
         "#   sbatch " + d + "/slurm.sh\n"
         "# A task that is done exits at once, so resubmitting the whole array finishes only what\n"
         "# is missing or failed; to submit just those:\n"
         "#   sbatch --array=$(" + cablefit + " campaign status " + d + " --unfinished) " + d + "/slurm.sh\n"
         "#SBATCH --job-name=cablefit-" + spec.name + "\n"
         "#SBATCH --array=1-" + std::to_string(tasks) + "\n"
         "#SBATCH --ntasks=1\n"
         "#SBATCH --cpus-per-task=" + std::to_string(spec.threads_per_task) + "\n"
         "#SBATCH --mem=" + std::to_string(spec.memory_per_task_mb) + "M\n"
         "#SBATCH --time=" + std::to_string(spec.minutes_per_task) + "\n"
         "#SBATCH --output=" + d + "/logs/slurm-%A_%a.out\n"
         "set -euo pipefail\n"
         "exec " + ShellQuoted(cablefit) + " campaign run " + ShellQuoted(d) + " --task \"$SLURM_ARRAY_TASK_ID\"\n";
}

std::string ParallelScript(const CampaignSpec& spec, const std::string& dir, const std::string& cablefit, int tasks) {
  const std::string d = Absolute(dir);
  return "#!/bin/bash\n"
         "# cablefit campaign " + spec.name + " with GNU parallel (written by `cablefit campaign plan`).\n"
         "#   bash " + d + "/parallel.sh                 # JOBS tasks at a time on this machine (default: cores)\n"
         "#   bash " + d + "/parallel.sh --sshlogin 4/host1,4/host2   # on machines that see " + d + "\n"
         "# Extra arguments go to parallel. Tasks that are done exit at once.\n"
         "set -euo pipefail\n"
         "exec parallel --jobs \"${JOBS:-100%}\" --joblog " + ShellQuoted(d + "/logs/parallel.joblog") +
         " \"$@\" " + ShellQuoted(cablefit) + " campaign run " + ShellQuoted(d) + " --task {} ::: $(seq 1 " +
         std::to_string(tasks) + ")\n";
}

void AddInput(std::vector<CampaignInput>* inputs, std::set<std::string>* seen, const std::string& role,
              const std::string& path) {
  const std::string absolute = Absolute(path);
  if (!seen->insert(absolute).second) return;
  inputs->push_back({role, absolute, Sha256File(absolute)});
}

}  // namespace

const char* TaskKindName(TaskKind kind) {
  switch (kind) {
    case TaskKind::kStart: return "start";
    case TaskKind::kFit: return "fit";
    case TaskKind::kSweep: return "sweep";
    case TaskKind::kBootstrap: return "bootstrap";
    case TaskKind::kPredict: return "predict";
  }
  return "?";
}

std::vector<CampaignTask> ExpandTasks(const CampaignSpec& spec) {
  std::vector<CampaignTask> tasks;
  auto add = [&](TaskKind kind, const std::string& group, int index, const std::string& fit) {
    CampaignTask t;
    t.id = static_cast<int>(tasks.size()) + 1;
    t.kind = kind;
    t.group = group;
    t.index = index;
    t.fit = fit;
    t.name = TaskKindName(kind);
    t.name.append(".").append(group);
    if (kind != TaskKind::kFit) t.name.append(".").append(std::to_string(index));
    tasks.push_back(t);
  };
  for (const CampaignFit& f : spec.fits)
    for (int k = 1; f.starts > 1 && k <= f.starts; ++k) add(TaskKind::kStart, f.name, k, f.name);
  for (const CampaignFit& f : spec.fits) add(TaskKind::kFit, f.name, 0, "");
  for (const CampaignSweep& s : spec.sweeps)
    for (size_t k = 0; k < s.values.size(); ++k) add(TaskKind::kSweep, s.name, static_cast<int>(k) + 1, "");
  for (const CampaignFit& f : spec.fits)
    for (int b = 1; b <= f.bootstrap; ++b) add(TaskKind::kBootstrap, f.name, b, f.name);
  for (const CampaignPrediction& p : spec.predictions)
    for (size_t k = 0; k < p.experiment_paths.size(); ++k) add(TaskKind::kPredict, p.name, static_cast<int>(k) + 1, p.fit);
  return tasks;
}

std::string TaskDirectoryName(const CampaignTask& task) {
  char id[16];
  std::snprintf(id, sizeof id, "%04d", task.id);
  return std::string(id) + "-" + task.name;
}

CampaignManifest MakeManifest(const CampaignSpec& spec) {
  CampaignManifest m;
  m.campaign_path = spec.path;
  m.name = spec.name;
  std::set<std::string> seen;
  AddInput(&m.inputs, &seen, "campaign", spec.path);
  auto add_experiment = [&](const std::string& path) {
    const Experiment e = ReadExperimentFile(path);
    AddInput(&m.inputs, &seen, "experiment", path);
    for (const InputDigest& input : e.spec.inputs) AddInput(&m.inputs, &seen, input.role, input.path);
    for (const MeasuredHistory& h : e.histories) AddInput(&m.inputs, &seen, "data", h.file);
  };
  for (const CampaignFit& f : spec.fits)
    for (const std::string& path : f.experiment_paths) add_experiment(path);
  for (const CampaignPrediction& p : spec.predictions)
    for (const std::string& path : p.experiment_paths) add_experiment(path);
  for (const CampaignSweep& s : spec.sweeps) {
    const CaseSpec c = ReadCaseFile(s.case_path);
    for (const InputDigest& input : c.inputs) AddInput(&m.inputs, &seen, input.role, input.path);
  }
  m.tasks = ExpandTasks(spec);
  return m;
}

CampaignManifest ReadManifest(const std::string& dir) {
  const std::string path = dir + "/manifest.json";
  std::ifstream in(path);
  if (!in) throw InputError(path + ": no campaign manifest here (plan the campaign first: cablefit campaign plan)");
  CampaignManifest m;
  try {
    const json j = json::parse(in);
    if (j.at("format") != kManifestFormat) throw InputError(path + ": not a cablefit campaign manifest");
    m.campaign_path = j.at("campaign").get<std::string>();
    m.name = j.at("name").get<std::string>();
    for (const json& input : j.at("inputs"))
      m.inputs.push_back({input.at("role").get<std::string>(), input.at("path").get<std::string>(),
                          input.at("sha256").get<std::string>()});
    for (const json& t : j.at("tasks")) {
      CampaignTask task;
      task.id = t.at("id").get<int>();
      task.name = t.at("name").get<std::string>();
      const auto kind = KindsByName().find(t.at("kind").get<std::string>());
      if (kind == KindsByName().end()) throw InputError(path + ": task " + task.name + " has an unknown kind");
      task.kind = kind->second;
      task.group = t.at("group").get<std::string>();
      task.index = t.at("index").get<int>();
      task.fit = t.value("fit", "");
      if (task.id != static_cast<int>(m.tasks.size()) + 1) throw InputError(path + ": task ids are not 1, 2, ...");
      m.tasks.push_back(task);
    }
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed campaign manifest: " + e.what());
  }
  return m;
}

void CheckInputsUnchanged(const CampaignManifest& manifest, const std::string& dir) {
  for (const CampaignInput& input : manifest.inputs) {
    std::string now;
    try {
      now = Sha256File(input.path);
    } catch (const std::exception&) {
      throw InputError(dir + "/manifest.json: input " + input.path + " can no longer be read");
    }
    if (now != input.sha256)
      throw InputError(dir + "/manifest.json: input " + input.path + " has changed since the campaign was planned "
                       "(SHA-256 " + input.sha256.substr(0, 12) + "... then, " + now.substr(0, 12) +
                       "... now): its finished tasks would not match; plan it into a new directory");
  }
}

void PlanCampaign(const CampaignSpec& spec, const std::string& dir, const std::string& cablefit) {
  const CampaignManifest manifest = MakeManifest(spec);
  const json wanted = ManifestJson(manifest);
  std::error_code ec;
  if (fs::exists(dir + "/manifest.json", ec)) {
    const CampaignManifest old = ReadManifest(dir);
    if (old.campaign_path != manifest.campaign_path)
      throw InputError(dir + " holds the manifest of another campaign (" + old.campaign_path +
                       "): choose another --out, or remove that directory");
    if (ManifestJson(old) != wanted)
      throw InputError(dir + " was planned for " + manifest.campaign_path + " with other inputs or tasks than now: "
                       "its finished tasks would not match; plan it into a new directory");
  } else if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    throw InputError(dir + " exists and is not a campaign directory (no manifest.json): choose another --out");
  }
  fs::create_directories(dir + "/tasks");
  fs::create_directories(dir + "/logs");
  WriteFileAtomically(dir + "/manifest.json", wanted.dump(2) + "\n");
  std::string list = "id\ttask\tkind\n";  // for people and shell loops; manifest.json is the record
  for (const CampaignTask& t : manifest.tasks)
    list += std::to_string(t.id) + "\t" + t.name + "\t" + TaskKindName(t.kind) + "\n";
  WriteFileAtomically(dir + "/tasks.tsv", list);
  const int tasks = static_cast<int>(manifest.tasks.size());
  WriteFileAtomically(dir + "/slurm.sh", SlurmScript(spec, dir, cablefit, tasks));
  WriteFileAtomically(dir + "/parallel.sh", ParallelScript(spec, dir, cablefit, tasks));
  chmod((dir + "/slurm.sh").c_str(), 0755);
  chmod((dir + "/parallel.sh").c_str(), 0755);
}

}  // namespace cablefit
