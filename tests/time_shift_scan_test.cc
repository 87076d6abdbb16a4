// The time-shift scan before the local solve (fit/time_shift_scan.h), on data the model
// itself made with a clock offset of 0.03 s (the buoy's ringing anchor tension, below):
// the local solve alone, started from shift 0, stops in a local minimum; with the scan the
// fit recovers the offset and EA within 3 standard errors (the reference: the values the
// data were made with), and its residuals pass the goodness-of-fit check. The scan's own
// numbers: its grid spans the range and its best point is within one grid step of the offset.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fit/fit.h"
#include "fit/parameter_layout.h"
#include "fit/sigma_estimate.h"
#include "fit/time_shift_scan.h"
#include "tests/ringing_buoy.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace time_shift_scan_test {

constexpr double kOffset_s = 0.03;

// The ringing buoy (tests/ringing_buoy.h) on a clock `kOffset_s` ahead, its shift free in
// [-0.1, 0.1] s from 0.
Experiment BuoyExperiment(int samples = 100) {
  Experiment e = testing::RingingBuoy(kOffset_s, 21, samples);
  MeasuredHistory& h = e.histories[0];
  h.fit_time_shift = true;
  h.time_shift_s = 0.0;
  h.time_shift_lower_s = -0.1;
  h.time_shift_upper_s = 0.1;
  return e;
}

FitResult FitWithFreeShift(bool scan) {
  FitSettings settings;
  settings.threads = 1;
  settings.free = {true, false, false, false, true, false};  // EA, CD and the shift
  settings.scan_time_shifts = scan;
  return Fit({BuoyExperiment()}, settings);
}

double ShiftOf(const FitResult& r) { return r.histories.at(0).time_shift_s; }

const FittedParameter& Find(const FitResult& r, const std::string& coefficient) {
  for (const FittedParameter& p : r.parameters)
    if (p.coefficient == coefficient) return p;
  throw std::runtime_error("no parameter " + coefficient);
}

TEST(TimeShiftScan, FindsTheOffsetTheLocalSolveAloneMisses) {
  const double true_ea = BuoyExperiment().spec.cable.EA_N;
  // The local solve alone, from 0: a minimum on the wrong side (-0.027 s when written),
  // with a cost 25 times the noise's (1282 for 100 samples), which the goodness-of-fit
  // check flags. With the scan: 0.0302 +- 0.00016 s, EA 1003 +- 2.2 N for 1000, cost 48.
  const FitResult local = FitWithFreeShift(false);
  EXPECT_GT(std::fabs(ShiftOf(local) - kOffset_s), 0.01) << ShiftOf(local);
  EXPECT_FALSE(local.goodness.Passed());

  const FitResult scanned = FitWithFreeShift(true);
  const FittedParameter& shift = Find(scanned, "time_shift");
  const FittedParameter& ea = Find(scanned, "EA");
  EXPECT_NEAR(shift.value, kOffset_s, 3 * shift.std_error) << shift.std_error;
  EXPECT_NEAR(ea.value, true_ea, 3 * ea.std_error) << ea.std_error;
  EXPECT_LT(scanned.final_cost, local.final_cost / 5);
  EXPECT_TRUE(scanned.goodness.Passed());

  // The scan itself: over the whole range, its best point within one step of the offset.
  ASSERT_EQ(scanned.time_shift_scans.size(), 1u);
  const TimeShiftScan& scan = scanned.time_shift_scans[0];
  EXPECT_EQ(scan.history, "buoy/anchor tension");
  EXPECT_EQ(scan.lower_s, -0.1);
  EXPECT_EQ(scan.upper_s, 0.1);
  EXPECT_GE(scan.points, 101);
  EXPECT_EQ(scan.start_s, 0.0);
  EXPECT_LE(std::fabs(scan.best_s - kOffset_s), (scan.upper_s - scan.lower_s) / (scan.points - 1));
  EXPECT_LT(scan.best_cost, scan.start_cost);
  EXPECT_TRUE(local.time_shift_scans.empty());
}

// A dense record (4000 samples, every 0.2 ms: the grid asks for 1883 points x 4000
// samples) scanned with a budget of 2e5 model samples (kMaxScanRequests is 4e6; a small
// one keeps the test fast) uses every 38th sample, 106 of them, and still lands within one
// grid step of the offset (the reference: the offset the data were made with), its best
// cost well below the start's.
TEST(TimeShiftScan, DenseRecordIsScannedOnASubsample) {
  FitSettings settings;
  settings.free = {true, false, false, false, true, false};
  const std::vector<Experiment> experiments = {BuoyExperiment(4000)};
  Layout layout = MakeLayout(experiments, settings);
  const std::vector<TimeShiftScan> scans = ScanTimeShifts(experiments, StartingSigmas(experiments, layout), &layout, nullptr, 2e5);
  ASSERT_EQ(scans.size(), 1u);
  const TimeShiftScan& scan = scans[0];
  // The grid (half the sample spacing) times the samples exceeds the budget 30-fold.
  EXPECT_GT((scan.points + 1.0) * 4000, 30 * 2e5) << scan.points;
  EXPECT_LE(std::fabs(scan.best_s - kOffset_s), (scan.upper_s - scan.lower_s) / (scan.points - 1));
  EXPECT_GT(scan.start_cost, 5 * scan.best_cost);
  EXPECT_GT(scan.best_cost, 0.0);
}

}  // namespace time_shift_scan_test
}  // namespace cablefit
