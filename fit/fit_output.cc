// fit.json, fit.h5 and the printed summary of a fit (see fit_output.h).
#include "fit/fit_output.h"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <sstream>
#include <system_error>

#include "fit/json_number.h"
#include "src/model_sampler.h"
#include "src/atomic_file.h"
#include "src/error.h"
#include "src/integrator_common.h"
#include "src/result_writer.h"
#include "src/sha256.h"
#include "src/simulation.h"
#include "fit/multi_start.h"
#include "src/version.h"

namespace cablefit {
namespace {

using nlohmann::json;


std::string AbsolutePath(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  return ec ? path : absolute.lexically_normal().string();
}

// An input of an experiment as it was fitted, for provenance records.
struct InputFile {
  std::string role;  // "experiment", "case", "table", "data"
  std::string path;  // absolute
  std::optional<std::string> sha256;  // none for a file gone since it was read
};

// The experiment's input files, each once: the experiment file; the case file and its CSV
// tables with the digests of the bytes the case reader parsed (CaseSpec::inputs); the
// data files, read again for their digests.
std::vector<InputFile> InputFiles(const Experiment& e) {
  std::vector<InputFile> files;
  auto add = [&](const std::string& role, const std::string& path, std::optional<std::string> sha256) {
    const std::string absolute = AbsolutePath(path);
    for (const InputFile& f : files)
      if (f.path == absolute) return;
    files.push_back({role, absolute, std::move(sha256)});
  };
  auto digest_of = [](const std::string& path) -> std::optional<std::string> {
    try {
      return Sha256File(path);
    } catch (const IoError&) {  // moved during the fit: no digest, not a lost fit
      return std::nullopt;
    }
  };
  add("experiment", e.path, digest_of(e.path));
  if (!e.spec.inputs.empty()) {
    for (const InputDigest& input : e.spec.inputs) add(input.role, input.path, input.sha256);
  } else if (!e.case_path.empty()) {  // a spec built in code
    add("case", e.case_path, digest_of(e.case_path));
  }
  for (const MeasuredHistory& h : e.histories) add("data", h.file, digest_of(h.file));
  return files;
}

// A history's chi-square test (null numbers where it was not tested: an estimated sigma).
json GoodnessJson(const HistoryGoodness& g) {
  return {{"tested", g.tested},
          {"chi_square", JsonNumber(g.chi_square)},
          {"dof", JsonNumber(g.dof)},
          {"lower_tail", JsonNumber(g.lower_tail)},
          {"upper_tail", JsonNumber(g.upper_tail)},
          {"lag1_autocorrelation", JsonNumber(g.lag1_autocorrelation)}};
}

std::string FitJson(const FitResult& r, const std::vector<Experiment>& experiments, const std::string& command_line,
                    const std::vector<std::vector<InputFile>>& inputs) {
  json doc;
  doc["format"] = "cablefit-fit";
  doc["format_version"] = 1;
  doc["cablefit_version"] = kVersion;
  doc["git_commit"] = kGitCommit;
  doc["command_line"] = command_line;
  doc["created_utc"] = UtcTimestamp();
  json parameters = json::array();
  for (const FittedParameter& p : r.parameters) {
    parameters.push_back({{"name", p.name},
                          {"coefficient", p.coefficient},
                          {"group", p.group},
                          {"experiments", p.experiments},
                          {"unit", p.unit},
                          {"free", p.free},
                          {"identifiable", p.identifiable},
                          {"start", p.start},
                          {"value", p.value},
                          {"std_error", JsonNumber(p.std_error)},
                          {"ci95", {JsonNumber(p.ci95_low), JsonNumber(p.ci95_high)}},
                          {"std_error_autocorrelated", JsonNumber(p.std_error_autocorrelated)},
                          {"ci95_autocorrelated", {JsonNumber(p.ci95_autocorrelated_low), JsonNumber(p.ci95_autocorrelated_high)}},
                          {"ci95_profile", {JsonNumber(p.ci95_profile_low), JsonNumber(p.ci95_profile_high)}},
                          {"std_error_bootstrap", JsonNumber(p.std_error_bootstrap)},
                          {"ci95_bootstrap", {JsonNumber(p.ci95_bootstrap_low), JsonNumber(p.ci95_bootstrap_high)}},
                          {"bounds", {JsonNumber(p.lower), JsonNumber(p.upper)}}});
  }
  doc["parameters"] = parameters;
  json names = json::array();
  for (int i : r.correlation_index) names.push_back(r.parameters[i].name);
  json matrix = json::array();
  for (int a = 0; a < r.correlation.rows(); ++a) {
    json row = json::array();
    for (int b = 0; b < r.correlation.cols(); ++b) row.push_back(JsonNumber(r.correlation(a, b)));
    matrix.push_back(row);
  }
  doc["correlation"] = {{"parameters", names}, {"matrix", matrix}};
  // How ci95 was formed: value +- factor * std_error.
  doc["interval"] = {{"level", 0.95},
                     {"distribution", IsGiven(r.interval_dof) ? "student_t" : "normal"},
                     {"dof", JsonNumber(r.interval_dof)},
                     {"factor", r.interval_factor}};
  // The residuals against the stated noise (fit/goodness_of_fit.h); `passed`: no warning.
  doc["goodness_of_fit"] = {{"samples", r.goodness.samples},
                            {"free_parameters", r.goodness.free_parameters},
                            {"tested_histories", r.goodness.tested_histories},
                            {"chi_square", JsonNumber(r.goodness.chi_square)},
                            {"dof", JsonNumber(r.goodness.dof)},
                            {"lower_tail", JsonNumber(r.goodness.lower_tail)},
                            {"upper_tail", JsonNumber(r.goodness.upper_tail)},
                            {"tail_threshold", kGoodnessTail},
                            {"autocorrelation_threshold", kStrongAutocorrelation},
                            {"passed", r.goodness.Passed()}};
  // Each free time shift as scanned before the local solve (fit/time_shift_scan.h).
  json scans = json::array();
  for (const TimeShiftScan& scan : r.time_shift_scans)
    scans.push_back({{"history", scan.history},
                     {"lower_s", scan.lower_s},
                     {"upper_s", scan.upper_s},
                     {"points", scan.points},
                     {"start_s", scan.start_s},
                     {"best_s", scan.best_s},
                     {"start_cost", JsonNumber(scan.start_cost)},
                     {"best_cost", JsonNumber(scan.best_cost)}});
  doc["time_shift_scans"] = scans;
  // The starts and the distinct minima they reached, the best (the result) first
  // (fit/multi_start.h); each minimum's values by parameter name.
  json minima = json::array();
  for (const LocalMinimum& m : r.minima) {
    json values = json::object();
    for (size_t i = 0; i < m.values.size() && i < r.parameters.size(); ++i) values[r.parameters[i].name] = JsonNumber(m.values[i]);
    minima.push_back({{"negative_log_likelihood", JsonNumber(m.negative_log_likelihood)},
                      {"delta_chi_square", JsonNumber(2 * (m.negative_log_likelihood - r.minima.front().negative_log_likelihood))},
                      {"starts", m.starts},
                      {"converged", m.converged},
                      {"values", values}});
  }
  // The moving-block bootstrap (fit/bootstrap.h); each history's block length is with it.
  doc["bootstrap"] = {{"replicates", r.bootstrap_replicates}, {"failed", r.bootstrap_failed}};
  doc["multi_start"] = {{"starts", r.starts},
                        {"near_tie_delta_chi_square", kNearTieDeltaChiSquare},
                        {"minima", minima}};
  doc["solver"] = {{"initial_cost", r.initial_cost}, {"final_cost", r.final_cost},
                   {"iterations", r.iterations},     {"termination", r.termination},
                   {"converged", r.converged},       {"interrupted", r.interrupted},
                   {"cost_roughness", JsonNumber(r.cost_roughness)},
                   {"stopped_on_roughness", r.stopped_on_roughness},
                   {"wall_time_s", r.wall_time_s}};
  json exps = json::array();
  for (const Experiment& e : experiments) {
    json histories = json::array();
    for (const HistoryFit& h : r.histories) {
      if (h.experiment != e.name) continue;
      histories.push_back({{"label", h.label},
                           {"file", AbsolutePath(h.file)},
                           {"quantity", QuantityName(h.quantity)},
                           {"unit", SiUnit(h.quantity)},
                           {"samples", h.samples},
                           {"sigma", h.sigma},
                           {"sigma_estimated", h.sigma_estimated},
                           {"rms_residual", JsonNumber(h.rms_residual)},
                           {"rms_normalised_residual", JsonNumber(h.rms_normalised_residual)},
                           {"time_shift_s", h.time_shift_s},
                           {"bootstrap_block_length", h.bootstrap_block_length},
                           {"goodness", GoodnessJson(h.goodness)}});
    }
    // The coefficients this experiment was simulated with at the optimum (shared ones
    // repeated per experiment), so that a report can re-run it without the layout.
    json coefficients = json::object();
    const size_t index = static_cast<size_t>(&e - experiments.data());
    if (index < r.coefficients.size()) {
      const Coefficients<double>& c = r.coefficients[index];
      for (int k = 0; k < kNumCoefficients; ++k) coefficients[kCoefficientNames[k]] = c[k];
    }
    // The numerics the model was integrated with at the optimum (ModelCase): with the case
    // file and the coefficients they reproduce the fitted curve (`simulate` of that case).
    json numerics = nullptr;
    if (index < r.model_cases.size()) {
      const CaseSpec& m = r.model_cases[index];
      numerics = {{"integrator", internal::SchemeName(m.numerics.integrator)},
                  {"step_s", JsonNumber(m.numerics.step_s)},
                  {"elements", m.numerics.elements},
                  {"degree", m.numerics.Degree()},
                  {"nodes", m.numerics.elements * m.numerics.Degree() + 1},
                  {"duration_s", m.numerics.duration_s},
                  {"safety", m.numerics.safety},
                  {"rtol", m.numerics.rtol},
                  {"atol", m.numerics.atol},
                  {"smooth_strain_scale", JsonNumber(m.model.smooth_strain_scale)},
                  {"derivatives", e.derivatives.method == DerivativeMethod::kDual ? "dual" : "central_differences"},
                  {"difference_step", e.derivatives.method == DerivativeMethod::kDual
                                          ? json(nullptr)
                                          : json(e.derivatives.relative_step)}};
    }
    // The inputs as they were when fitted, by absolute path and digest: a report made
    // later, or elsewhere, finds them and can tell whether they changed since.
    json files = json::array();
    for (const InputFile& f : inputs[index])
      files.push_back({{"role", f.role}, {"path", f.path}, {"sha256", f.sha256 ? json(*f.sha256) : json(nullptr)}});
    exps.push_back({{"name", e.name},
                    {"path", AbsolutePath(e.path)},
                    {"case_path", AbsolutePath(e.case_path)},
                    {"coefficients", coefficients},
                    {"numerics", numerics},
                    {"histories", histories},
                    {"files", files}});
  }
  doc["experiments"] = exps;
  doc["warnings"] = r.warnings;
  // Invalid UTF-8 (a label or path in another encoding) is replaced, not a failed write.
  return doc.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::vector<std::vector<InputFile>> InputFiles(const std::vector<Experiment>& experiments) {
  std::vector<std::vector<InputFile>> inputs;
  for (const Experiment& e : experiments) inputs.push_back(InputFiles(e));
  return inputs;
}

}  // namespace

void WriteFitOutputs(const std::string& dir, const FitResult& result, const std::vector<Experiment>& experiments,
                     const std::string& command_line) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create output directory '" + dir + "': " + ec.message());
  const std::string json_path = (std::filesystem::path(dir) / "fit.json").string();
  const std::string h5_path = (std::filesystem::path(dir) / "fit.h5").string();
  CheckOutputPath(json_path);
  CheckOutputPath(h5_path);
  // Each experiment's fitted run as the fit integrated it (its model case), and beside it,
  // per history, the model values the final residuals were computed from.
  if (result.model_cases.size() != experiments.size())
    throw std::invalid_argument("WriteFitOutputs: the fit result does not belong to these experiments");
  std::vector<ResultGroup> results;
  for (size_t e = 0; e < experiments.size(); ++e) {
    ResultGroup group{experiments[e].name, Simulate(result.model_cases[e]), {}};
    std::set<std::string> used;  // group names of this experiment's histories
    for (const HistoryFit& h : result.histories) {
      if (h.experiment != experiments[e].name || h.model_value.empty()) continue;
      const MeasuredHistory* measured = nullptr;
      for (const MeasuredHistory& m : experiments[e].histories) measured = m.label == h.label ? &m : measured;
      if (measured == nullptr) continue;
      std::string name = HistoryGroupName(h.label);
      for (int k = 2; !used.insert(name).second; ++k) name = HistoryGroupName(h.label) + " (" + std::to_string(k) + ")";
      const std::string where = "histories/" + name;
      const std::string unit = SiUnit(h.quantity);
      group.extra.push_back({where, "data_time_s", measured->time_s, "s", "measurement time"});
      group.extra.push_back({where, "data_value", measured->value, unit, std::string("measured ") + QuantityName(h.quantity)});
      group.extra.push_back({where, "model_time_s", h.model_time_s, "s", "model time: data time minus the time shift (folded into the steady state's period where the experiment declares one)"});
      group.extra.push_back({where, "model_value", h.model_value, unit,
                             "the model value the final residual (model - data) / sigma was computed from"});
    }
    results.push_back(std::move(group));
  }
  // Every input's digest at the root, as sha256sum lines in one string (each group also
  // has its case's, as an array of lines); computed once for fit.h5 and fit.json.
  const std::vector<std::vector<InputFile>> inputs = InputFiles(experiments);
  std::string lines;
  for (const std::vector<InputFile>& files : inputs)
    for (const InputFile& f : files) {
      if (!f.sha256) continue;  // gone since it was read: fit.json says so (sha256 null)
      const std::string line = *f.sha256 + "  " + f.path + "\n";
      if (lines.find(line) == std::string::npos) lines += line;
    }
  WriteResultsHdf5(results, h5_path, command_line, {{"fit_json", "fit.json"}, {"input_sha256sum", lines}});
  WriteFileAtomically(json_path, FitJson(result, experiments, command_line, inputs));
}

std::string FormatFitSummary(const FitResult& r) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-44s %12s %12s %12s %25s\n", "parameter", "start", "value", "std error",
                "95% interval");
  out << line;
  // Where the residuals are autocorrelated, the table gives the errors that allow for it
  // (marked *): the independent-noise ones, far narrower, follow it for reference.
  bool autocorrelated = false;
  for (const FittedParameter& p : r.parameters) {
    if (!p.free && p.coefficient == "time_shift") continue;
    const bool adjusted = IsGiven(p.std_error_autocorrelated);
    autocorrelated = autocorrelated || adjusted;
    const double std_error = adjusted ? p.std_error_autocorrelated : p.std_error;
    std::string interval = "-";
    if (IsGiven(std_error)) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "[%.5g, %.5g]%s", adjusted ? p.ci95_autocorrelated_low : p.ci95_low,
                    adjusted ? p.ci95_autocorrelated_high : p.ci95_high, adjusted ? "*" : "");
      interval = buffer;
    }
    const std::string status = !p.free ? " (fixed)" : (!p.identifiable ? " (not identifiable)" : "");
    char se[32] = "-";
    if (IsGiven(std_error)) std::snprintf(se, sizeof se, "%.4g%s", std_error, adjusted ? "*" : "");
    const std::string label = p.unit.empty() || p.unit == "1" ? p.name : p.name + " " + p.unit;
    std::snprintf(line, sizeof line, "%-44s %12.6g %12.6g %12s %25s%s\n", label.c_str(), p.start,
                  p.value, se, interval.c_str(), status.c_str());
    out << line;
  }
  if (autocorrelated) {
    out << "  * allowing for the residuals' autocorrelation (each history's sigma inflated by its lag-1 factor);\n"
           "    assuming independent noise instead:\n";
    for (const FittedParameter& p : r.parameters) {
      if (!IsGiven(p.std_error_autocorrelated)) continue;
      std::snprintf(line, sizeof line, "      %s: std error %.4g, 95%% interval [%.5g, %.5g]\n", p.name.c_str(),
                    p.std_error, p.ci95_low, p.ci95_high);
      out << line;
    }
  }
  for (const FittedParameter& p : r.parameters) {
    if (IsGiven(p.ci95_profile_low) || IsGiven(p.ci95_profile_high)) {
      std::snprintf(line, sizeof line, "  %s: profile-likelihood 95%% interval [%.5g, %.5g]\n", p.name.c_str(),
                    p.ci95_profile_low, p.ci95_profile_high);
      out << line;
    }
    if (IsGiven(p.std_error_bootstrap)) {
      std::snprintf(line, sizeof line, "  %s: bootstrap std error %.4g, 95%% interval [%.5g, %.5g] (%d replicates)\n",
                    p.name.c_str(), p.std_error_bootstrap, p.ci95_bootstrap_low, p.ci95_bootstrap_high,
                    r.bootstrap_replicates - r.bootstrap_failed);
      out << line;
    }
  }
  for (const HistoryFit& h : r.histories) {
    std::snprintf(line, sizeof line, "  %s/%s: %d samples, RMS residual %.4g %s (%.3g sigma, sigma %.4g%s)\n",
                  h.experiment.c_str(), h.label.c_str(), h.samples, h.rms_residual, SiUnit(h.quantity),
                  h.rms_normalised_residual, h.sigma, h.sigma_estimated ? " estimated" : "");
    out << line;
  }
  std::snprintf(line, sizeof line, "cost %.6g -> %.6g in %d iterations, %.2f s: %s\n", r.initial_cost, r.final_cost,
                r.iterations, r.wall_time_s, r.termination.c_str());
  out << line;
  if (r.starts > 1) {
    std::snprintf(line, sizeof line, "%d starts reached %zu distinct minima:\n", r.starts, r.minima.size());
    out << line;
    for (const LocalMinimum& m : r.minima) {
      std::string starts;
      for (int k : m.starts) starts += (starts.empty() ? "" : ", ") + std::to_string(k);
      std::snprintf(line, sizeof line, "  2 dL %10.4g  %s%s: start%s %s\n",
                    2 * (m.negative_log_likelihood - r.minima.front().negative_log_likelihood),
                    &m == &r.minima.front() ? "(the result)" : "", m.converged ? "" : " (not converged)",
                    m.starts.size() > 1 ? "s" : "", starts.c_str());
      out << line;
    }
  }
  for (const std::string& w : r.warnings) out << "warning: " << w << '\n';
  return out.str();
}

}  // namespace cablefit
