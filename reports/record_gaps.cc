// Gaps in a measured record (see record_gaps.h).
#include "reports/record_gaps.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace cablefit {
namespace {

constexpr double kOnGrid = 1e-9;  // of a grid step: a sample at the grid's end is on it

}  // namespace

RecordGaps FindGaps(const std::vector<double>& time_s) {
  RecordGaps gaps;
  if (time_s.size() < 3) return gaps;
  std::vector<double> spacing(time_s.size() - 1);
  for (size_t i = 0; i + 1 < time_s.size(); ++i) spacing[i] = time_s[i + 1] - time_s[i];
  std::vector<double> sorted = spacing;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (double h : spacing)
    if (h > kGapFactor * median) {
      ++gaps.count;
      gaps.largest_s = std::max(gaps.largest_s, h);
    }
  return gaps;
}

double RmsErrorAtSamples(const std::vector<double>& time_s, const std::vector<double>& value,
                         const UniformSignal& computed) {
  double sum = 0.0;
  size_t n = 0;
  if (computed.value.size() < 2 || !(computed.dt > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double last = static_cast<double>(computed.value.size() - 1);
  for (size_t i = 0; i < time_s.size() && i < value.size(); ++i) {
    const double x = (time_s[i] - computed.t0) / computed.dt;
    if (!(x >= -kOnGrid && x <= last + kOnGrid)) continue;
    const double clamped = std::clamp(x, 0.0, last);
    const size_t k = std::min(static_cast<size_t>(clamped), computed.value.size() - 2);
    const double f = clamped - static_cast<double>(k);
    const double c = (1.0 - f) * computed.value[k] + f * computed.value[k + 1];
    sum += (c - value[i]) * (c - value[i]);
    ++n;
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace cablefit
