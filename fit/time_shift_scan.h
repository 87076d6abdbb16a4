// The global part of the time-shift search (issue 13). Before the local solve, each free
// time shift is scanned over its whole range at the start coefficients, and the fit
// starts from the best point of the scan. With oscillating histories the cost is
// multimodal in a shift: a local solve from 0 stopped a period away from the truth, and
// the coefficients followed it (EA 1331 +- 44 N for a truth of 880).
//
// The cost of a shift s of one clock (a history's own, or the experiment's shared by its
// histories), J(s) = sum_h sum_i ((y_hi - m_h(t_hi - s)) / sigma_h)^2 over the histories
// on it, with their starting sigmas (fit/sigma_estimate.h), depends on s only through
// where the model is sampled, so one simulation per experiment serves the whole grid: the
// model is sampled at t_i - s_j for every sample i and grid point s_j (before t = 0 it is
// the state at rest). Given the coefficients the clocks are independent, so each is the
// minimum over its own grid. The grid spans [lower, upper] in steps of at most half the
// median sample spacing of each of its histories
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
#include "fit/sigma_estimate.h"

namespace cablefit {

inline constexpr int kMaxScanPoints = 4001;
// At most this many model samples per scanned clock (64 MB of requests, 32 MB of values):
// a 1 kHz record of 14 s scanned over a 3.5 s period asks for 4001 x 14001 = 56 million
// (1.3 GB); the scan then uses every k-th sample of each history (k = 14 there, still 70
// samples a period) and scales the subsample's cost to all of them. The local solve uses
// every sample.
inline constexpr double kMaxScanRequests = 4e6;

// TimeShiftScan (one scanned shift) is in fit/fit.h, a part of the result.

// Scans every free shift of `layout` (sigmas: the starting ones, StartingSigmas) and moves its start to the scan's best point (a
// shift the scan cannot evaluate, the model failing at the start values, keeps its start).
// Prints one line per shift on `progress` (may be null).
// max_requests: the subsampling budget per clock (tests lower it).
std::vector<TimeShiftScan> ScanTimeShifts(const std::vector<Experiment>& experiments, const HistorySigmas& sigmas,
                                          Layout* layout, std::ostream* progress,
                                          double max_requests = kMaxScanRequests);

}  // namespace cablefit
