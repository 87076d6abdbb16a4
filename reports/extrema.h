// Local extrema of a uniformly sampled history, for the validation metrics' phase and
// amplitude errors (reports/metrics.h, docs/metrics.md): turning points whose topographic
// prominence (the height above the higher of the two bases, a base being the lowest point
// between the peak and the nearest higher one on that side, or the window's edge; as
// scipy's peak_prominences) exceeds a threshold, each refined by the parabola through it and
// its two neighbours: vertex offset = (x_{i-1} - x_{i+1}) / (2 (x_{i-1} - 2 x_i + x_{i+1})).
#pragma once

#include <cstddef>
#include <vector>

#include "reports/uniform_signal.h"

namespace cablefit {

struct Extremum {
  double time_s = 0.0;
  double value = 0.0;
  bool maximum = false;  // else a minimum
};

// Local extrema of a signal, refined by a parabola through the sample and its neighbours,
// keeping only those whose prominence (topographic: the height above the higher of the two
// lowest points between it and the nearest higher extremum, or the edge, on each side)
// exceeds min_prominence: noise and digitizing ripple do not count.
std::vector<Extremum> FindExtrema(const UniformSignal& signal, double min_prominence);

// The parabola through sample i of s and its neighbours: its vertex (the offset in samples
// clamped to [-1/2, 1/2]); the sample itself at an end of the signal.
Extremum RefinedExtremum(const UniformSignal& s, std::size_t i, bool maximum);

}  // namespace cablefit
