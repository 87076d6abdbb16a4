// Gaps in a measured record (reports/record_gaps.h): a value_window's cut-outs are found
// and measured, the uneven spacing of a digitized curve is not a gap, and the RMS error at
// the samples is the plain RMS of the differences (exact for a computed signal linear
// between its grid points).
#include "reports/record_gaps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace record_gaps_test {

TEST(RecordGaps, CutOutsAreFoundAndUnevenSpacingIsNot) {
  // Every 1 ms over 0-1 s, with 0.2-0.5 s and 0.7-0.75 s cut out.
  std::vector<double> t;
  for (int i = 0; i <= 1000; ++i) {
    const double x = i * 1e-3;
    if ((x > 0.2 + 1e-9 && x < 0.5 - 1e-9) || (x > 0.7 + 1e-9 && x < 0.75 - 1e-9)) continue;
    t.push_back(x);
  }
  const RecordGaps gaps = FindGaps(t);
  EXPECT_EQ(gaps.count, 2);
  EXPECT_NEAR(gaps.largest_s, 0.3, 1e-12);
  // Spacings growing by 1.2x per sample: uneven, but no spacing is 10x the median.
  std::vector<double> uneven = {0.0};
  for (int i = 0; i < 12; ++i) uneven.push_back(uneven.back() + 0.01 * std::pow(1.2, i));
  EXPECT_EQ(FindGaps(uneven).count, 0);
  EXPECT_EQ(FindGaps({0.0, 5.0}).count, 0);  // too few samples to tell
}

TEST(RecordGaps, RmsErrorAtTheSamples) {
  UniformSignal computed;
  computed.t0 = 0.0;
  computed.dt = 0.1;
  for (int i = 0; i <= 10; ++i) computed.value.push_back(2.0 * computed.Time(i));  // c = 2 t
  // Measured at 0.05 (c = 0.1), 0.42 (0.84) and 0.9 (1.8), each off by 0.3, -0.4, 0; one
  // sample past the end (1.5 s) is skipped.
  const std::vector<double> t = {0.05, 0.42, 0.9, 1.5};
  const std::vector<double> m = {0.1 - 0.3, 0.84 + 0.4, 1.8, 7.0};
  EXPECT_NEAR(RmsErrorAtSamples(t, m, computed), std::sqrt((0.09 + 0.16) / 3.0), 1e-12);
  EXPECT_TRUE(std::isnan(RmsErrorAtSamples({2.0}, {1.0}, computed)));
}

}  // namespace record_gaps_test
}  // namespace cablefit
