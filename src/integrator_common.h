// Shared machinery of the time integrators (src/integrate.h): option checks, the
// partition of [t0, t1] at the system's breakpoints, the divergence check that turns a
// non-finite or runaway state into a NumericalError naming the time and the component,
// the mixed error norm of the adaptive schemes, and the step-size rules that make a run
// land exactly on the end of every interval without leaving a sliver of a step.
//
// Nothing here depends on Ceres: an autodiff scalar arrives through the template
// parameter, and every decision (step size, acceptance, divergence) is taken on
// ValueOf(), so derivatives are those of the discrete scheme with its steps held fixed.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "src/enum_names.h"
#include "src/error.h"
#include "src/ode.h"

namespace cablefit {
namespace internal {

// A state component beyond this magnitude counts as diverged (integrate.h contract).
inline constexpr double kDivergenceBound = 1e12;
// An adaptive step below this fraction of t1 - t0 is an underflow.
inline constexpr double kMinRelativeStep = 1e-14;

inline const char* SchemeName(IntegratorKind kind) { return NameOf(kIntegratorNames, kind, "unknown"); }

// "%.10g", enough to tell neighbouring steps apart in a message.
inline std::string FormatNumber(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.10g", x);
  return buffer;
}

// True if every part of the scalar (value and, for autodiff types, derivatives) is
// finite.
template <typename T>
bool IsAllFinite(const T& x) {
  if (!std::isfinite(ValueOf(x))) return false;
  if constexpr (requires { x.v.allFinite(); }) {
    return x.v.allFinite();
  } else if constexpr (requires { x.derivatives().allFinite(); }) {
    return x.derivatives().allFinite();
  } else {
    return true;
  }
}

// All finite, and the value within the divergence bound.
template <typename T>
bool IsHealthy(const T& x) {
  return IsAllFinite(x) && std::abs(ValueOf(x)) <= kDivergenceBound;
}

// Describes the value of a bad scalar: "nan", "inf", "-inf" or the number.
template <typename T>
std::string DescribeValue(const T& x) {
  const double v = ValueOf(x);
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::abs(v) > kDivergenceBound) return FormatNumber(v) + " (beyond 1e12)";
  return FormatNumber(v) + " (with a non-finite derivative part)";
}

// Throws NumericalError if y has a non-finite component or one beyond 1e12; the message
// names the time, the first bad component, the step and the scheme.
template <class System, typename T>
void CheckState(const System& system, double t, const VectorX<T>& y, double h,
                IntegratorKind kind) {
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (!IsHealthy(y[i])) {
      throw NumericalError("integration diverged at t = " + FormatNumber(t) +
                           " s: " + system.DescribeComponent(static_cast<int>(i)) + " is " +
                           DescribeValue(y[i]) + " (step " + FormatNumber(h) + " s, " +
                           SchemeName(kind) + ")");
    }
  }
}

// The same for a slope f(t, y): only finiteness is required (a stiff system's slopes
// may legitimately exceed 1e12).
template <class System, typename T>
void CheckSlope(const System& system, double t, const VectorX<T>& f, double h,
                IntegratorKind kind) {
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    if (!IsAllFinite(f[i])) {
      throw NumericalError("integration diverged at t = " + FormatNumber(t) + " s: the rate of " +
                           system.DescribeComponent(static_cast<int>(i)) + " is " +
                           DescribeValue(f[i]) + " (step " + FormatNumber(h) + " s, " +
                           SchemeName(kind) + ")");
    }
  }
}

[[noreturn]] inline void ThrowMaxSteps(long max_steps, double t, double t0, double t1, double h,
                                       IntegratorKind kind) {
  throw NumericalError("integration exceeded max_steps = " + std::to_string(max_steps) +
                       " at t = " + FormatNumber(t) + " s of [" + FormatNumber(t0) + ", " +
                       FormatNumber(t1) + "] s (step " + FormatNumber(h) + " s, " +
                       SchemeName(kind) + ")");
}

// User mistakes in the options or arguments are InputErrors naming the value.
template <class System>
void ValidateArguments(const System& system, double t0, double t1, Eigen::Index y_size,
                       const IntegratorOptions& options) {
  auto fail = [](const std::string& what) { throw InputError("Integrate: " + what); };
  if (!std::isfinite(t0) || !std::isfinite(t1) || t1 < t0) {
    fail("need finite t0 <= t1, got t0 = " + FormatNumber(t0) + " s, t1 = " + FormatNumber(t1) +
         " s");
  }
  if (y_size != system.Size()) {
    fail("state has " + std::to_string(y_size) + " components but the system has " +
         std::to_string(system.Size()));
  }
  if (IsGiven(options.step_s) && !(options.step_s > 0 && std::isfinite(options.step_s))) {
    fail("step_s must be positive, got " + FormatNumber(options.step_s));
  }
  if (IsGiven(options.max_step_s) && !(options.max_step_s > 0)) {
    fail("max_step_s must be positive, got " + FormatNumber(options.max_step_s));
  }
  if (!(options.safety > 0 && std::isfinite(options.safety))) {
    fail("safety must be positive, got " + FormatNumber(options.safety));
  }
  if (IsGiven(options.rtol) && !(options.rtol >= 0 && std::isfinite(options.rtol))) {
    fail("rtol must be >= 0, got " + FormatNumber(options.rtol));
  }
  if (!(options.atol >= 0 && std::isfinite(options.atol))) {
    fail("atol must be >= 0, got " + FormatNumber(options.atol));
  }
  if (IsGiven(options.rtol) && options.rtol == 0 && options.atol == 0) {
    fail("rtol and atol are both 0");
  }
  if (options.reestimate_every < 1) {
    fail("reestimate_every must be >= 1, got " + std::to_string(options.reestimate_every));
  }
  if (options.max_steps < 1) {
    fail("max_steps must be >= 1, got " + std::to_string(options.max_steps));
  }
}

// The ends of the intervals of [t0, t1] between breakpoints: sorted, strictly inside
// (t0, t1) for all but the last, which is t1. Breakpoints within 1e-13 (t1 - t0) of t0,
// t1 or each other are merged so no interval is a sliver.
inline std::vector<double> SegmentEnds(std::vector<double> breakpoints, double t0, double t1) {
  const double tiny = 1e-13 * (t1 - t0);
  std::sort(breakpoints.begin(), breakpoints.end());
  std::vector<double> ends;
  for (double b : breakpoints) {
    if (!std::isfinite(b) || b <= t0 + tiny || b >= t1 - tiny) continue;
    if (!ends.empty() && b <= ends.back() + tiny) continue;
    ends.push_back(b);
  }
  ends.push_back(t1);
  return ends;
}

// The step to take from t towards the interval end b with step h at most: the rest of the
// interval if it fits in h (to a relative 1e-9, which absorbs round-off in the sum of
// equal steps), half of it if it fits in two steps (so the last step is never a sliver),
// else h. Every returned step is <= h (1 + 1e-9).
inline double StepTowards(double t, double b, double h) {
  const double rest = b - t;
  if (rest <= h * (1 + 1e-9)) return rest;
  if (rest < 2 * h) return 0.5 * rest;
  return h;
}

// A step that ends at b lands there exactly (no t + h round-off).
inline double Advance(double t, double h, double b) {
  return (b - t <= h * (1 + 1e-9)) ? b : t + h;
}

// Number of equal steps no longer than h (to a relative 1e-9) that cover length.
inline long EqualStepCount(double length, double h) {
  const double n = std::ceil(length / h * (1 - 1e-9));
  return std::max(1L, static_cast<long>(n));
}

// The step length from an imaginary-axis stability limit beta (h omega_max <= beta),
// scaled by safety; infinite if the system reports no frequency.
template <class System, typename T>
double StabilityStep(const System& system, double t, const VectorX<T>& y, double beta,
                     double safety) {
  const double omega = system.MaxFrequency(t, y.data());
  if (std::isnan(omega) || omega < 0 || std::isinf(omega)) {
    throw NumericalError("MaxFrequency returned " + FormatNumber(omega) +
                         " at t = " + FormatNumber(t) + " s");
  }
  if (omega == 0) return std::numeric_limits<double>::infinity();
  return safety * beta / omega;
}

// Mixed error norm of the adaptive schemes: RMS over components of
// err_i / (atol + rtol max(|y0_i|, |y1_i|)), on values only (err is the error estimate's
// value part). index_of_max receives the
// component with the largest weighted error.
template <typename T>
double ErrorNorm(const Eigen::VectorXd& err, const VectorX<T>& y0, const VectorX<T>& y1,
                 double rtol, double atol, Eigen::Index* index_of_max = nullptr) {
  double sum = 0, largest = -1;
  const Eigen::Index n = err.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double scale =
        std::max(atol + rtol * std::max(std::abs(ValueOf(y0[i])), std::abs(ValueOf(y1[i]))),
                 std::numeric_limits<double>::min());
    const double e = err[i] / scale;
    const double e2 = e * e;
    if (!(e2 <= largest) && index_of_max != nullptr) {  // also catches nan
      largest = std::isnan(e2) ? std::numeric_limits<double>::infinity() : e2;
      *index_of_max = i;
    }
    sum += e2;
  }
  if (n == 0) return 0;
  const double norm = std::sqrt(sum / static_cast<double>(n));
  return std::isnan(norm) ? std::numeric_limits<double>::infinity() : norm;
}

// Records an accepted step in the statistics.
inline void RecordStep(double h, IntegratorStats* stats) {
  if (stats->steps == 0) {
    stats->min_step_s = stats->max_step_s = h;
  } else {
    stats->min_step_s = std::min(stats->min_step_s, h);
    stats->max_step_s = std::max(stats->max_step_s, h);
  }
  ++stats->steps;
}

// Calls system.Rhs and counts it.
template <class System, typename T>
void EvaluateRhs(const System& system, double t, const VectorX<T>& y, VectorX<T>* f,
                 IntegratorStats* stats) {
  system.Rhs(t, y.data(), f->data());
  ++stats->rhs_evaluations;
}

// Hairer, Norsett & Wanner, Solving ODEs I (2nd ed.), §II.4 "automatic step size
// control", starting step: h0 from the sizes of y and f, one explicit Euler trial
// for the second derivative, h = (0.01 / max(d1, d2))^(1/order). Values only; one Rhs.
template <class System, typename T>
double InitialStep(const System& system, double t0, const VectorX<T>& y0, const VectorX<T>& f0,
                   int order, double rtol, double atol, double h_max, VectorX<T>* work_y,
                   VectorX<T>* work_f, IntegratorStats* stats) {
  const Eigen::Index n = y0.size();
  double d0 = 0, d1 = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sc =
        std::max(atol + rtol * std::abs(ValueOf(y0[i])), std::numeric_limits<double>::min());
    d0 += std::pow(ValueOf(y0[i]) / sc, 2);
    d1 += std::pow(ValueOf(f0[i]) / sc, 2);
  }
  d0 = std::sqrt(d0 / std::max<Eigen::Index>(n, 1));
  d1 = std::sqrt(d1 / std::max<Eigen::Index>(n, 1));
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, h_max);
  for (Eigen::Index i = 0; i < n; ++i) (*work_y)[i] = y0[i] + h0 * f0[i];
  EvaluateRhs(system, t0 + h0, *work_y, work_f, stats);
  double d2 = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sc =
        std::max(atol + rtol * std::abs(ValueOf(y0[i])), std::numeric_limits<double>::min());
    d2 += std::pow((ValueOf((*work_f)[i]) - ValueOf(f0[i])) / sc, 2);
  }
  d2 = std::sqrt(d2 / std::max<Eigen::Index>(n, 1)) / h0;
  if (!std::isfinite(d2)) return std::min(h0, h_max);
  const double dmax = std::max(d1, d2);
  const double h1 =
      (dmax <= 1e-15) ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dmax, 1.0 / (order + 1));
  return std::min({100 * h0, h1, h_max});
}

}  // namespace internal
}  // namespace cablefit
