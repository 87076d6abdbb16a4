// Gaps in a measured record and the error that can still be measured across them: a
// value_window (docs/experiment-format.md) keeps one regime of a record and leaves holes
// where the metrics of reports/metrics.h, which work on one uniform grid, would judge
// values interpolated over what was never measured.
//
//   gap: t_{i+1} - t_i > kGapFactor median(t_{k+1} - t_k)
//   RMS error at the samples: sqrt(mean_i (c(t_i) - m_i)^2), c linear on its grid.
#pragma once

#include <vector>

#include "reports/metrics.h"

namespace cablefit {

// Gaps: spacings above kGapFactor times the median spacing (a value_window's
// cut-outs, a logger's dropouts), across which a uniform grid would interpolate values
// that were never measured, and every metric on it would judge them.
inline constexpr double kGapFactor = 10.0;
struct RecordGaps {
  int count = 0;
  double largest_s = 0.0;
};
RecordGaps FindGaps(const std::vector<double>& time_s);

// RMS of computed - measured at the measured samples (the computed signal interpolated
// linearly on its grid): the error of a gapped record where a grid has none to offer.
// Samples outside the computed signal's span are skipped; NaN if none is inside.
double RmsErrorAtSamples(const std::vector<double>& time_s, const std::vector<double>& value,
                         const UniformSignal& computed);

}  // namespace cablefit
