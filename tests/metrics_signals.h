// Reference signals of the validation-metric tests (metrics_test, compare_histories_test),
// analytic functions sampled on a uniform grid (reports/metrics.h, UniformSignal), so that
// the only errors left are the metrics' own:
//   decaying sine   m(t) = exp(-t/1.5) sin(2 pi t/1.2)   (the table's; extrema where tan(w t) = 1.5 w)
//   transient       x(t) = u^2 exp(-u) sin(w (t - 1)), u = (t - 1)/0.5, zero before t = 1: starts
//                   with zero value, slope and curvature and has decayed below 1e-13 by t = 20
//   bump            exp(-((t - center)/width)^2)
#pragma once

#include <cmath>
#include <complex>
#include <cstddef>
#include <functional>
#include <limits>
#include <numbers>

#include "reports/metrics.h"

namespace cablefit::testing {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kOmega = 2.0 * kPi / 1.2;  // rad/s, the table's 1.2 s period

inline double DecayingSine(double t) { return std::exp(-t / 1.5) * std::sin(kOmega * t); }

// d^2/dt^2 of exp(-t/a) sin(w t), a = 1.5.
inline double DecayingSineCurvature(double t) {
  const double a = 1.5;
  return std::exp(-t / a) * ((1.0 / (a * a) - kOmega * kOmega) * std::sin(kOmega * t) -
                             2.0 * kOmega / a * std::cos(kOmega * t));
}

// The energy integral of Transient(t)^2 dt: with t - 1 = u/2 and b = w/2, 1/4 (integral u^4
// e^-2u du - integral u^4 e^-2u cos(2 b u) du) = 1/4 (4!/2^5 - Re 4!/(2 - 2ib)^5).
inline double TransientEnergy() {
  const std::complex<double> s(2.0, -kOmega);
  return 0.25 * (24.0 / 32.0 - std::real(24.0 / std::pow(s, 5)));
}

// exp(-((t - center)/width)^2): the energy integral of a Bump is a^2 width sqrt(pi/2).
inline double Bump(double t, double center, double width) { return std::exp(-std::pow((t - center) / width, 2)); }

inline double Transient(double t) {
  if (t < 1.0) return 0.0;
  const double u = (t - 1.0) / 0.5;
  return u * u * std::exp(-u) * std::sin(kOmega * (t - 1.0));
}

inline UniformSignal Sample(const std::function<double(double)>& f, double t1, double t2, double dt) {
  UniformSignal s;
  s.t0 = t1;
  s.dt = dt;
  const size_t n = static_cast<size_t>(std::lround((t2 - t1) / dt)) + 1;
  for (size_t i = 0; i < n; ++i) s.value.push_back(f(s.Time(i)));
  return s;
}

}  // namespace cablefit::testing
