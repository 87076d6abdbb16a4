// Extrema and their prominence (see extrema.h).
#include "reports/extrema.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "src/error.h"

namespace cablefit {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// For each element of x, the minimum of x strictly between it and the nearest earlier element
// that is strictly larger (or the start): the left base of a peak in the topographic sense.
// Monotonic stack, O(n); equal peaks do not stop the search.
std::vector<double> LeftBases(const std::vector<double>& x) {
  struct Entry {
    double value;
    double min_after;  // min of the elements after this entry, up to the next entry above it
  };
  std::vector<Entry> stack;
  double min_before_bottom = kInfinity;
  std::vector<double> base(x.size(), kInfinity);
  for (size_t j = 0; j < x.size(); ++j) {
    double merged = kInfinity;
    while (!stack.empty() && stack.back().value <= x[j]) {
      merged = std::min({merged, stack.back().value, stack.back().min_after});
      stack.pop_back();
    }
    double& below = stack.empty() ? min_before_bottom : stack.back().min_after;
    below = std::min(below, merged);
    base[j] = below;
    stack.push_back({x[j], kInfinity});
  }
  return base;
}

// Topographic prominence of each element as a peak of x: its height above the higher of its
// left and right bases.
std::vector<double> PeakProminence(const std::vector<double>& x) {
  const std::vector<double> left = LeftBases(x);
  std::vector<double> reversed(x.rbegin(), x.rend());
  std::vector<double> right = LeftBases(reversed);
  std::reverse(right.begin(), right.end());
  std::vector<double> prominence(x.size());
  for (size_t j = 0; j < x.size(); ++j) prominence[j] = x[j] - std::max(left[j], right[j]);
  return prominence;
}

}  // namespace

Extremum RefinedExtremum(const UniformSignal& s, size_t i, bool maximum) {
  Extremum e{s.Time(i), s.value[i], maximum};
  if (i == 0 || i + 1 >= s.value.size()) return e;
  const double before = s.value[i - 1], at = s.value[i], after = s.value[i + 1];
  const double curvature = before - 2.0 * at + after;  // nonzero for a strict extremum; guarded anyway
  const double offset = curvature != 0 ? std::clamp(0.5 * (before - after) / curvature, -0.5, 0.5) : 0.0;
  e.time_s += offset * s.dt;
  e.value = at - 0.25 * (before - after) * offset;
  return e;
}

// Extrema: runs of equal samples are one point (a flat top's middle); a turning point is a run
// higher (lower) than both neighbouring runs. Prominence is topographic (as scipy's
// peak_prominences): the height above the higher of the two bases, a base being the lowest point
// between the peak and the nearest higher one on that side (or the window's edge). A ripple on a
// large swing has small prominence; the swing's top sample has the swing's. Extrema that survive
// are made to alternate by keeping the more extreme of two consecutive ones of the same kind
// (possible only with exactly equal bases).
std::vector<Extremum> FindExtrema(const UniformSignal& signal, double min_prominence) {
  CheckUniformSignal(signal, "FindExtrema");
  if (!(min_prominence >= 0) || !std::isfinite(min_prominence))
    throw InputError("FindExtrema: min_prominence = " + FormatNumber(min_prominence, 10) + " must be >= 0 and finite");
  const std::vector<double>& x = signal.value;
  struct Run {
    size_t first, last;
    double value;
  };
  std::vector<Run> runs;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!runs.empty() && x[i] == runs.back().value)
      runs.back().last = i;
    else
      runs.push_back({i, i, x[i]});
  }
  // The turning sequence: the two edges (bases can end there) and the interior turning runs.
  std::vector<size_t> turning;  // indices into runs
  for (size_t r = 0; r < runs.size(); ++r) {
    const bool edge = r == 0 || r + 1 == runs.size();
    if (edge || (runs[r - 1].value < runs[r].value) == (runs[r + 1].value < runs[r].value)) turning.push_back(r);
  }
  std::vector<double> height(turning.size()), depth(turning.size());
  for (size_t j = 0; j < turning.size(); ++j) {
    height[j] = runs[turning[j]].value;
    depth[j] = -height[j];
  }
  const std::vector<double> prominence_as_maximum = PeakProminence(height);
  const std::vector<double> prominence_as_minimum = PeakProminence(depth);

  std::vector<Extremum> out;
  for (size_t j = 1; j + 1 < turning.size(); ++j) {
    const Run& run = runs[turning[j]];
    const bool maximum = runs[turning[j] - 1].value < run.value;
    if (!((maximum ? prominence_as_maximum[j] : prominence_as_minimum[j]) > min_prominence)) continue;
    Extremum e;
    e.maximum = maximum;
    if (run.first == run.last) {
      e = RefinedExtremum(signal, run.first, maximum);
    } else {
      e.time_s = 0.5 * (signal.Time(run.first) + signal.Time(run.last));
      e.value = run.value;
    }
    if (!out.empty() && out.back().maximum == maximum) {
      if (maximum ? e.value > out.back().value : e.value < out.back().value) out.back() = e;
      continue;
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace cablefit
