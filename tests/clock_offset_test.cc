// Fits of data whose clock is off (issue 13): the synthetic Meggitt buoy's clean reference
// histories (data/synthetic/meggitt_nylon_buoy_relaxation/clean/history.csv: an independent
// implementation of docs/model.md with the coefficients of its meta.json) on a clock
// `offset` ahead of the model's, with Gaussian noise of the bundled experiment's sigmas,
// written as an experiment file and its CSVs and read back. Every time shift free from 0,
// every cable and sphere coefficient free (EA, Cn, Ct, Cm, CD):
//   - one clock for the experiment ([experiment] time_shift = "free"): one shift, within
//     3 standard errors of the offset;
//   - a clock per history: five shifts, each within 3 standard errors of it;
// and in both every coefficient the fit calls identifiable within 3 standard errors of
// meta.json's value. The reference is the data's own truth; 3 standard errors because
// the noise is drawn (one seed per case) and the model's discretisation error (N = 10,
// SDIRK3 at 4 ms against the reference's N = 10 RK4 at 8e-5 s) is below a tenth of a
// standard error (data/experiments/meggitt_nylon_buoy_relaxation_synthetic.toml).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/fit.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace clock_offset_test {

namespace fs = std::filesystem;

struct Channel {
  const char* quantity;  // also the CSV's value column, with its unit
  const char* column;
  double sigma;           // the bundled experiment's, SI
  double from_s;          // model times before this are left out (the reference's own error)
};

// meggitt_nylon_buoy_relaxation_synthetic.toml's histories and sigmas.
const Channel kChannels[] = {
    {"top_tension", "tension_fixed_end_N", 0.005503678217308624, 0.5},
    {"sphere_x", "sphere_x_m", 0.012, 0.0},
    {"sphere_y", "sphere_y_m", 0.026037893397264266, 0.0},
    {"sphere_vx", "sphere_vx_m_s", 0.008755309902501576, 0.0},
    {"sphere_vy", "sphere_vy_m_s", 0.002630368796754761, 0.0},
};

// The clean reference, column by column.
std::map<std::string, std::vector<double>> CleanHistory() {
  std::ifstream in(testing::DataPath("data/synthetic/meggitt_nylon_buoy_relaxation/clean/history.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell;
    for (size_t k = 0; k < names.size() && std::getline(cells, cell, ','); ++k) columns[names[k]].push_back(std::stod(cell));
  }
  return columns;
}

// Writes the offset, noisy set and its experiment file; returns the file's path. One
// directory per process: ctest runs the parametrised instances at once, and a shared one
// was removed under a running instance's reader.
std::string WriteExperiment(const std::string& name, double offset_s, bool shared_clock, unsigned seed) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("cablefit_clock_offset_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::map<std::string, std::vector<double>> clean = CleanHistory();
  const std::vector<double>& t = clean.at("time_s");
  std::mt19937 rng(seed);
  std::ostringstream toml;
  toml.precision(17);
  toml << "[experiment]\nname = \"" << name << "\"\ncase = \""
       << testing::DataPath("data/cases/meggitt_nylon_buoy_relaxation.toml") << "\"\n";
  const char* shift_keys = "time_shift = \"free\"\ntime_shift_s = 0.0\ntime_shift_range_s = [-0.1, 0.1]\n";
  if (shared_clock) toml << shift_keys;
  toml << "[numerics]\nnodes = 10\nintegrator = \"sdirk3\"\nstep_s = 0.004\n";
  for (const Channel& c : kChannels) {
    std::normal_distribution<double> noise(0.0, c.sigma);
    const std::string csv = std::string(c.quantity) + ".csv";
    std::ofstream out(dir / csv);
    out.precision(17);
    out << "time_s," << c.column << "\n";
    const std::vector<double>& v = clean.at(c.column);
    // Every 8th sample (40 ms), up to 7.9 s of model time: the data must stay inside
    // the simulated 8 s wherever the shift goes in its range.
    for (size_t i = 0; i < t.size(); i += 8)
      if (t[i] >= c.from_s && t[i] <= 7.9) out << t[i] + offset_s << "," << v[i] + noise(rng) << "\n";
    toml << "[[history]]\nfile = \"" << csv << "\"\nquantity = \"" << c.quantity << "\"\ncolumn = \"" << c.column
         << "\"\nsigma = " << c.sigma << "\n";
    if (!shared_clock) toml << shift_keys;
  }
  const fs::path path = dir / (name + ".toml");
  std::ofstream(path) << toml.str();
  return path.string();
}

// Removes a test's directory when the test ends (one per process and name: without this
// every run left two in the temporary directory).
struct RemovedAtEnd {
  fs::path dir;
  ~RemovedAtEnd() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

FitResult FitAllFree(const Experiment& e) {
  FitSettings settings;
  settings.threads = 2;
  settings.free = {true, true, true, true, true, false};  // EA, Cn, Ct, Cm, CD; CLm held
  return Fit({e}, settings);
}

void ExpectTruthWithin3StandardErrors(const FitResult& r, double offset_s) {
  const std::map<std::string, double> truth = {{"EA", 1050.0}, {"Cn", 1.35}, {"Ct", 0.012},
                                               {"Cm", 1.0},    {"CD", 0.45}, {"time_shift", offset_s}};
  EXPECT_TRUE(r.converged) << r.termination;
  int checked = 0;
  for (const FittedParameter& p : r.parameters) {
    if (!p.free || !p.identifiable) continue;
    ++checked;
    ASSERT_TRUE(IsGiven(p.std_error)) << p.name;
    EXPECT_NEAR(p.value, truth.at(p.coefficient), 3 * p.std_error) << p.name << " +- " << p.std_error;
  }
  EXPECT_GE(checked, 4);  // EA, Cn, CD and the shift at least (Ct may be undetermined)
}

class ClockOffset : public ::testing::TestWithParam<double> {};

TEST_P(ClockOffset, OneClockForTheExperimentGivesOneShiftAndTheTruth) {
  const double offset = GetParam();
  const std::string path = WriteExperiment("shared", offset, true, 7);
  const RemovedAtEnd cleanup{fs::path(path).parent_path()};
  const Experiment e = ReadExperimentFile(path);
  for (const MeasuredHistory& h : e.histories) EXPECT_TRUE(h.shared_clock) << h.label;
  const FitResult r = FitAllFree(e);
  int shifts = 0;
  for (const FittedParameter& p : r.parameters) {
    if (p.coefficient != "time_shift") continue;
    ++shifts;
    EXPECT_EQ(p.name, "time_shift [shared]");
  }
  EXPECT_EQ(shifts, 1);
  // Every history reports the one shift.
  for (const HistoryFit& h : r.histories) EXPECT_EQ(h.time_shift_s, r.histories.front().time_shift_s);
  ASSERT_EQ(r.time_shift_scans.size(), 1u);
  EXPECT_EQ(r.time_shift_scans[0].history, "shared");
  ExpectTruthWithin3StandardErrors(r, offset);
}

TEST_P(ClockOffset, AClockPerHistoryFindsEachShiftAndTheTruth) {
  const double offset = GetParam();
  const std::string path = WriteExperiment("own", offset, false, 8);
  const RemovedAtEnd cleanup{fs::path(path).parent_path()};
  const Experiment e = ReadExperimentFile(path);
  const FitResult r = FitAllFree(e);
  int shifts = 0;
  for (const FittedParameter& p : r.parameters) shifts += p.coefficient == "time_shift";
  EXPECT_EQ(shifts, 5);
  EXPECT_EQ(r.time_shift_scans.size(), 5u);
  ExpectTruthWithin3StandardErrors(r, offset);
}

// The two offsets: ahead by 0.03 s, and behind by 0.08 s (data before the
// model's t = 0 at the start value, compared with the rest state until the shift moves
// them).
INSTANTIATE_TEST_SUITE_P(Offsets, ClockOffset, ::testing::Values(0.03, -0.08));

}  // namespace clock_offset_test
}  // namespace cablefit
