// Running one campaign task, and the tasks' states (see campaign_task.h).
#include "campaign/campaign_task.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "fit/bootstrap.h"
#include "fit/experiment.h"
#include "fit/experiment_cost.h"
#include "fit/fit.h"
#include "fit/fit_json.h"
#include "fit/fit_output.h"
#include "fit/fitted_coefficients.h"
#include "fit/json_number.h"
#include "fit/parameter_layout.h"
#include "fit/sigma_estimate.h"
#include "fit/time_shift_scan.h"
#include "src/atomic_file.h"
#include "src/case_file.h"
#include "src/error.h"
#include "src/simulation.h"

namespace cablefit {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// An exclusive flock on a task's lock file for as long as this lives (waits for another
// process that holds it).
class TaskLock {
 public:
  explicit TaskLock(const std::string& path) {
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError("cannot open lock file " + path + ": " + std::strerror(errno));
    int status;
    do status = flock(fd_, LOCK_EX);
    while (status != 0 && errno == EINTR);
    if (status != 0) {
      const int error = errno;
      close(fd_);
      throw IoError("cannot lock " + path + ": " + std::strerror(error));
    }
  }
  ~TaskLock() { close(fd_); }  // releases the lock
  TaskLock(const TaskLock&) = delete;
  TaskLock& operator=(const TaskLock&) = delete;

 private:
  int fd_ = -1;
};

// Whether another process holds the task's lock (runs it), probed read-only so that a
// read-only copy of a campaign directory can be inspected.
bool LockedByAnother(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // never run, or not here
  int status;
  do status = flock(fd, LOCK_SH | LOCK_NB);
  while (status != 0 && errno == EINTR);
  const bool locked = status != 0 && errno == EWOULDBLOCK;
  close(fd);
  return locked;
}

std::string LockPath(const std::string& dir, const CampaignTask& t) { return TaskDirectory(dir, t) + ".lock"; }
std::string FailedPath(const std::string& dir, const CampaignTask& t) { return TaskDirectory(dir, t) + ".failed"; }
bool IsDone(const std::string& dir, const CampaignTask& t) {
  std::error_code ec;
  return fs::is_regular_file(TaskDirectory(dir, t) + "/result.json", ec);
}

const CampaignFit& FitOf(const CampaignSpec& spec, const std::string& name) {
  for (const CampaignFit& f : spec.fits)
    if (f.name == name) return f;
  throw InputError(spec.path + ": no [[fit]] named " + name);
}

std::vector<Experiment> ReadExperiments(const std::vector<std::string>& paths) {
  std::vector<Experiment> experiments;
  for (const std::string& path : paths) experiments.push_back(ReadExperimentFile(path));
  return experiments;
}

// The fit's settings, as `cablefit fit` makes them from the [[fit]] table.
FitSettings SettingsOf(const CampaignSpec& spec, const CampaignFit& f, const std::vector<Experiment>& experiments) {
  FitSettings settings;
  if (f.free.empty()) {
    settings.free = DefaultFreeSet(experiments, FitSettings{}.free);
  } else {
    settings.free.fill(false);
    for (const std::string& name : f.free)
      for (int k = 0; k < kNumCoefficients; ++k)
        if (name == kCoefficientNames[k]) settings.free[k] = true;
  }
  settings.starts = f.starts;
  settings.max_iterations = f.max_iterations;
  settings.threads = spec.threads_per_task;
  return settings;
}


json FitResultJson(const FitResult& r) {
  json parameters = json::array();
  for (const FittedParameter& p : r.parameters)
    parameters.push_back({{"name", p.name}, {"coefficient", p.coefficient}, {"unit", p.unit}, {"free", p.free},
                          {"identifiable", p.identifiable}, {"value", JsonNumber(p.value)},
                          {"std_error", JsonNumber(p.std_error)}, {"ci95_low", JsonNumber(p.ci95_low)},
                          {"ci95_high", JsonNumber(p.ci95_high)},
                          {"std_error_autocorrelated", JsonNumber(p.std_error_autocorrelated)}});
  return {{"converged", r.converged}, {"interrupted", r.interrupted}, {"final_cost", JsonNumber(r.final_cost)},
          {"iterations", r.iterations}, {"distinct_minima", r.minima.size()}, {"parameters", parameters},
          {"warnings", r.warnings}};
}

// The model values of each history of `experiment` at `blocks`, the cost's parameter
// blocks (the seven coefficients, then each clock's shift; physical), by the fit's own cost
// with unit scales (a prediction's model values).
std::vector<std::vector<double>> ModelValuesAt(const Experiment& experiment, const std::vector<double>& blocks) {
  std::vector<double> sigma;
  for (const MeasuredHistory& h : experiment.histories) sigma.push_back(IsGiven(h.sigma) ? h.sigma : 1.0);
  const ExperimentCost cost(experiment, sigma);
  std::vector<const double*> pointers;
  for (const double& v : blocks) pointers.push_back(&v);
  std::vector<SampleRequest> requests;
  std::vector<double> model;
  if (!cost.ModelValues(pointers.data(), &requests, &model))
    throw NumericalError(experiment.name + ": the model cannot be evaluated at the fit's optimum: " + cost.last_error());
  std::vector<std::vector<double>> per_history;
  for (size_t h = 0; h < experiment.histories.size(); ++h) {
    const auto first = model.begin() + cost.offset(static_cast<int>(h));
    per_history.emplace_back(first, first + static_cast<std::ptrdiff_t>(experiment.histories[h].time_s.size()));
  }
  return per_history;
}

json StartOutcomeJson(const StartOutcome& o) {
  json values = json::array();
  for (double v : o.values) values.push_back(JsonNumber(v));
  return {{"failure", o.failure}, {"converged", o.converged}, {"iterations", o.iterations},
          {"negative_log_likelihood", JsonNumber(o.negative_log_likelihood)}, {"values", values}};
}

// A start task's outcome back (a non-finite L, written as null, is +inf).
StartOutcome ReadStartOutcome(const std::string& path) {
  std::ifstream in(path);
  StartOutcome o;
  try {
    const json r = json::parse(in).at("result");
    o.failure = r.at("failure").get<std::string>();
    o.converged = r.at("converged").get<bool>();
    o.iterations = r.at("iterations").get<int>();
    const json& l = r.at("negative_log_likelihood");
    o.negative_log_likelihood = l.is_number() ? l.get<double>() : std::numeric_limits<double>::infinity();
    for (const json& v : r.at("values")) o.values.push_back(v.is_number() ? v.get<double>() : kNotGiven);
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed start outcome: " + e.what());
  }
  return o;
}

json RunStartTask(const CampaignSpec& spec, const CampaignTask& task) {
  const CampaignFit& f = FitOf(spec, task.fit);
  const std::vector<Experiment> experiments = ReadExperiments(f.experiment_paths);
  return StartOutcomeJson(SolveStart(experiments, SettingsOf(spec, f, experiments), task.index - 1));
}

// outcomes: a multi-start fit's, from its start tasks (empty: one start, solved here).
json RunFitTask(const CampaignSpec& spec, const CampaignTask& task, const std::vector<StartOutcome>& outcomes,
                const std::string& out, std::ostream* progress) {
  const CampaignFit& f = FitOf(spec, task.group);
  const std::vector<Experiment> experiments = ReadExperiments(f.experiment_paths);
  FitSettings settings = SettingsOf(spec, f, experiments);
  settings.progress = progress;
  const FitResult result =
      outcomes.empty() ? Fit(experiments, settings) : FitFromStarts(experiments, settings, outcomes);
  WriteFitOutputs(out, result, experiments, "cablefit campaign run (task " + task.name + ")");
  // The model values the final residuals were computed from, for the bootstrap tasks: a
  // double simulation at the optimum agrees with them (the Jets' values) only to ~1e-12.
  json model = json::array();
  for (const HistoryFit& h : result.histories)
    model.push_back({{"experiment", h.experiment}, {"label", h.label}, {"model_value", h.model_value}});
  WriteFileAtomically(out + "/model_values.json", json{{"histories", model}}.dump() + "\n");
  return FitResultJson(result);
}

// The fit task's model values (model_values.json), per experiment and history.
std::vector<std::vector<std::vector<double>>> RecordedModelValues(const std::string& fit_dir,
                                                                  const std::vector<Experiment>& experiments) {
  const std::string path = fit_dir + "/model_values.json";
  std::ifstream in(path);
  std::vector<std::vector<std::vector<double>>> model(experiments.size());
  try {
    const json histories = json::parse(in).at("histories");
    size_t k = 0;
    for (size_t e = 0; e < experiments.size(); ++e)
      for (const MeasuredHistory& h : experiments[e].histories) {
        const json& entry = histories.at(k++);
        if (entry.at("experiment") != experiments[e].name || entry.at("label") != h.label)
          throw InputError(path + ": history " + std::to_string(k) + " is not " + experiments[e].name + "/" + h.label);
        model[e].push_back(entry.at("model_value").get<std::vector<double>>());
        if (model[e].back().empty())
          throw NumericalError("the fit's model could not be evaluated at its optimum (" + experiments[e].name +
                               "): there is nothing to resample");
        if (model[e].back().size() != h.value.size())
          throw InputError(path + ": " + experiments[e].name + "/" + h.label + " has " +
                           std::to_string(model[e].back().size()) + " model values for " +
                           std::to_string(h.value.size()) + " samples");
      }
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed: " + e.what());
  }
  return model;
}

json RunBootstrapTask(const CampaignSpec& spec, const CampaignTask& task, const FitRecord& record,
                      const std::string& fit_dir) {
  const CampaignFit& f = FitOf(spec, task.fit);
  const std::vector<Experiment> read = ReadExperiments(f.experiment_paths);
  const FitSettings settings = SettingsOf(spec, f, read);
  const std::vector<Experiment> experiments = ExperimentsAsFitted(read, settings);
  const Layout layout = MakeLayout(experiments, settings);
  if (record.parameters.size() != layout.parameters.size())
    throw InputError(record.path + ": " + std::to_string(record.parameters.size()) + " parameters, where the fit " +
                     task.fit + " has " + std::to_string(layout.parameters.size()));
  std::vector<double> values;
  for (size_t i = 0; i < layout.parameters.size(); ++i) {
    if (record.parameters[i].name != layout.parameters[i].Name())
      throw InputError(record.path + ": parameter " + std::to_string(i + 1) + " is " + record.parameters[i].name +
                       ", not " + layout.parameters[i].Name());
    values.push_back(record.parameters[i].value);
  }
  const std::vector<std::vector<std::vector<double>>> model = RecordedModelValues(fit_dir, experiments);
  std::vector<std::vector<double>> rho;
  for (size_t e = 0; e < experiments.size(); ++e) {
    rho.emplace_back();
    for (size_t h = 0; h < experiments[e].histories.size(); ++h) {
      const RecordedHistory* recorded = e < record.experiments.size() && h < record.experiments[e].histories.size()
                                            ? &record.experiments[e].histories[h]
                                            : nullptr;
      rho.back().push_back(recorded != nullptr && recorded->goodness ? recorded->goodness->lag1_autocorrelation
                                                                     : kNotGiven);
    }
  }
  const BootstrapSetup setup = PrepareBootstrap(experiments, layout, values, model, rho, settings);
  const std::vector<double> fitted = FitBootstrapReplicate(setup, static_cast<size_t>(task.index - 1));
  json names = json::array(), fitted_values = json::array(), free = json::array();
  for (size_t i = 0; i < layout.parameters.size(); ++i) {
    names.push_back(layout.parameters[i].Name());
    free.push_back(layout.parameters[i].free);
    fitted_values.push_back(fitted.empty() ? json(nullptr) : JsonNumber(fitted[i]));
  }
  return {{"fit", task.fit}, {"replicate", task.index}, {"converged", !fitted.empty()}, {"parameters", names},
          {"free", free}, {"values", fitted_values}};
}

json RunPredictTask(const CampaignSpec& spec, const CampaignTask& task, const FitRecord& record) {
  const CampaignPrediction* prediction = nullptr;
  for (const CampaignPrediction& p : spec.predictions)
    if (p.name == task.group) prediction = &p;
  if (prediction == nullptr) throw InputError(spec.path + ": no [[predict]] named " + task.group);
  Experiment experiment = ReadExperimentFile(prediction->experiment_paths.at(static_cast<size_t>(task.index - 1)));
  const std::vector<std::string> applied =
      ApplyFittedCoefficients(record, {experiment.cable_group, experiment.sphere_group}, &experiment.spec);
  // As `report --predict` (apps/report_builder.cc): the case's coefficients after the fit's,
  // each clock's shift as given, a free one scanned over its range.
  std::vector<double> blocks;
  for (int k = 0; k < kNumCoefficients; ++k) blocks.push_back(CoefficientOf(experiment.spec, k));
  const std::vector<int> clocks = HistoryClocks(experiment.histories);
  blocks.resize(kNumCoefficients + *std::max_element(clocks.begin(), clocks.end()) + 1, 0.0);
  bool any_free = false;
  for (size_t h = 0; h < experiment.histories.size(); ++h) {
    blocks[kNumCoefficients + clocks[h]] = experiment.histories[h].time_shift_s;
    any_free = any_free || experiment.histories[h].fit_time_shift;
  }
  if (any_free) {
    const std::vector<Experiment> one{experiment};
    FitSettings fixed;
    fixed.free.fill(false);
    Layout layout = MakeLayout(one, fixed);
    ScanTimeShifts(one, StartingSigmas(one, layout), &layout, nullptr);
    for (size_t h = 0; h < experiment.histories.size(); ++h)
      if (experiment.histories[h].fit_time_shift)
        blocks[kNumCoefficients + clocks[h]] = layout.parameters[layout.blocks[0][kNumCoefficients + clocks[h]]].start;
  }
  const std::vector<std::vector<double>> model = ModelValuesAt(experiment, blocks);
  json histories = json::array();
  for (size_t h = 0; h < experiment.histories.size(); ++h) {
    const MeasuredHistory& history = experiment.histories[h];
    double ss = 0.0, largest = 0.0;
    for (size_t i = 0; i < history.value.size(); ++i) {
      const double error = model[h][i] - history.value[i];
      ss += error * error;
      largest = std::max(largest, std::fabs(error));
    }
    const double rms = std::sqrt(ss / static_cast<double>(history.value.size()));
    histories.push_back({{"label", history.label}, {"unit", SiUnit(history.quantity)}, {"samples", history.value.size()},
                         {"rms_error", JsonNumber(rms)}, {"max_abs_error", JsonNumber(largest)},
                         {"rms_over_sigma", JsonNumber(IsGiven(history.sigma) ? rms / history.sigma : kNotGiven)},
                         {"time_shift_s", JsonNumber(blocks[kNumCoefficients + clocks[h]])}});
  }
  return {{"fit", task.fit}, {"experiment", experiment.name}, {"coefficients_applied", applied},
          {"histories", histories}};
}

json RunSweepTask(const CampaignSpec& spec, const CampaignTask& task) {
  const CampaignSweep* sweep = nullptr;
  for (const CampaignSweep& s : spec.sweeps)
    if (s.name == task.group) sweep = &s;
  if (sweep == nullptr) throw InputError(spec.path + ": no [[sweep]] named " + task.group);
  const double value = sweep->values.at(static_cast<size_t>(task.index - 1));
  const std::string where = spec.path + ": sweep " + sweep->name;
  const SimulationResult r = Simulate(ParseCaseText(CaseTextWithValue(sweep->case_path, sweep->key, value, where),
                                                    sweep->case_path));
  auto largest = [](const std::vector<double>& v) { return v.empty() ? kNotGiven : *std::max_element(v.begin(), v.end()); };
  auto smallest = [](const std::vector<double>& v) { return v.empty() ? kNotGiven : *std::min_element(v.begin(), v.end()); };
  auto last = [](const std::vector<double>& v) { return v.empty() ? kNotGiven : v.back(); };
  // Each summary as [name, value, unit], in a fixed order (the merged table's rows).
  const json summary = json::array({
      {"top_tension_max", JsonNumber(largest(r.top_tension_N)), "N"},
      {"top_tension_min", JsonNumber(smallest(r.top_tension_N)), "N"},
      {"top_tension_final", JsonNumber(last(r.top_tension_N)), "N"},
      {"min_tension_min", JsonNumber(smallest(r.min_tension_N)), "N"},
      {"end_x_final", JsonNumber(last(r.sphere_x_m)), "m"},
      {"end_y_final", JsonNumber(last(r.sphere_y_m)), "m"},
      {"stretched_length_final", JsonNumber(last(r.stretched_length_m)), "m"},
      {"slack_time", JsonNumber(r.slack_time_s), "s"},
  });
  return {{"key", sweep->key}, {"value", value}, {"summary", summary}, {"warnings", r.warnings}};
}

const CampaignTask& TaskById(const CampaignManifest& m, int id, const std::string& dir) {
  if (id < 1 || id > static_cast<int>(m.tasks.size()))
    throw InputError(dir + ": no task " + std::to_string(id) + " (the campaign has tasks 1 to " +
                     std::to_string(m.tasks.size()) + ")");
  return m.tasks[static_cast<size_t>(id - 1)];
}

bool RunTask(const std::string& dir, const CampaignManifest& manifest, const CampaignSpec& spec, const CampaignTask& task,
             std::ostream* progress);

// The task's .failed marker, with its message; a failure to write it must not hide the
// task's own error.
void RecordFailure(const std::string& dir, const CampaignTask& task, const std::string& message) {
  try {
    WriteFileAtomically(FailedPath(dir, task), message + "\n");
  } catch (const std::exception&) {
  }
}

bool RunTask(const std::string& dir, const CampaignManifest& manifest, const CampaignSpec& spec, const CampaignTask& task,
             std::ostream* progress) {
  if (IsDone(dir, task)) return false;
  // The tasks this one uses, done first, before this task's lock (never two locks at once).
  // An input that failed (and is not being rerun) is not run again for every task that
  // needs it: this one fails at once and says which to rerun.
  FitRecord record;
  std::string fit_dir;
  std::vector<StartOutcome> outcomes;  // a multi-start fit's, from its start tasks
  try {
    for (const CampaignTask& t : manifest.tasks) {
      const bool input = (t.kind == TaskKind::kStart && task.kind == TaskKind::kFit && t.fit == task.group) ||
                         (t.kind == TaskKind::kFit && (task.kind == TaskKind::kBootstrap || task.kind == TaskKind::kPredict) &&
                          t.group == task.fit);
      if (!input) continue;
      std::error_code ec;
      if (!IsDone(dir, t) && fs::exists(FailedPath(dir, t), ec) && !LockedByAnother(LockPath(dir, t))) {
        std::ifstream in(FailedPath(dir, t));
        std::string message;
        std::getline(in, message);
        throw NumericalError("task " + std::to_string(t.id) + " (" + t.name + "), which this one uses, failed: " +
                             message + "; rerun it first: cablefit campaign run " + dir + " --task " +
                             std::to_string(t.id));
      }
      if (RunTask(dir, manifest, spec, t, progress) && progress != nullptr)
        *progress << "ran task " << t.id << " (" << t.name << ") first: this one uses it\n";
      if (t.kind == TaskKind::kStart) outcomes.push_back(ReadStartOutcome(TaskDirectory(dir, t) + "/result.json"));
      if (t.kind == TaskKind::kFit) {
        fit_dir = TaskDirectory(dir, t);
        record = ReadFitJson(fit_dir + "/fit.json");
      }
    }
  } catch (const std::exception& e) {
    RecordFailure(dir, task, e.what());
    throw;
  }
  const TaskLock lock(LockPath(dir, task));
  if (IsDone(dir, task)) return false;  // another process finished it meanwhile
  const fs::path final_dir = TaskDirectory(dir, task);
  // (Appended, not "." + name: GCC 12's -Wrestrict misfires on the latter.)
  std::string stale_prefix(".");
  stale_prefix.append(final_dir.filename().string()).append(".tmp.");
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(final_dir.parent_path()))
    if (entry.path().filename().string().rfind(stale_prefix, 0) == 0) fs::remove_all(entry.path(), ec);  // killed runs'
  const fs::path temporary = final_dir.parent_path() / (stale_prefix + std::to_string(getpid()));
  fs::create_directories(temporary);
  try {
    json result;
    switch (task.kind) {
      case TaskKind::kStart: result = RunStartTask(spec, task); break;
      case TaskKind::kFit: result = RunFitTask(spec, task, outcomes, temporary.string(), progress); break;
      case TaskKind::kBootstrap: result = RunBootstrapTask(spec, task, record, fit_dir); break;
      case TaskKind::kPredict: result = RunPredictTask(spec, task, record); break;
      case TaskKind::kSweep: result = RunSweepTask(spec, task); break;
    }
    const json document = {{"task", task.name}, {"id", task.id}, {"kind", TaskKindName(task.kind)},
                           {"group", task.group}, {"index", task.index}, {"result", result}};
    WriteFileAtomically((temporary / "result.json").string(), document.dump(2) + "\n");
    fs::rename(temporary, final_dir, ec);
    if (ec) {
      // Done meanwhile by a process whose lock this one could not see (a file system
      // without shared locks): the same bytes, so this copy is dropped.
      if (!IsDone(dir, task)) throw fs::filesystem_error("cannot rename", temporary, final_dir, ec);
      fs::remove_all(temporary, ec);
    }
    fs::remove(FailedPath(dir, task), ec);
  } catch (const std::exception& e) {
    fs::remove_all(temporary, ec);
    RecordFailure(dir, task, e.what());
    throw;
  }
  return true;
}

}  // namespace

const char* TaskStateName(TaskState state) {
  switch (state) {
    case TaskState::kDone: return "done";
    case TaskState::kRunning: return "running";
    case TaskState::kFailed: return "failed";
    case TaskState::kMissing: return "missing";
  }
  return "?";
}

std::string TaskDirectory(const std::string& dir, const CampaignTask& task) {
  return dir + "/tasks/" + TaskDirectoryName(task);
}

bool RunCampaignTask(const std::string& dir, int id, std::ostream* progress) {
  const CampaignManifest manifest = ReadManifest(dir);
  const CampaignTask& task = TaskById(manifest, id, dir);
  if (IsDone(dir, task)) return false;
  CheckInputsUnchanged(manifest, dir);
  const CampaignSpec spec = ReadCampaignFile(manifest.campaign_path, /*read_inputs=*/false);
  const std::vector<CampaignTask> expected = ExpandTasks(spec);
  bool same = expected.size() == manifest.tasks.size();
  for (size_t i = 0; same && i < expected.size(); ++i) {
    const CampaignTask &a = expected[i], &b = manifest.tasks[i];
    same = a.id == b.id && a.name == b.name && a.kind == b.kind && a.group == b.group && a.index == b.index && a.fit == b.fit;
  }
  if (!same)
    throw InputError(dir + "/manifest.json: its tasks are not those of " + manifest.campaign_path +
                     " (edited by hand, or planned by another version?): plan the campaign into a new directory");
  return RunTask(dir, manifest, spec, task, progress);
}

std::vector<TaskStatus> CampaignStatus(const std::string& dir) {
  const CampaignManifest manifest = ReadManifest(dir);
  std::vector<TaskStatus> states;
  for (const CampaignTask& t : manifest.tasks) {
    TaskStatus s;
    s.task = t;
    std::error_code ec;
    if (IsDone(dir, t)) {
      s.state = TaskState::kDone;
    } else if (LockedByAnother(LockPath(dir, t))) {
      s.state = IsDone(dir, t) ? TaskState::kDone : TaskState::kRunning;  // it may have finished meanwhile
    } else if (fs::exists(FailedPath(dir, t), ec)) {
      s.state = TaskState::kFailed;
      std::ifstream in(FailedPath(dir, t));
      std::getline(in, s.message);
    } else {
      s.state = TaskState::kMissing;
    }
    states.push_back(s);
  }
  return states;
}

}  // namespace cablefit
