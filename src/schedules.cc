// Winch schedules, top motion and the natural cubic spline they share (see schedules.h).
#include "src/schedules.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "src/error.h"

namespace cablefit {

CubicSpline::CubicSpline(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
  const int k = static_cast<int>(x_.size());
  if (k < 2 || y_.size() != x_.size()) throw InputError("a spline table needs >= 2 (x, y) pairs");
  for (int i = 1; i < k; ++i)
    if (!(x_[i] > x_[i - 1])) throw InputError("a spline table's times must increase strictly");
  // Natural spline: tridiagonal system for the second derivatives (Thomas algorithm).
  m_.assign(k, 0.0);
  if (k > 2) {
    std::vector<double> c(k, 0.0), r(k, 0.0);
    for (int i = 1; i < k - 1; ++i) {
      const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
      const double a = h0 / 6, b = (h0 + h1) / 3, cc = h1 / 6;
      const double rhs = (y_[i + 1] - y_[i]) / h1 - (y_[i] - y_[i - 1]) / h0;
      const double denom = b - a * c[i - 1];
      c[i] = cc / denom;
      r[i] = (rhs - a * r[i - 1]) / denom;
    }
    for (int i = k - 2; i >= 1; --i) m_[i] = r[i] - c[i] * m_[i + 1];
  }
  cumulative_.assign(k, 0.0);
  for (int i = 0; i + 1 < k; ++i) {
    const double h = x_[i + 1] - x_[i];
    cumulative_[i + 1] =
        cumulative_[i] + h * (y_[i] + y_[i + 1]) / 2 - h * h * h * (m_[i] + m_[i + 1]) / 24;
  }
}

int CubicSpline::Segment(double x) const {
  const auto it = std::upper_bound(x_.begin(), x_.end(), x);
  const int i = static_cast<int>(it - x_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(x_.size()) - 2);
}

double CubicSpline::Value(double x) const {
  if (x <= x_.front()) return y_.front();
  if (x >= x_.back()) return y_.back();
  const int i = Segment(x);
  const double h = x_[i + 1] - x_[i], a = (x_[i + 1] - x) / h, b = (x - x_[i]) / h;
  return a * y_[i] + b * y_[i + 1] + ((a * a * a - a) * m_[i] + (b * b * b - b) * m_[i + 1]) * h * h / 6;
}

double CubicSpline::Derivative(double x) const {
  // The spline's own slope on [x_0, x_k] (ends included, so that a table that starts
  // moving is seen to move at its first time); 0 on the constant extensions outside.
  if (x < x_.front() || x > x_.back()) return 0.0;
  const int i = Segment(x);
  const double h = x_[i + 1] - x_[i], a = (x_[i + 1] - x) / h, b = (x - x_[i]) / h;
  return (y_[i + 1] - y_[i]) / h + ((1 - 3 * a * a) * m_[i] + (3 * b * b - 1) * m_[i + 1]) * h / 6;
}

double CubicSpline::Integral(double x) const {
  if (x <= x_.front()) return (x - x_.front()) * y_.front();
  if (x >= x_.back()) return cumulative_.back() + (x - x_.back()) * y_.back();
  const int i = Segment(x);
  const double h = x_[i + 1] - x_[i], u = x - x_[i];
  const double b = u / h, a = 1 - b;
  // int_{x_i}^{x} of the segment's cubic, written in a = (x_{i+1} - x)/h, b = (x - x_i)/h.
  const double lin = h * (y_[i] * (1 - a * a) / 2 + y_[i + 1] * b * b / 2);
  const double cub = h * h * h / 6 *
                     (m_[i] * (-(a * a * a * a) / 4 + a * a / 2 - 0.25) +
                      m_[i + 1] * (b * b * b * b / 4 - b * b / 2));
  return cumulative_[i] + lin + cub;
}

WinchSchedule::WinchSchedule(const WinchSpec& spec) : spec_(spec) {
  if (spec_.kind == WinchKind::kTable) table_ = CubicSpline(spec_.table_time_s, spec_.table_speed_m_s);
}

namespace {

// S(tau) and int_0^tau S of a ramp's shape, tau in [0, 1].
double RampShapeValue(RampShape shape, double tau) {
  switch (shape) {
    case RampShape::kCosine: return 0.5 * (1 - std::cos(std::numbers::pi * tau));
    case RampShape::kSmoothStep: return tau * tau * (3 - 2 * tau);
    case RampShape::kLinear: return tau;
  }
  return tau;
}

double RampShapeIntegralValue(RampShape shape, double tau) {
  switch (shape) {
    case RampShape::kCosine: return 0.5 * (tau - std::sin(std::numbers::pi * tau) / std::numbers::pi);
    case RampShape::kSmoothStep: return tau * tau * tau * (1 - tau / 2);
    case RampShape::kLinear: return tau * tau / 2;
  }
  return tau * tau / 2;
}

// The fraction of the final speed at t, and the distance covered by then per unit of it.
std::pair<double, double> RampFractionAndDistance(RampShape shape, double start, double rise, double t) {
  if (t <= start) return {0.0, 0.0};
  if (rise <= 0) return {1.0, t - start};
  const double tau = (t - start) / rise;
  if (tau < 1.0) return {RampShapeValue(shape, tau), rise * RampShapeIntegralValue(shape, tau)};
  return {1.0, rise * RampShapeIntegralValue(shape, 1.0) + (t - start - rise)};
}

}  // namespace

double WinchSchedule::RampShape(double tau) const { return RampShapeValue(spec_.shape, tau); }

double WinchSchedule::RampShapeIntegral(double tau) const { return RampShapeIntegralValue(spec_.shape, tau); }

double WinchSchedule::Speed(double t) const {
  switch (spec_.kind) {
    case WinchKind::kFixed: return 0.0;
    case WinchKind::kTable: return table_.Value(t);
    case WinchKind::kRamp: break;
  }
  if (t <= spec_.start_s) return 0.0;
  if (spec_.rise_time_s <= 0 || t >= spec_.start_s + spec_.rise_time_s) return spec_.speed_m_s;
  return spec_.speed_m_s * RampShape((t - spec_.start_s) / spec_.rise_time_s);
}

double WinchSchedule::Displacement(double t) const {
  switch (spec_.kind) {
    case WinchKind::kFixed: return 0.0;
    case WinchKind::kTable: return table_.Integral(t) - table_.Integral(0.0);
    case WinchKind::kRamp: break;
  }
  auto from_start = [&](double tt) {
    if (tt <= spec_.start_s) return 0.0;
    const double tr = spec_.rise_time_s;
    if (tr <= 0) return spec_.speed_m_s * (tt - spec_.start_s);
    if (tt < spec_.start_s + tr) return spec_.speed_m_s * tr * RampShapeIntegral((tt - spec_.start_s) / tr);
    return spec_.speed_m_s * (tr * RampShapeIntegral(1.0) + (tt - spec_.start_s - tr));
  };
  return from_start(t) - from_start(0.0);
}

std::vector<double> WinchSchedule::Breakpoints() const {
  switch (spec_.kind) {
    case WinchKind::kFixed: return {};
    case WinchKind::kTable: return {table_.front_x(), table_.back_x()};
    case WinchKind::kRamp: return {spec_.start_s, spec_.start_s + spec_.rise_time_s};
  }
  return {};
}

TopMotion::TopMotion(const TopMotionSpec& spec) : spec_(spec) {
  if (spec_.kind == TopMotionKind::kTable) {
    x_ = CubicSpline(spec_.table_time_s, spec_.table_x_m);
    y_ = CubicSpline(spec_.table_time_s, spec_.table_y_m);
  }
}

// The harmonic motion's ramp R(tau) and dR/dtau (1 and 0 without a ramp).
std::pair<double, double> TopMotion::Ramp(double tau) const {
  if (spec_.ramp_s <= 0.0 || tau >= spec_.ramp_s) return {1.0, 0.0};
  const double k = std::numbers::pi / spec_.ramp_s;
  return {0.5 * (1.0 - std::cos(k * tau)), 0.5 * k * std::sin(k * tau)};
}

Vec2 TopMotion::Position(double t) const {
  switch (spec_.kind) {
    case TopMotionKind::kFixed: return spec_.position_m;
    case TopMotionKind::kTable: return {x_.Value(t), y_.Value(t)};
    case TopMotionKind::kRamp: {
      const double distance = RampFractionAndDistance(spec_.shape, spec_.start_s, spec_.rise_time_s, t).second;
      return {spec_.position_m[0] + spec_.velocity_m_s[0] * distance,
              spec_.position_m[1] + spec_.velocity_m_s[1] * distance};
    }
    case TopMotionKind::kHarmonic: break;
  }
  if (t < spec_.start_s) return spec_.position_m;
  const double tau = t - spec_.start_s, w = 2 * std::numbers::pi / spec_.period_s;
  const double r = Ramp(tau).first;
  Vec2 u = spec_.position_m;
  for (int i = 0; i < 2; ++i) u[i] += r * spec_.amplitude_m[i] * std::sin(w * tau + spec_.phase_rad[i]);
  return u;
}

Vec2 TopMotion::Velocity(double t) const {
  switch (spec_.kind) {
    case TopMotionKind::kFixed: return {0.0, 0.0};
    case TopMotionKind::kTable: return {x_.Derivative(t), y_.Derivative(t)};
    case TopMotionKind::kRamp: {
      const double fraction = RampFractionAndDistance(spec_.shape, spec_.start_s, spec_.rise_time_s, t).first;
      return {spec_.velocity_m_s[0] * fraction, spec_.velocity_m_s[1] * fraction};
    }
    case TopMotionKind::kHarmonic: break;
  }
  if (t < spec_.start_s) return {0.0, 0.0};
  const double tau = t - spec_.start_s, w = 2 * std::numbers::pi / spec_.period_s;
  const auto [r, dr] = Ramp(tau);
  Vec2 v;
  for (int i = 0; i < 2; ++i) {
    const double phase = w * tau + spec_.phase_rad[i];
    v[i] = spec_.amplitude_m[i] * (dr * std::sin(phase) + r * w * std::cos(phase));
  }
  return v;
}

std::vector<double> TopMotion::Breakpoints() const {
  switch (spec_.kind) {
    case TopMotionKind::kFixed: return {};
    case TopMotionKind::kTable: return x_.knots();  // dU/dt is only C^1 across knots
    case TopMotionKind::kRamp: return {spec_.start_s, spec_.start_s + spec_.rise_time_s};
    case TopMotionKind::kHarmonic:  // the ramp's end: its acceleration jumps there
      if (spec_.ramp_s > 0.0) return {spec_.start_s, spec_.start_s + spec_.ramp_s};
      return {spec_.start_s};
  }
  return {};
}

}  // namespace cablefit
