// The global part of the time-shift search (issue 13). Before the local solve, each free
// time shift is scanned over its whole range at the start coefficients, and the fit
// starts from the best point of the scan. With oscillating histories the cost is
// multimodal in a shift: a local solve from 0 stopped a period away from the truth, and
// the coefficients followed it (EA 1331 +- 44 N for a truth of 880).
//
// The cost of a shift s for history h, J_h(s) = sum_i (y_i - m(t_i - s))^2 (its sigma is a
// constant factor), depends on s only through where the model is sampled, so one
// simulation per experiment serves the whole grid: the model is sampled at t_i - s_j for
// every sample i and grid point s_j (before t = 0 it is the state at rest). Given the
// coefficients the histories' shifts are independent, so each is the minimum over its own
// grid. The grid spans [lower, upper] in steps of at most half the history's median
// sample spacing and at most a hundredth of the range (at least 101, at most
// kMaxScanPoints points). Samples that far apart resolve periods down to about twice
// their spacing, whose minima are a period apart with basins half a period wide: the
// grid puts a point in the global minimum's basin unless the start coefficients are far off.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/parameter_layout.h"

namespace cablefit {

inline constexpr int kMaxScanPoints = 4001;

// TimeShiftScan (one scanned shift) is in fit/fit.h, a part of the result.

// Scans every free shift of `layout` and moves its start to the scan's best point (a
// shift the scan cannot evaluate, the model failing at the start values, keeps its start).
// Prints one line per shift on `progress` (may be null).
std::vector<TimeShiftScan> ScanTimeShifts(const std::vector<Experiment>& experiments, Layout* layout,
                                          std::ostream* progress);

}  // namespace cablefit
