// ReadFitJson (fit_json.h): fit.json -> FitRecord, every field checked, every error
// naming the file and the field ("<file>: experiment X: coefficients: 'CD' must be a
// finite number").
#include "fit/fit_json.h"

#include "fit/coefficient_table.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>
#include <utility>

#include "src/case_checks.h"
#include "src/collocation.h"
#include "src/enum_names.h"
#include "src/error.h"
#include "src/spectral_mesh.h"

namespace cablefit {
namespace {

using nlohmann::json;

bool Has(const json& j, const char* key) { return j.is_object() && j.contains(key); }

const json& Field(const json& j, const char* key, const std::string& where) {
  if (!Has(j, key)) throw InputError(where + ": missing '" + key + "'");
  return j[key];
}
std::string String(const json& j, const char* key, const std::string& where) {
  const json& v = Field(j, key, where);
  if (!v.is_string()) throw InputError(where + ": '" + key + "' must be a string");
  return v.get<std::string>();
}
bool Bool(const json& j, const char* key, const std::string& where) {
  const json& v = Field(j, key, where);
  if (!v.is_boolean()) throw InputError(where + ": '" + key + "' must be true or false");
  return v.get<bool>();
}
int Count(const json& j, const char* key, const std::string& where) {
  const json& v = Field(j, key, where);
  if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 1000000000)
    throw InputError(where + ": '" + key + "' must be a count (a non-negative integer)");
  return static_cast<int>(v.get<long long>());
}
// The fields the report never needed, and those of later versions: absent is no value.
std::string OptionalString(const json& j, const char* key, const std::string& where) {
  return Has(j, key) ? String(j, key, where) : std::string();
}
std::optional<bool> OptionalBool(const json& j, const char* key, const std::string& where) {
  return Has(j, key) ? std::optional<bool>(Bool(j, key, where)) : std::nullopt;
}
std::optional<int> OptionalCount(const json& j, const char* key, const std::string& where) {
  return Has(j, key) ? std::optional<int>(Count(j, key, where)) : std::nullopt;
}
// A number, or NaN where fit.json wrote null (a value it could not give) or left it out.
double OptionalNumber(const json& j, const char* key, const std::string& where) {
  if (!Has(j, key) || j[key].is_null()) return kNotGiven;
  if (!j[key].is_number()) throw InputError(where + ": '" + key + "' must be a number or null");
  return j[key].get<double>();
}
double FiniteNumber(const json& j, const char* key, const std::string& where) {
  const double x = OptionalNumber(j, key, where);
  if (!std::isfinite(x)) throw InputError(where + ": '" + key + "' must be a finite number");
  return x;
}
// The four numbers of a chi-square test (fit/goodness_of_fit.h), null where not tested.
void ReadChiSquareTest(const json& j, const std::string& where, double* chi_square, double* dof, double* lower_tail,
                       double* upper_tail) {
  *chi_square = OptionalNumber(j, "chi_square", where);
  *dof = OptionalNumber(j, "dof", where);
  *lower_tail = OptionalNumber(j, "lower_tail", where);
  *upper_tail = OptionalNumber(j, "upper_tail", where);
}

// j[key] if present (and not null), else nullptr; an InputError if it is not an object.
const json* OptionalObject(const json& j, const char* key, const std::string& where) {
  if (!Has(j, key) || j[key].is_null()) return nullptr;
  if (!j[key].is_object()) throw InputError(where + ": '" + key + "' must be an object");
  return &j[key];
}

const json& Array(const json& j, const char* key, const std::string& where) {
  const json& v = Field(j, key, where);
  if (!v.is_array()) throw InputError(where + ": '" + key + "' must be an array");
  return v;
}
std::vector<std::string> Strings(const json& j, const char* key, const std::string& where) {
  std::vector<std::string> out;
  for (const json& v : Array(j, key, where)) {
    if (!v.is_string()) throw InputError(where + ": '" + key + "' must hold strings");
    out.push_back(v.get<std::string>());
  }
  return out;
}
// [low, high] of numbers or nulls (ci95, bounds); NaN, NaN if absent.
std::pair<double, double> NumberPair(const json& j, const char* key, const std::string& where) {
  if (!Has(j, key)) return {kNotGiven, kNotGiven};
  const json& v = j[key];
  auto entry = [](const json& x) { return x.is_number() || x.is_null(); };
  if (!v.is_array() || v.size() != 2 || !entry(v[0]) || !entry(v[1]))
    throw InputError(where + ": '" + key + "' must be [low, high] (numbers or null)");
  auto number = [](const json& x) { return x.is_number() ? x.get<double>() : kNotGiven; };
  return {number(v[0]), number(v[1])};
}

json ParseFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read (is it a `cablefit fit` output directory?)");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

FittedParameter ReadParameter(const json& p, const std::string& path) {
  const std::string where = path + ": parameter";
  FittedParameter c;
  c.name = String(p, "name", where);
  const std::string here = where + " " + c.name;
  c.coefficient = String(p, "coefficient", where);
  c.group = String(p, "group", where);
  c.experiments = Strings(p, "experiments", where);
  c.unit = String(p, "unit", where);
  c.free = Bool(p, "free", where);
  c.identifiable = Bool(p, "identifiable", where);
  c.start = OptionalNumber(p, "start", where);
  c.value = OptionalNumber(p, "value", where);
  c.std_error = OptionalNumber(p, "std_error", where);
  std::tie(c.ci95_low, c.ci95_high) = NumberPair(p, "ci95", here);
  c.std_error_autocorrelated = OptionalNumber(p, "std_error_autocorrelated", where);
  std::tie(c.ci95_autocorrelated_low, c.ci95_autocorrelated_high) = NumberPair(p, "ci95_autocorrelated", here);
  std::tie(c.ci95_profile_low, c.ci95_profile_high) = NumberPair(p, "ci95_profile", here);
  c.std_error_bootstrap = OptionalNumber(p, "std_error_bootstrap", where);
  std::tie(c.ci95_bootstrap_low, c.ci95_bootstrap_high) = NumberPair(p, "ci95_bootstrap", here);
  std::tie(c.lower, c.upper) = NumberPair(p, "bounds", here);
  return c;
}

void ReadCorrelation(const json& doc, const std::string& path, FitRecord* record) {
  if (!Has(doc, "correlation")) return;
  const std::string at = path + ": correlation";
  const json& correlation = doc["correlation"];
  record->correlation_names = Strings(correlation, "parameters", at);
  const size_t n = record->correlation_names.size();
  const json& matrix = Array(correlation, "matrix", at);
  if (matrix.size() != n)
    throw InputError(at + ": the matrix has " + std::to_string(matrix.size()) + " rows for " +
                     std::to_string(n) + " parameters");
  for (const json& row : matrix) {
    if (!row.is_array() || row.size() != n)
      throw InputError(at + ": every row of the matrix must have " + std::to_string(n) + " entries");
    std::vector<double> r;
    for (const json& v : row) {
      if (!v.is_number() && !v.is_null()) throw InputError(at + ": matrix entries must be numbers or null");
      r.push_back(v.is_number() ? v.get<double>() : kNotGiven);
    }
    record->correlation.push_back(std::move(r));
  }
}

RecordedNumerics ReadNumerics(const json& n, const std::string& at) {
  RecordedNumerics numerics;
  const std::string integrator = String(n, "integrator", at);
  const std::optional<IntegratorKind> kind = ParseName(kIntegratorNames, integrator);
  if (!kind) throw InputError(at + ".integrator = \"" + Excerpt(integrator) + "\": not an integrator");
  numerics.integrator = *kind;
  numerics.step_s = OptionalNumber(n, "step_s", at);
  numerics.elements = Count(n, "elements", at);
  numerics.degree = Count(n, "degree", at);
  // Checked here, before a report builds a mesh of it (nodes follows from the two).
  if (numerics.elements < 1 || numerics.elements > kMaxMeshNodes - 1 || numerics.degree < kMinNodes - 1 ||
      numerics.degree > kMaxNodes - 1)
    throw InputError(at + ": elements = " + std::to_string(numerics.elements) +
                     ", degree = " + std::to_string(numerics.degree) + " is not a mesh cablefit makes");
  numerics.duration_s = OptionalNumber(n, "duration_s", at);
  numerics.safety = FiniteNumber(n, "safety", at);
  numerics.rtol = FiniteNumber(n, "rtol", at);
  numerics.atol = FiniteNumber(n, "atol", at);
  numerics.smooth_strain_scale = OptionalNumber(n, "smooth_strain_scale", at);
  // In the ranges a case file's numerics take (src/case_checks.h): a report builds its
  // model case from these, and a damaged value must be named here, not as the case's.
  // (fit.json's key, the case file's rule, the value)
  const std::tuple<const char*, const char*, double> ranged[] = {
      {"step_s", "numerics.step_s", numerics.step_s},
      {"duration_s", "numerics.duration_s", numerics.duration_s},
      {"safety", "numerics.safety", numerics.safety},
      {"rtol", "numerics.rtol", numerics.rtol},
      {"atol", "numerics.atol", numerics.atol},
      {"smooth_strain_scale", "model.smooth_strain_scale", numerics.smooth_strain_scale}};
  for (const auto& [key, rule, value] : ranged) {
    if (!IsGiven(value)) continue;  // step_s, duration_s, smooth_strain_scale: null when not recorded
    const std::string problem = RangeProblem(key, value, CaseNumberRange(rule));
    if (!problem.empty()) throw InputError(at + "." + key + " = " + FormatNumber(value) + ": " + problem);
  }
  return numerics;
}

RecordedHistory ReadHistory(const json& h, const std::string& at) {
  RecordedHistory history;
  history.label = String(h, "label", at);
  history.file = OptionalString(h, "file", at);
  if (Has(h, "quantity")) {
    const std::string quantity = String(h, "quantity", at);
    history.quantity = ParseName(kQuantityNames, quantity);
    if (!history.quantity)
      throw InputError(at + ": 'quantity' = \"" + Excerpt(quantity) + "\" is not a measured quantity");
  }
  history.unit = OptionalString(h, "unit", at);
  history.samples = OptionalCount(h, "samples", at);
  history.sigma = OptionalNumber(h, "sigma", at);
  history.sigma_estimated = OptionalBool(h, "sigma_estimated", at);
  history.rms_residual = OptionalNumber(h, "rms_residual", at);
  history.rms_normalised_residual = OptionalNumber(h, "rms_normalised_residual", at);
  history.time_shift_s = OptionalNumber(h, "time_shift_s", at);
  history.bootstrap_block_length = OptionalCount(h, "bootstrap_block_length", at);
  if (const json* object = OptionalObject(h, "goodness", at)) {
    const json& g = *object;
    const std::string at_goodness = at + ": goodness";
    HistoryGoodness goodness;
    goodness.tested = Bool(g, "tested", at_goodness);
    ReadChiSquareTest(g, at_goodness, &goodness.chi_square, &goodness.dof, &goodness.lower_tail, &goodness.upper_tail);
    goodness.lag1_autocorrelation = OptionalNumber(g, "lag1_autocorrelation", at_goodness);
    history.goodness = goodness;
  }
  return history;
}

std::vector<RecordedInput> ReadFiles(const json& je, const std::string& where) {
  const std::string at = where + ": files";
  std::vector<RecordedInput> files;
  for (const json& f : Array(je, "files", where)) {
    RecordedInput input{String(f, "role", at), String(f, "path", at), std::nullopt};
    if (!(Has(f, "sha256") && f["sha256"].is_null())) input.sha256 = String(f, "sha256", at);
    files.push_back(std::move(input));
  }
  return files;
}

RecordedExperiment ReadExperiment(const json& je, const std::string& path, size_t index) {
  RecordedExperiment e;
  e.name = OptionalString(je, "name", path + ": experiment");
  const std::string where = path + ": experiment " + (e.name.empty() ? std::to_string(index + 1) : e.name);
  e.path = String(je, "path", where);
  e.case_path = OptionalString(je, "case_path", where);
  const json& c = Field(je, "coefficients", where);
  const std::string at = where + ": coefficients";
  // A fit.json from before the seabed's friction was a coefficient has none: NaN, and
  // whoever re-runs the experiment takes the case file's (RecordedExperiment says so).
  for (int k = 0; k < kNumCoefficients; ++k)
    e.coefficients[k] = k == kFrictionIndex && !Has(c, kCoefficientNames[k]) ? std::nan("")
                                                                              : FiniteNumber(c, kCoefficientNames[k], at);
  if (Has(je, "numerics") && !je["numerics"].is_null())
    e.numerics = ReadNumerics(je["numerics"], where + ": numerics");
  for (const json& h : Array(je, "histories", where))
    e.histories.push_back(ReadHistory(h, where + ": histories"));
  if (Has(je, "files")) e.files = ReadFiles(je, where);
  return e;
}

FitRecord ReadDocument(const json& doc, const std::string& path) {
  if (!Has(doc, "format") || doc["format"] != "cablefit-fit")
    throw InputError(path + ": not a cablefit fit.json (no \"format\": \"cablefit-fit\")");
  FitRecord record;
  record.path = path;
  record.format_version = OptionalCount(doc, "format_version", path);
  record.cablefit_version = OptionalString(doc, "cablefit_version", path);
  record.git_commit = OptionalString(doc, "git_commit", path);
  record.command_line = OptionalString(doc, "command_line", path);
  record.created_utc = OptionalString(doc, "created_utc", path);

  const json& solver = Field(doc, "solver", path);
  const std::string at_solver = path + ": solver";
  record.solver.converged = Bool(solver, "converged", at_solver);
  record.solver.interrupted = OptionalBool(solver, "interrupted", at_solver);
  record.solver.iterations = Count(solver, "iterations", at_solver);
  record.solver.initial_cost = OptionalNumber(solver, "initial_cost", at_solver);
  record.solver.final_cost = OptionalNumber(solver, "final_cost", at_solver);
  record.solver.wall_time_s = OptionalNumber(solver, "wall_time_s", at_solver);
  record.solver.termination = String(solver, "termination", at_solver);
  record.warnings = Strings(doc, "warnings", path);

  ReadCorrelation(doc, path, &record);
  if (const json* object = OptionalObject(doc, "interval", path)) {
    const json& interval = *object;
    const std::string at = path + ": interval";
    record.interval =
        RecordedInterval{OptionalNumber(interval, "level", at), OptionalString(interval, "distribution", at),
                         OptionalNumber(interval, "dof", at), OptionalNumber(interval, "factor", at)};
  }

  if (const json* object = OptionalObject(doc, "goodness_of_fit", path)) {
    const json& g = *object;
    const std::string at = path + ": goodness_of_fit";
    GoodnessOfFit goodness;
    goodness.samples = Count(g, "samples", at);
    goodness.free_parameters = Count(g, "free_parameters", at);
    goodness.tested_histories = Count(g, "tested_histories", at);
    ReadChiSquareTest(g, at, &goodness.chi_square, &goodness.dof, &goodness.lower_tail, &goodness.upper_tail);
    const std::string prefix = "goodness of fit: ";
    for (const std::string& w : record.warnings)
      if (w.compare(0, prefix.size(), prefix) == 0) goodness.warnings.push_back(w);
    record.goodness = goodness;
  }

  if (Has(doc, "time_shift_scans")) {
    for (const json& j : Array(doc, "time_shift_scans", path)) {
      const std::string at = path + ": time_shift_scans";
      TimeShiftScan scan;
      scan.history = String(j, "history", at);
      scan.lower_s = OptionalNumber(j, "lower_s", at);
      scan.upper_s = OptionalNumber(j, "upper_s", at);
      scan.points = Count(j, "points", at);
      scan.start_s = OptionalNumber(j, "start_s", at);
      scan.best_s = OptionalNumber(j, "best_s", at);
      scan.start_cost = OptionalNumber(j, "start_cost", at);
      scan.best_cost = OptionalNumber(j, "best_cost", at);
      record.time_shift_scans.push_back(scan);
    }
  }

  const json& experiments = Array(doc, "experiments", path);
  if (experiments.empty()) throw InputError(path + ": no experiments");
  for (size_t i = 0; i < experiments.size(); ++i)
    record.experiments.push_back(ReadExperiment(experiments[i], path, i));
  for (const json& p : Array(doc, "parameters", path)) record.parameters.push_back(ReadParameter(p, path));

  if (Has(doc, "bootstrap")) {
    const std::string at = path + ": bootstrap";
    record.bootstrap_replicates = Count(doc.at("bootstrap"), "replicates", at);
    record.bootstrap_failed = Count(doc.at("bootstrap"), "failed", at);
  }
  if (Has(doc, "multi_start")) {
    const json& m = doc.at("multi_start");
    const std::string at = path + ": multi_start";
    record.starts = Count(m, "starts", at);
    for (const json& j : Array(m, "minima", at)) {
      LocalMinimum minimum;
      minimum.negative_log_likelihood = OptionalNumber(j, "negative_log_likelihood", at);
      for (const json& k : Array(j, "starts", at)) {
        if (!k.is_number_integer()) throw InputError(at + ": minima: starts: not an integer");
        minimum.starts.push_back(k.get<int>());
      }
      minimum.converged = Bool(j, "converged", at);
      if (!j.contains("values") || !j.at("values").is_object()) throw InputError(at + ": minima: no values object");
      for (const FittedParameter& p : record.parameters)
        minimum.values.push_back(j.at("values").contains(p.name) ? OptionalNumber(j.at("values"), p.name.c_str(), at) : kNotGiven);
      record.minima.push_back(minimum);
    }
  }
  return record;
}

}  // namespace

FitRecord ReadFitJson(const std::string& path) {
  const json doc = ParseFile(path);
  try {
    return ReadDocument(doc, path);
  } catch (const json::exception& e) {  // a shape the checks above missed
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace cablefit
