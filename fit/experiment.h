// A tank experiment for identification: a case file (the cable system and the run) and
// one or more measured histories, each a quantity sampled at times, in SI units, with
// its measurement standard deviation and provenance (docs/experiment-format.md).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "src/cable_system.h"
#include "src/case_spec.h"
#include "src/quantity.h"

namespace cablefit {

// The SI unit of a quantity ("N", "m", "m/s").
const char* SiUnit(Quantity q);
// Its name in files and messages: "top_tension", "sphere_tension", "sphere_x", ...
const char* QuantityName(Quantity q);

// The default half-width of a free time shift's range around its start value; the data at
// the start value may reach as far beyond the simulated interval [0, numerics.duration_s]
// as the shift can move them (docs/experiment-format.md). With a fixed shift they must lie
// inside it.
inline constexpr double kFreeTimeShiftMargin_s = 0.5;

// How a fit differentiates an experiment's model with respect to the coefficients
// ([numerics] derivatives, docs/experiment-format.md). Dual numbers are exact and the
// default. Central differences with a step well above the model's small-scale roughness
// are for a model whose response is smooth on the scale of the coefficients' uncertainty
// but not below it: a mooring chain's slack phase, where a change of 1e-9 in Cn grows to
// 1e-3 N and the duals grow with it (docs/mooring.md, "The slack phase").
enum class DerivativeMethod { kDual, kCentralDifferences };

// The relative step of the central differences unless the experiment gives one: on the
// Lindahl chain the taut part's response to a relative change of 1e-2 in Cn is ~0.1 N,
// 10-100 times the roughness that the slack phase leaves there.
inline constexpr double kDefaultDifferenceStep = 1e-2;

struct Derivatives {
  DerivativeMethod method = DerivativeMethod::kDual;
  double relative_step = kDefaultDifferenceStep;  // of each coefficient (0.01 absolute for a 0)
};

struct MeasuredHistory {
  std::string file;        // the CSV file it was read from (as resolved)
  std::string label;       // unique within the experiment; default: the quantity name
  Quantity quantity = Quantity::kTopTension;
  std::vector<double> time_s;  // strictly increasing after reading (and sorting, if asked)
  std::vector<double> value;   // in SI units
  // Measurement standard deviation in SI units; kNotGiven: estimate from the residuals.
  double sigma = kNotGiven;
  // Its clock: the model is evaluated at t - shift. A history that gives no time_shift keys
  // of its own runs on the experiment's clock ([experiment] time_shift, shared_clock; the
  // fields below are a copy of it), which is one parameter for all such histories;
  // otherwise it has its own (a digitized curve's time origin).
  bool shared_clock = false;
  bool fit_time_shift = false;    // the shift is free
  double time_shift_s = 0.0;      // start (or fixed) value
  // Bounds of a free shift (time_shift_range_s); kNotGiven: time_shift_s -+
  // kFreeTimeShiftMargin_s. Read them through ShiftLower() and ShiftUpper().
  double time_shift_lower_s = kNotGiven;
  double time_shift_upper_s = kNotGiven;
  double ShiftLower() const { return IsGiven(time_shift_lower_s) ? time_shift_lower_s : time_shift_s - kFreeTimeShiftMargin_s; }
  double ShiftUpper() const { return IsGiven(time_shift_upper_s) ? time_shift_upper_s : time_shift_s + kFreeTimeShiftMargin_s; }
  std::string provenance;
  std::vector<std::string> warnings;  // e.g. "time steps backwards at line 17; sorted"
  // Samples inside window_s that value_window left out: the record then has gaps
  // (reports/record_gaps.h).
  std::size_t value_window_dropped = 0;
};

// A record of a periodic steady state ([experiment] steady_state_period_s and
// steady_state_from_s, docs/experiment-format.md): every datum is compared with the one
// period of the model's steady state [from_s, from_s + period_s), whatever its time, so the
// simulation runs only to from_s + period_s and a free clock is a phase.
struct SteadyState {
  double period_s = kNotGiven;  // not given: the data are compared with the model as it runs
  double from_s = 0.0;
  bool given() const { return IsGiven(period_s); }
};

// The model time that data time t is compared with under the time shift: t - shift, and
// for a steady state that folded into its period, from_s + ((t - shift - from_s) mod period_s).
double ModelTime(const SteadyState& steady, double data_time_s, double shift_s);

// The clock of each history of `e` as an index: the histories on the experiment's clock
// share one, every other history has its own, numbered in the order of first use. Their
// count is the largest index + 1.
std::vector<int> HistoryClocks(const std::vector<MeasuredHistory>& histories);

struct Experiment {
  std::string name;
  std::string description;  // [experiment] description, one line for people
  std::string path;         // the experiment file
  std::string text;         // its text, recorded in outputs
  std::string case_path;    // resolved path of its case file
  CaseSpec spec;            // the case it runs
  std::vector<MeasuredHistory> histories;
  SteadyState steady_state;  // shared by all its histories
  std::string provenance;
  // Sharing in joint fits (fit/fit.h): experiments with the same group share those
  // coefficients. Empty: the cable group follows the cable's diameter and mass per
  // length, the sphere group is the experiment's own.
  std::string cable_group;
  std::string sphere_group;
  Derivatives derivatives;  // [numerics] derivatives, difference_step
  // [fit] free: the coefficients this record determines, which `fit` frees when no --free
  // is given and `validate` frees (in kCoefficientNames order); not given: the default set.
  std::optional<std::array<bool, kNumCoefficients>> default_free;
  // [fit] predict: experiment files (resolved, existing) that `validate` predicts with the
  // coefficients of every fit that includes this record, in its report (as `report --predict`).
  std::vector<std::string> predictions;
  // [fit] joint: the joint fits `validate` puts this record in (each fitted as
  // joint_<name> with every other record naming it); empty: that of its cable group.
  std::vector<std::string> joint;
};

// What the TOML file at `path` is if it is not an experiment file (it has no [experiment]
// table): "a case file" ([case]), "a campaign file" ([campaign]) or "a TOML file without an
// [experiment] table"; "" for an experiment file, and for an unreadable or malformed file
// (reading it as an experiment says what is wrong). `validate` skips the others in its folder.
std::string NotAnExperimentFile(const std::string& path);

// Reads and validates an experiment file and everything it names. Throws InputError
// naming the file, line (and column) and key or CSV line and column.
Experiment ReadExperimentFile(const std::string& path);

// Same, from the text of an experiment file (the fuzz target fuzz/fuzz_experiment_file.cc
// reads this way); `source_name` stands for the path in messages and Experiment::path,
// and its directory anchors the relative paths of the case and CSV files, which are read
// from disk. Throws InputError.
Experiment ParseExperimentText(const std::string& text, const std::string& source_name);

// The default free set of a fit of `experiments`: the union of each one's [fit] free, or of
// `fallback` for one that gives none.
std::array<bool, kNumCoefficients> DefaultFreeSet(const std::vector<Experiment>& experiments,
                                                  const std::array<bool, kNumCoefficients>& fallback);

}  // namespace cablefit
