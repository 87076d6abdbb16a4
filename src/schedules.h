// Prescribed functions of time: the winch schedule and the motion of the top (ship or
// anchor pin). Both are double: they are data, never fitted.
//
// Winch: the scheduled speed v(t) (unstretched d lambda/dt, or the stretched pay-out rate
// dl/dt, per winch.speed_reference) and its integral X(t) = int_0^t v dt.
//   ramp:  v = 0 for t < t0; v = V S((t - t0)/tr) for t0 <= t < t0 + tr; V after, with
//          S = (1 - cos(pi tau))/2 (cosine), 3 tau^2 - 2 tau^3 (smoothstep) or tau (linear);
//   table: a natural cubic spline through (t_k, v_k), constant outside the table.
// Top motion: U(t) fixed; harmonic U_i = U0_i + R(t - t0) A_i sin(2 pi (t - t0)/T + phi_i) per
//   axis for t >= t0, R(tau) = (1 - cos(pi tau / tr))/2 for tau < tr, else 1 (R = 1 without a
//   ramp: mooring.md §6); a ramp (a tow from rest), dU/dt = V S((t - t0)/tr) with the winch's
//   shapes S, V after, U = U0 + V tr int_0^tau S; or natural cubic splines through
//   tabulated (t_k, x_k, y_k).
#pragma once

#include <utility>
#include <vector>

#include "src/case_spec.h"

namespace cablefit {

// Natural cubic spline y(x) through strictly increasing x_k, held constant outside.
class CubicSpline {
 public:
  CubicSpline() = default;
  CubicSpline(std::vector<double> x, std::vector<double> y);
  double Value(double x) const;
  double Derivative(double x) const;
  // int_{x_0}^{x} y dx (extended by the constant end values outside the table).
  double Integral(double x) const;
  bool empty() const { return x_.empty(); }
  double front_x() const { return x_.front(); }
  const std::vector<double>& knots() const { return x_; }
  double back_x() const { return x_.back(); }

 private:
  int Segment(double x) const;
  std::vector<double> x_, y_, m_;   // m_: second derivatives at the knots
  std::vector<double> cumulative_;  // integral from x_0 to x_k
};

class WinchSchedule {
 public:
  explicit WinchSchedule(const WinchSpec& spec);
  double Speed(double t) const;         // v(t), m/s
  double Displacement(double t) const;  // X(t) = int_0^t v, m
  std::vector<double> Breakpoints() const;

 private:
  double RampShape(double tau) const;
  double RampShapeIntegral(double tau) const;
  WinchSpec spec_;
  CubicSpline table_;
};

class TopMotion {
 public:
  explicit TopMotion(const TopMotionSpec& spec);
  Vec2 Position(double t) const;
  Vec2 Velocity(double t) const;
  std::vector<double> Breakpoints() const;

 private:
  std::pair<double, double> Ramp(double tau) const;
  TopMotionSpec spec_;
  CubicSpline x_, y_;
};

}  // namespace cablefit
