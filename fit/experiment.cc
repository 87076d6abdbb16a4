// Reads a TOML experiment file (docs/experiment-format.md): the case it runs (read with
// ReadCaseFile) and its measured histories (read with ReadHistoryCsv), validated against
// each other.
//
// Strict as the case-file reader (docs/style.md, habit 6): unknown keys are errors with a
// "did you mean", and every message has the form
//   <file>:<line>:<column>: <table>.<key> = <value>: <what is wrong>
// Errors inside the case file keep the case file's own place; errors inside a CSV file name
// the CSV file, line and column and then the experiment file's line that names it.
#include "fit/experiment.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "fit/coefficient_table.h"
#include "fit/history_csv.h"
#include "src/case_checks.h"
#include "src/case_file.h"
#include "src/enum_names.h"
#include "src/error.h"
#include "src/input_limits.h"
#include "src/toml_section.h"

namespace cablefit {
namespace {

Dimension DimensionOf(Quantity q) {
  switch (q) {
    case Quantity::kTopTension:
    case Quantity::kSphereTension: return Dimension::kForce;
    case Quantity::kSphereX:
    case Quantity::kSphereY: return Dimension::kLength;
    case Quantity::kSphereVx:
    case Quantity::kSphereVy: return Dimension::kSpeed;
  }
  return Dimension::kForce;
}

// A unit key (time_units, value_units) of a history; nullopt if absent.
std::optional<Unit> UnitKey(const TomlSection& s, std::string_view key, Dimension dimension,
                            const std::string& what) {
  if (!s.Has(key)) return std::nullopt;
  const std::string spelling = s.String(key, "");
  const std::optional<Unit> unit = ParseUnit(spelling);
  if (!unit) {
    s.Fail(key, "unknown unit; allowed for " + what + ": " + UnitList(dimension));
  }
  if (unit->dimension != dimension) {
    s.Fail(key, std::string("a ") + DimensionName(unit->dimension) + " unit does not fit " + what +
                    ", a " + DimensionName(dimension) + " (" + UnitList(dimension) + ")");
  }
  return unit;
}

// A file named by `key`, relative to the experiment file's directory; must exist.
std::string ResolveFile(const TomlSection& s, std::string_view key,
                        const std::filesystem::path& directory, const char* what) {
  const std::string relative = s.RequiredString(key);
  const std::filesystem::path path = (directory / relative).lexically_normal();
  const std::string shown = path.string();
  // The size is the reader's to check (its own limit and message).
  switch (CheckInputFile(path, UINTMAX_MAX).problem) {
    case FileProblem::kMissing: s.Fail(key, std::string("no such ") + what + " " + shown);
    case FileProblem::kDirectory: s.Fail(key, shown + " is a directory, not a " + what);
    default: break;
  }
  return shown;
}

// A time shift as a file gives it: fixed, or free within [lower, upper] (default: the
// start -+ 0.5 s); `given` if any of its keys is there.
struct ShiftKeys {
  bool given = false;
  bool free = false;
  double start_s = 0.0;
  double lower_s = kNotGiven, upper_s = kNotGiven;
};

struct Context {
  std::string file;
  std::filesystem::path directory;
  const CaseSpec* spec;
  ShiftKeys experiment_clock;  // [experiment]'s time_shift keys
  SteadyState steady_state;    // [experiment]'s
};

const std::vector<std::string_view> kHistoryKeys = {
    "label",       "file",     "quantity", "column", "time_column", "headerless",   "time_units",
    "value_units", "window_s", "value_window", "sigma", "sort", "time_shift", "time_shift_s",
    "time_shift_range_s", "provenance", "delimiter", "decimal"};

// An array of two finite numbers, the first below the second (window_s,
// time_shift_range_s); `form` describes it in the message, e.g. "[from, to] in seconds".
std::pair<double, double> IncreasingPair(const TomlSection& s, std::string_view key, const std::string& form) {
  const toml::node& node = *s.Node(key);
  const auto* array = node.as_array();
  if (array == nullptr || array->size() != 2) s.Fail(key, "must be an array of 2 numbers " + form);
  double bounds[2];
  for (std::size_t i = 0; i < 2; ++i) {
    const std::optional<double> value = AsNumber((*array)[i]);
    if (!value) s.FailElement(key, i, std::string("must be a number, not ") + TypeName((*array)[i]));
    if (!std::isfinite(*value)) s.FailElement(key, i, "must be a finite number");
    bounds[i] = *value;
  }
  if (!(bounds[0] < bounds[1])) s.Fail(key, "the lower bound must be below the upper");
  return {bounds[0], bounds[1]};
}

ShiftKeys ReadShiftKeys(const TomlSection& s) {
  ShiftKeys keys;
  keys.given = s.Has("time_shift") || s.Has("time_shift_s") || s.Has("time_shift_range_s");
  enum class Shift { kFixed, kFree };
  const Shift shift =
      s.Enum<Shift>("time_shift", {{"fixed", Shift::kFixed}, {"free", Shift::kFree}}, "fixed", {.suggest = true});
  keys.free = shift == Shift::kFree;
  keys.start_s = s.OptionalNumber("time_shift_s", TomlSection::Range::kFinite, 0.0);
  if (s.Has("time_shift_range_s")) {
    if (!keys.free) s.Fail("time_shift_range_s", "bounds a free shift: it needs time_shift = \"free\"");
    const auto range = IncreasingPair(s, "time_shift_range_s", "[lower, upper] in seconds");
    if (keys.start_s < range.first || keys.start_s > range.second) {
      s.Fail("time_shift_range_s", "[" + FormatDouble(range.first) + ", " + FormatDouble(range.second) +
                                       "] s does not contain the start value time_shift_s = " +
                                       FormatDouble(keys.start_s) + " s");
    }
    keys.lower_s = range.first;
    keys.upper_s = range.second;
  }
  return keys;
}

// "; its times look like milliseconds ..." where data that run past the simulation by a
// hundredfold or more would fit it if their times were in ms (a time column exported in ms
// under a _s header), else "".
std::string MillisecondsHint(const MeasuredHistory& history, double covered_s) {
  const double first = history.time_s.front() / 1000.0, last = history.time_s.back() / 1000.0;
  if (!(history.time_s.back() > 100.0 * covered_s)) return "";
  if (!(last - history.time_shift_s <= covered_s && first - history.time_shift_s >= -covered_s)) return "";
  return "; its times look like milliseconds (divided by 1000 they run from " + FormatDouble(first) + " to " +
         FormatDouble(last) + " s, inside the run): the time column must be in seconds";
}

// [experiment] steady_state_period_s and steady_state_from_s, both or neither. The period
// must be whole periods of a harmonic top and begin after its ramp: any other window of
// such a run is not one period of a steady state.
SteadyState ReadSteadyState(const TomlSection& s, const CaseSpec& spec) {
  SteadyState steady;
  const bool period = s.Has("steady_state_period_s"), from = s.Has("steady_state_from_s");
  if (!period && !from) return steady;
  if (!from) s.FailMissing("steady_state_from_s", "with steady_state_period_s (where the model's period begins, s)");
  if (!period) s.Fail("steady_state_from_s", "needs steady_state_period_s (the period of the record's steady state)");
  steady.period_s = s.RequiredNumber("steady_state_period_s", TomlSection::Range::kPositive);
  steady.from_s = s.RequiredNumber("steady_state_from_s", TomlSection::Range::kNonNegative);
  if (spec.top.kind != TopMotionKind::kHarmonic)
    s.Fail("steady_state_period_s", "declares a periodic steady state, which needs a periodic drive, top.kind = "
                                    "\"harmonic\"; the top of " + spec.source_path + " is not harmonic");
  const double periods = steady.period_s / spec.top.period_s;
  if (periods < 0.5 || std::fabs(periods - std::round(periods)) > 1e-9 * periods)
    s.Fail("steady_state_period_s", "must be a whole number of the top's periods (top.period_s = " +
                                        FormatDouble(spec.top.period_s) + " s in " + spec.source_path + ")");
  const double full = spec.top.start_s + spec.top.ramp_s;
  if (steady.from_s < full)
    s.Fail("steady_state_from_s", "must not be before the top's motion is at its full amplitude, at t = " +
                                      FormatDouble(full) + " s (top.start_s + top.ramp_s in " + spec.source_path +
                                      "), and the transient after it must have died out");
  // The fit compares the period before with this one (fit/steady_state_check.h).
  if (steady.from_s < steady.period_s)
    s.Fail("steady_state_from_s", "must be at least one period (" + FormatDouble(steady.period_s) +
                                      " s) after t = 0, so that the fit can check the model repeats there");
  return steady;
}

MeasuredHistory ReadHistory(const Context& context, const toml::table& table, std::size_t index) {
  const TomlSection s(context.file, "history[" + std::to_string(index) + "]", &table, kHistoryKeys);
  MeasuredHistory history;
  history.quantity = s.Enum("quantity", kQuantityNames, "", {.required = true, .suggest = true});
  const Dimension dimension = DimensionOf(history.quantity);
  const std::string quantity_text =
      std::string("quantity \"") + QuantityName(history.quantity) + "\"";
  history.label = s.String("label", QuantityName(history.quantity));
  if (history.label.empty()) s.Fail("label", "must not be empty");
  history.provenance = s.String("provenance", "");

  // The CSV form and its columns.
  HistoryCsvOptions options;
  options.headerless = s.Bool("headerless", false);
  options.time_unit = UnitKey(s, "time_units", Dimension::kTime, "a time column");
  options.value_unit = UnitKey(s, "value_units", dimension, quantity_text);
  options.value_dimension = dimension;
  options.sort = s.Bool("sort", false);
  // The CSV dialect: detected unless given (fit/history_csv.h).
  if (s.Has("delimiter"))
    options.delimiter = s.Enum<char>("delimiter", {{",", ','}, {";", ';'}, {"tab", '\t'}, {"\t", '\t'}}, ",");
  if (s.Has("decimal")) options.decimal = s.Enum<char>("decimal", {{".", '.'}, {",", ','}}, ".");
  if (options.decimal == ',' && options.delimiter == ',')
    s.Fail("decimal", "a decimal comma needs another delimiter than ',': set delimiter = \";\" (or \"tab\")");
  if (options.headerless) {
    for (std::string_view key : {"column", "time_column"}) {
      if (s.Has(key)) s.Fail(key, "not used with headerless = true (the columns are x, y)");
    }
    if (!options.time_unit) s.FailMissing("time_units", "for headerless = true");
    if (!options.value_unit) s.FailMissing("value_units", "for headerless = true");
  } else {
    options.value_column = s.RequiredString("column", "(or headerless = true)");
    options.time_column = s.Has("time_column") ? s.RequiredString("time_column") : "time_s";
  }
  history.file = ResolveFile(s, "file", context.directory, "history CSV file");
  options.context = " (history '" + history.label + "' of " + s.At("file") + ")";

  // Sigma: in the value column's units, or "estimate". Checked before the CSV is read
  // only for its form; converted once the unit is known.
  if (!s.Has("sigma"))
    s.FailMissing("sigma", "(a positive number in the column's units, or \"estimate\")");
  const toml::node& sigma_node = *s.Node("sigma");
  std::optional<double> sigma_in_file;
  if (const auto* text = sigma_node.as_string()) {
    if (text->get() != "estimate") {
      s.Fail("sigma", "must be a positive number in the value column's units, or \"estimate\"");
    }
  } else {
    sigma_in_file = AsNumber(sigma_node);
    if (!sigma_in_file) {
      s.Fail("sigma",
             std::string("must be a positive number or \"estimate\", not ") + TypeName(sigma_node));
    }
    if (!std::isfinite(*sigma_in_file) || !(*sigma_in_file > 0)) {
      s.Fail("sigma", "must be a positive finite number (a standard deviation) or \"estimate\"");
    }
  }

  // Window, checked for its form before the data are read.
  std::optional<std::pair<double, double>> window;
  if (s.Has("window_s")) window = IncreasingPair(s, "window_s", "[from, to] in seconds");
  // Value window, in the column's units like sigma: keeps the samples of one regime (the
  // taut part of a mooring line's cycle, docs/mooring.md).
  std::optional<std::pair<double, double>> value_window;
  if (s.Has("value_window"))
    value_window = IncreasingPair(s, "value_window", "[from, to] in the value column's units");

  // Time shift: the history's own, else the experiment's clock.
  const ShiftKeys own = ReadShiftKeys(s);
  const ShiftKeys& shift = own.given ? own : context.experiment_clock;
  history.shared_clock = !own.given && context.experiment_clock.given;
  history.fit_time_shift = shift.free;
  history.time_shift_s = shift.start_s;
  history.time_shift_lower_s = shift.lower_s;
  history.time_shift_upper_s = shift.upper_s;

  // The data.
  HistoryCsv csv = ReadHistoryCsv(history.file, options);
  if (sigma_in_file) {
    history.sigma = *sigma_in_file * csv.value_unit.to_si;
    // 1e308 lbf overflows a double in newtons, 1e-323 mm underflows to 0 m.
    if (!std::isfinite(history.sigma) || !(history.sigma > 0)) {
      s.Fail("sigma", "is " + FormatDouble(history.sigma) + " " + SiUnit(history.quantity) +
                          " once converted from " + csv.value_unit.spelling +
                          ": out of the range of a double");
    }
  }
  history.warnings = std::move(csv.warnings);
  std::vector<unsigned> lines;
  std::size_t in_time_window = 0;
  for (std::size_t i = 0; i < csv.time_s.size(); ++i) {
    if (window && (csv.time_s[i] < window->first || csv.time_s[i] > window->second)) continue;
    ++in_time_window;
    const double v = csv.value[i] / csv.value_unit.to_si;  // compared in the file's unit
    if (value_window && (v < value_window->first || v > value_window->second)) {
      ++history.value_window_dropped;
      continue;
    }
    history.time_s.push_back(csv.time_s[i]);
    history.value.push_back(csv.value[i]);
    lines.push_back(csv.line[i]);
  }
  if (in_time_window == 0) {
    s.Fail("window_s", "leaves no samples: the data of " + history.file + " span " +
                           FormatDouble(csv.time_s.front()) + " to " +
                           FormatDouble(csv.time_s.back()) + " s");
  }
  if (history.time_s.empty()) {
    s.Fail("value_window", "leaves no samples: no value of " + history.file +
                               (window ? " within window_s" : "") + " lies in [" +
                               FormatDouble(value_window->first) + ", " +
                               FormatDouble(value_window->second) + "] " + csv.value_unit.spelling);
  }

  // The simulation must cover the data (model time t - shift) after its end: at its start
  // value a free shift may leave the data past the duration by as much as it can bring
  // them back (upper - start; 0.5 s by default). Before t = 0 every case is at rest in its
  // initial state (docs/case-format.md), which is the model there: data that a fixed or
  // free shift puts before t = 0 are compared with that state, and said to be (issue 13).
  // A steady state's data all fold into its period, which the fit simulates to.
  if (context.steady_state.given()) return history;
  const double duration = context.spec->numerics.duration_s;
  // (Without a range, exactly the default margin: start - (start - 0.5) need not round
  // back to 0.5, and the message shows it.)
  const bool ranged = IsGiven(history.time_shift_lower_s);
  const double margin_after = !history.fit_time_shift ? 0.0
                              : ranged               ? history.ShiftUpper() - history.time_shift_s
                                                     : kFreeTimeShiftMargin_s;
  const std::string_view where = window ? "window_s" : "file";
  const std::string shift_text =
      history.time_shift_s != 0.0 ? " minus time_shift_s = " + FormatDouble(history.time_shift_s) + " s" +
                                        (history.shared_clock ? " (the [experiment]'s clock)" : "")
                                  : "";
  auto margin_text = [&](double margin) {
    return history.fit_time_shift ? " (with time_shift = \"free\" the data may reach " + FormatDouble(margin) +
                                        " s beyond)"
                                  : std::string();
  };
  const double last = history.time_s.back() - history.time_shift_s;
  size_t before_zero = 0;
  while (before_zero < history.time_s.size() && history.time_s[before_zero] - history.time_shift_s < 0.0)
    ++before_zero;
  if (before_zero > 0) {
    history.warnings.push_back(std::to_string(before_zero) + " sample(s) from " +
                               FormatDouble(history.time_s.front()) + " s (" + history.file + ":" +
                               std::to_string(lines.front()) + ")" + shift_text +
                               " come before the simulation's t = 0, where the model is the case's initial "
                               "state at rest; they are compared with it");
  }
  if (last > duration + margin_after) {
    s.Fail(where, "the data run to " + FormatDouble(history.time_s.back()) + " s (" + history.file +
                      ":" + std::to_string(lines.back()) + ")" + shift_text +
                      ", past the case's numerics.duration_s = " + FormatDouble(duration) + " s (" +
                      context.spec->source_path +
                      "); the simulation must cover the data: lengthen the case or set window_s" +
                      margin_text(margin_after) + MillisecondsHint(history, duration + margin_after));
  }
  return history;
}

}  // namespace

double ModelTime(const SteadyState& steady, double data_time_s, double shift_s) {
  const double t = data_time_s - shift_s;
  if (!steady.given()) return t;
  double phase = std::fmod(t - steady.from_s, steady.period_s);
  if (phase < 0.0) phase += steady.period_s;
  if (phase >= steady.period_s) phase = 0.0;  // -tiny + period rounds to the period
  return steady.from_s + phase;
}

std::vector<int> HistoryClocks(const std::vector<MeasuredHistory>& histories) {
  std::vector<int> clocks;
  int count = 0, shared = -1;
  for (const MeasuredHistory& h : histories) {
    if (!h.shared_clock) {
      clocks.push_back(count++);
      continue;
    }
    if (shared < 0) shared = count++;
    clocks.push_back(shared);
  }
  return clocks;
}

const char* SiUnit(Quantity q) { return SiUnitName(DimensionOf(q)); }

const char* QuantityName(Quantity q) { return NameOf(kQuantityNames, q); }

namespace {

// The elements of the list `key` (each a string, or nullopt for another type); fails with
// `empty_message` unless it is a non-empty array.
std::vector<std::optional<std::string>> ListOfStrings(const TomlSection& f, std::string_view key,
                                                      const std::string& empty_message) {
  const toml::array* list = f.Node(key)->as_array();
  if (list == nullptr || list->empty()) f.Fail(key, empty_message);
  std::vector<std::optional<std::string>> elements;
  for (const toml::node& element : *list) elements.push_back(element.value<std::string>());
  return elements;
}

// [fit]: free = ["Cn", ...], the record's own default free set; joint = ["name", ...], the
// joint fits validate puts it in; predict = ["x.toml", ...], the experiments validate
// predicts with its fit.
void ReadFitTable(const std::string& path, const toml::table& root, const std::filesystem::path& directory,
                  Experiment* experiment) {
  const TomlSection f = OpenSection(path, root, "fit", /*required=*/false, {"free", "predict", "joint"});
  if (f.Has("free")) {
    const auto names = ListOfStrings(
        f, "free", "must be a list of coefficient names, e.g. [\"Cn\", \"CD\"] (of " + CoefficientNameList() + ")");
    std::array<bool, kNumCoefficients> free{};
    for (std::size_t i = 0; i < names.size(); ++i) {
      int k = -1;
      for (int j = 0; names[i] && j < kNumCoefficients; ++j)
        if (*names[i] == kCoefficientNames[j]) k = j;
      if (k < 0) f.FailElement("free", i, "is not a coefficient (one of " + CoefficientNameList() + ")");
      if (free[k]) f.FailElement("free", i, "names " + *names[i] + " twice");
      free[k] = true;
    }
    experiment->default_free = free;
  }
  if (f.Has("joint")) {
    const auto names = ListOfStrings(f, "joint", "must be a list of joint-fit names, e.g. [\"moordyn\"]");
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::optional<std::string>& name = names[i];
      const bool plain = name && !name->empty() && std::all_of(name->begin(), name->end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
      });
      if (!plain)
        f.FailElement("joint", i, "must be a name of letters, digits, '_', '-' and '.' (it names the fit's directory)");
      if (std::find(experiment->joint.begin(), experiment->joint.end(), *name) != experiment->joint.end())
        f.FailElement("joint", i, "names " + *name + " twice");
      experiment->joint.push_back(*name);
    }
  }
  if (f.Has("predict")) {
    const auto files = ListOfStrings(
        f, "predict", "must be a list of experiment files, e.g. [\"other_test.toml\"] (relative to this file)");
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (!files[i] || files[i]->empty()) f.FailElement("predict", i, "must be the path of an experiment file");
      const std::filesystem::path file = (directory / *files[i]).lexically_normal();
      switch (CheckInputFile(file, UINTMAX_MAX).problem) {
        case FileProblem::kMissing: f.FailElement("predict", i, "no such experiment file " + file.string());
        case FileProblem::kDirectory: f.FailElement("predict", i, file.string() + " is a directory, not an experiment file");
        default: break;
      }
      std::error_code ignored;
      if (std::filesystem::weakly_canonical(file, ignored) == std::filesystem::weakly_canonical(path, ignored))
        f.FailElement("predict", i, "is this experiment itself: a fit predicts experiments it did not fit");
      experiment->predictions.push_back(file.string());
    }
  }
}

}  // namespace

std::string NotAnExperimentFile(const std::string& path) {
  try {
    const toml::table root = ParseToml(ReadInputFile(path, "experiment file"), path);
    if (root.contains("experiment")) return "";
    if (root.contains("case")) return "a case file";
    if (root.contains("campaign")) return "a campaign file";
    return "a TOML file without an [experiment] table";
  } catch (const std::runtime_error&) {  // InputError, IoError: reading it as an experiment says so
    return "";
  }
}

Experiment ReadExperimentFile(const std::string& path) {
  return ParseExperimentText(ReadInputFile(path, "experiment file"), path);
}

Experiment ParseExperimentText(const std::string& text, const std::string& path) {
  Experiment experiment;
  experiment.path = path;
  experiment.text = text;
  if (IsBlank(experiment.text)) throw InputError(path + ":1:1: empty experiment file");
  const toml::table root = ParseToml(experiment.text, path);
  RejectUnknownTables(path, root, {"experiment", "history", "numerics", "fit"});

  // [experiment]
  const TomlSection s =
      OpenSection(path, root, "experiment", /*required=*/true,
                  {"name", "case", "description", "provenance", "cable_group", "sphere_group", "time_shift",
                   "time_shift_s", "time_shift_range_s", "steady_state_period_s", "steady_state_from_s"});
  const std::filesystem::path directory = std::filesystem::path(path).parent_path();
  const std::string stem = std::filesystem::path(path).stem().string();
  experiment.name = s.String("name", stem.empty() ? path : stem);
  if (experiment.name.empty()) s.Fail("name", "must not be empty");
  experiment.description = s.String("description", "");
  experiment.provenance = s.String("provenance", "");
  for (auto [key, field] : {std::pair{"cable_group", &experiment.cable_group},
                            std::pair{"sphere_group", &experiment.sphere_group}}) {
    if (!s.Has(key)) continue;
    *field = s.RequiredString(key);
  }
  experiment.case_path = ResolveFile(s, "case", directory, "case file");
  try {
    experiment.spec = ReadCaseFile(experiment.case_path);
  } catch (const InputError& error) {
    throw InputError(std::string(error.what()) + " (the case of " + s.At("case") + ")");
  }

  experiment.steady_state = ReadSteadyState(s, experiment.spec);
  if (experiment.steady_state.given()) {
    // The fit's model runs to the period's end and no further: every datum folds into it.
    experiment.spec.numerics.duration_s = experiment.steady_state.from_s + experiment.steady_state.period_s;
    if (const std::optional<SpecProblem> problem = FindNumericsProblem(experiment.spec))
      s.Fail("steady_state_period_s", "ends the fit's simulation at steady_state_from_s + steady_state_period_s = " +
                                          FormatDouble(experiment.spec.numerics.duration_s) + " s, and then " +
                                          Describe(*problem) + " (the case file is " + experiment.case_path + ")");
  }

  // [numerics]: the fit's own discretisation, overriding the case's (a fit evaluates the
  // model dozens of times; an implicit scheme with large steps suits stiff cases).
  {
    const TomlSection n =
        OpenSection(path, root, "numerics", /*required=*/false,
                    {"nodes", "elements", "degree", "integrator", "step_s", "derivatives", "difference_step"});
    NumericsSpec& numerics = experiment.spec.numerics;
    ReadMesh(n, &numerics);
    if (n.Has("integrator")) {
      numerics.integrator = n.Enum("integrator", kIntegratorNames, "rk4");
    }
    numerics.step_s = n.OptionalNumber("step_s", CaseNumberRange("numerics.step_s"), numerics.step_s);
    // The case file's limits (src/case_checks.h) on the changed numerics: the other values
    // come from the case.
    if (const std::optional<SpecProblem> problem = FindNumericsProblem(experiment.spec)) {
      FailAtKey(*problem, {&n}, " (the case file is " + experiment.case_path + ")");
      throw InputError(path + ": " + Describe(*problem) + " (the case file is " + experiment.case_path + ")");
    }
    experiment.derivatives.method = n.Enum<DerivativeMethod>(
        "derivatives", {{"dual", DerivativeMethod::kDual}, {"central_differences", DerivativeMethod::kCentralDifferences}},
        "dual", {.suggest = true});
    if (n.Has("difference_step")) {
      if (experiment.derivatives.method != DerivativeMethod::kCentralDifferences)
        n.Fail("difference_step", "is the step of central differences: it needs derivatives = \"central_differences\"");
      experiment.derivatives.relative_step = n.OptionalNumber("difference_step", TomlSection::Range::kPositive, 0.0);
      if (!(experiment.derivatives.relative_step <= 0.1))
        n.Fail("difference_step", "is relative to each coefficient: at most 0.1, e.g. 0.01");
    }
  }

  ReadFitTable(path, root, directory, &experiment);

  // [[history]]
  const toml::node* histories = root.get("history");
  if (histories == nullptr) {
    throw InputError(path +
                     ":1:1: no [[history]]: an experiment needs at least one measured "
                     "history");
  }
  const toml::array* array = histories->as_array();
  if (array == nullptr || !array->is_array_of_tables() || array->empty()) {
    throw InputError(Position(path, histories->source().begin) + ": history = " +
                     Render(*histories) + ": must be an array of tables, [[history]]");
  }
  const Context context{path, directory, &experiment.spec, ReadShiftKeys(s), experiment.steady_state};
  std::map<std::string, std::string> labels;  // label -> where it was given
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::table& table = *(*array)[i].as_table();
    MeasuredHistory history = ReadHistory(context, table, i);
    const TomlSection h(path, "history[" + std::to_string(i) + "]", &table, kHistoryKeys);
    const std::string here = h.Has("label") ? h.At("label") : h.Here();
    if (const auto it = labels.find(history.label); it != labels.end()) {
      const std::string what = "duplicate label \"" + history.label + "\" (first at " + it->second +
                               "); give each history a unique label";
      if (h.Has("label")) h.Fail("label", what);
      throw InputError(here + ": history[" + std::to_string(i) + "] has the default label " +
                       "(its quantity): " + what);
    }
    labels.emplace(history.label, here);
    experiment.histories.push_back(std::move(history));
  }
  return experiment;
}

std::array<bool, kNumCoefficients> DefaultFreeSet(const std::vector<Experiment>& experiments,
                                                  const std::array<bool, kNumCoefficients>& fallback) {
  if (experiments.empty()) return fallback;
  std::array<bool, kNumCoefficients> set{};
  for (const Experiment& e : experiments) {
    const std::array<bool, kNumCoefficients>& own = e.default_free ? *e.default_free : fallback;
    for (int k = 0; k < kNumCoefficients; ++k) set[k] = set[k] || own[k];
  }
  return set;
}


}  // namespace cablefit
