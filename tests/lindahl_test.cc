// The Lindahl chain (data/cases/lindahl_T3.5s.toml, mooring.md §7 g) against MoorDyn's
// N = 320 run of the same test with the same coefficients (data/moordyn/LINDAHL_NOTES.md;
// the case's floor is a hundred times softer than MoorDyn's, 3e7 Pa/m, which moves the
// periodic state by 0.007% in its mean, docs/mooring.md "The floor's stiffness"):
// over the last three periods, the periodic steady state's mean tension within 0.5% and its
// maximum within 2% of MoorDyn's (the bounds; MoorDyn's own N = 160 -> 320 change
// is 0.01% in the mean and 0.02% in the peak, so its run is a converged reference to well
// inside them). And the state is periodic: the last two periods' peaks agree to 0.5%.
// Release only (the dynamics group): a 28 s run at 65 nodes, 3 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "src/case_file.h"
#include "src/simulation.h"
#include "tests/csv_table.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace lindahl_test {

struct PeriodStats {
  double mean = 0.0, max = 0.0;
};

// Mean and maximum of v over the periods (end - (k + 1) T, end - k T], k = 0, 1, 2.
std::vector<PeriodStats> LastPeriods(const std::vector<double>& t, const std::vector<double>& v, double period) {
  std::vector<PeriodStats> stats;
  for (int k = 2; k >= 0; --k) {
    const double lo = t.back() - (k + 1) * period, hi = t.back() - k * period;
    PeriodStats s;
    int count = 0;
    for (size_t i = 0; i < t.size(); ++i)
      if (t[i] > lo && t[i] <= hi) {
        s.mean += v[i];
        s.max = std::max(s.max, v[i]);
        ++count;
      }
    s.mean /= count;
    stats.push_back(s);
  }
  return stats;
}

TEST(Lindahl, PeriodicSteadyStateAgreesWithMoorDyn) {
  const double period = 3.5;
  const SimulationResult r = Simulate(ReadCaseFile(testing::DataPath("data/cases/lindahl_T3.5s.toml")));
  const testing::Table moordyn = testing::ReadTable(testing::DataPath("data/moordyn/lindahl_T3.5s_N320_dt5e-5.csv"));
  const std::vector<PeriodStats> ours = LastPeriods(r.time_s, r.top_tension_N, period);
  const std::vector<PeriodStats> theirs =
      LastPeriods(moordyn.Column("t_s"), moordyn.Column("fairlead_tension_N"), period);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(ours[k].mean, theirs[k].mean, 0.005 * theirs[k].mean) << "period " << k;
    EXPECT_NEAR(ours[k].max, theirs[k].max, 0.02 * theirs[k].max) << "period " << k;
  }
  EXPECT_NEAR(ours[2].max, ours[1].max, 0.005 * ours[1].max) << "not yet periodic";
}

}  // namespace lindahl_test
}  // namespace cablefit
