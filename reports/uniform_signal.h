// A history sampled uniformly, value[i] at t0 + i dt, as the validation metrics
// (reports/metrics.h) and the extrema (reports/extrema.h) take it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace cablefit {

// A history sampled uniformly: value[i] at t0 + i dt.
struct UniformSignal {
  double t0 = 0.0;
  double dt = 0.0;
  std::vector<double> value;
  double Time(size_t i) const { return t0 + static_cast<double>(i) * dt; }
  double End() const { return value.empty() ? t0 : Time(value.size() - 1); }
};

// Throws InputError, `what` first, unless s has samples, a finite t0, a positive finite dt
// and finite values.
void CheckUniformSignal(const UniformSignal& s, const std::string& what);

}  // namespace cablefit
