// The small ODE systems with closed-form solutions and the helpers shared by the
// integrator tests (tests/integrators_test.cc: orders, dense output, breakpoints;
// tests/integrator_limits_test.cc: stiffness, divergence, stability caps, Jets, SDIRK3's
// retries). Reference solutions (all closed form):
//   oscillator      x'' = -w^2 x:   x = x0 cos wt + (v0/w) sin wt
//   growth          y' = y cos t:   y = y0 exp(sin t)
//   stiff           y' = A y, eig(A) = {-1, -1e4}: y = sum of the two decaying modes
//   kink            y' = max(0, t - tb):  y = y0 + max(0, t - tb)^2 / 2
//   blow-up         y' = y^2, y(0) = 1:   y = 1 / (1 - t), singular at t = 1
#pragma once

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include "src/error.h"
#include "src/integrate.h"
#include "src/integrator_sdirk3.h"
#include "src/ode.h"

namespace cablefit::integrator_testing {


using Jet2 = ceres::Jet<double, 2>;

// ---------------------------------------------------------------------------------------
// Test systems.

template <typename T>
class Oscillator {
 public:
  using Scalar = T;
  explicit Oscillator(T omega) : omega_(omega) {}
  int Size() const { return 2; }
  void Rhs(double, const T* y, T* f) const {
    f[0] = y[1];
    f[1] = -(omega_ * omega_) * y[0];
  }
  double MaxFrequency(double, const T*) const { return ValueOf(omega_); }
  std::vector<double> Breakpoints() const { return {}; }
  std::string DescribeComponent(int i) const {
    return i == 0 ? "oscillator position" : "oscillator velocity";
  }
  void Jacobian(double, const double*,
                Eigen::MatrixXd* J) const requires std::is_same_v<T, double> {
    *J << 0, 1, -omega_ * omega_, 0;
  }
  // The exact (x, v) at t from (x0, v0) at 0.
  static Eigen::Vector2d Exact(double omega, double x0, double v0, double t) {
    return {x0 * std::cos(omega * t) + v0 / omega * std::sin(omega * t),
            -x0 * omega * std::sin(omega * t) + v0 * std::cos(omega * t)};
  }

 private:
  T omega_;
};

// y' = y cos t (nonlinear in t, linear in y): y = y0 exp(sin t). No Jacobian method, so
// SDIRK3 uses its finite-difference Jacobian here.
class Growth {
 public:
  using Scalar = double;
  int Size() const { return 1; }
  void Rhs(double t, const double* y, double* f) const { f[0] = y[0] * std::cos(t); }
  double MaxFrequency(double t, const double*) const { return std::abs(std::cos(t)); }
  std::vector<double> Breakpoints() const { return {}; }
  std::string DescribeComponent(int) const { return "growth y"; }
  static double Exact(double y0, double t) { return y0 * std::exp(std::sin(t)); }
};

// y' = A y with A = P diag(-1, -1e4) P, P = [1 1; 1 -1] / sqrt(2).
class StiffLinear {
 public:
  using Scalar = double;
  static constexpr double kSlow = -1.0, kFast = -1e4;
  int Size() const { return 2; }
  void Rhs(double, const double* y, double* f) const {
    f[0] = a_ * y[0] + b_ * y[1];
    f[1] = b_ * y[0] + a_ * y[1];
  }
  double MaxFrequency(double, const double*) const { return -kFast; }
  std::vector<double> Breakpoints() const { return {}; }
  std::string DescribeComponent(int i) const { return "stiff y" + std::to_string(i); }
  void Jacobian(double, const double*, Eigen::MatrixXd* J) const { *J << a_, b_, b_, a_; }
  static Eigen::Vector2d Exact(const Eigen::Vector2d& y0, double t) {
    const double slow = 0.5 * (y0[0] + y0[1]) * std::exp(kSlow * t);
    const double fast = 0.5 * (y0[0] - y0[1]) * std::exp(kFast * t);
    return {slow + fast, slow - fast};
  }

 private:
  double a_ = 0.5 * (kSlow + kFast), b_ = 0.5 * (kSlow - kFast);
};

// y' = max(0, t - tb): f has a kink at tb. On each side y is a quadratic in t, which every
// scheme here integrates exactly, so a run that lands on tb (and restarts ABM4 there) is
// exact to round-off, while a step across tb would make an O(h^2) error.
class Kink {
 public:
  using Scalar = double;
  explicit Kink(double tb) : tb_(tb) {}
  int Size() const { return 1; }
  void Rhs(double t, const double*, double* f) const { f[0] = std::max(0.0, t - tb_); }
  double MaxFrequency(double, const double*) const { return 1.0; }
  // Unsorted and partly outside the run on purpose.
  std::vector<double> Breakpoints() const { return {7.0, tb_, -1.0}; }
  std::string DescribeComponent(int) const { return "kink y"; }
  void Jacobian(double, const double*, Eigen::MatrixXd* J) const { J->setZero(); }
  double Exact(double y0, double t) const {
    const double d = std::max(0.0, t - tb_);
    return y0 + 0.5 * d * d;
  }

 private:
  double tb_;
};

// y' = y^2 from y(0) = 1: y = 1/(1 - t) blows up at t = 1.
class BlowUp {
 public:
  using Scalar = double;
  int Size() const { return 1; }
  void Rhs(double, const double* y, double* f) const { f[0] = y[0] * y[0]; }
  double MaxFrequency(double, const double* y) const { return 2 * std::abs(y[0]); }
  std::vector<double> Breakpoints() const { return {}; }
  std::string DescribeComponent(int) const { return "blow-up amplitude"; }
  void Jacobian(double, const double* y, Eigen::MatrixXd* J) const { (*J)(0, 0) = 2 * y[0]; }
};

// y' = -y^3 from y(0) = 1 (y = 1/sqrt(1 + 2t)), on a model that, like the cable's
// stretch check, throws NumericalError outside |y| <= 2. With a 10 s step SDIRK3's first
// stage iterate z + h gamma f(y0) = 1 - 4.36 leaves that domain: the Newton iteration
// has failed, not the integration.
class BoundedCubicDecay {
 public:
  using Scalar = double;
  int Size() const { return 1; }
  void Rhs(double, const double* y, double* f) const {
    if (std::abs(y[0]) > 2.0) throw NumericalError("decay amplitude out of its domain");
    f[0] = -y[0] * y[0] * y[0];
  }
  double MaxFrequency(double, const double* y) const { return 3 * y[0] * y[0]; }
  std::vector<double> Breakpoints() const { return {}; }
  std::string DescribeComponent(int) const { return "decay amplitude"; }
  void Jacobian(double, const double* y, Eigen::MatrixXd* J) const { (*J)(0, 0) = -3 * y[0] * y[0]; }
};

// ---------------------------------------------------------------------------------------
// Helpers.

const char* Name(IntegratorKind kind) { return internal::SchemeName(kind); }

IntegratorOptions Options(IntegratorKind kind, double step_s = kNotGiven) {
  IntegratorOptions options;
  options.kind = kind;
  options.step_s = step_s;
  return options;
}

// Options that make BS3 a fixed-step method: the controller always asks for more than
// max_step_s (huge tolerances, so nothing is ever rejected) and the step is capped there.
IntegratorOptions Bs3Fixed(double h) {
  IntegratorOptions options = Options(IntegratorKind::kBs3);
  options.rtol = 1e3;
  options.atol = 1e3;
  options.max_step_s = h;
  return options;
}

// Records every step and checks the observer contract on the fly: steps in time order,
// contiguous, values finite.
template <typename T>
struct StepRecorder {
  std::vector<double> starts, ends;
  bool all_finite = true;
  void operator()(const DenseStep<T>& step) {
    if (!ends.empty()) {
      EXPECT_EQ(step.t0, ends.back()) << "gap or overlap between steps";
    }
    EXPECT_GT(step.t1, step.t0);
    for (const VectorX<T>* v : {step.y0, step.f0, step.y1, step.f1}) {
      for (Eigen::Index i = 0; i < v->size(); ++i) {
        if (!std::isfinite(ValueOf((*v)[i]))) all_finite = false;
      }
    }
    starts.push_back(step.t0);
    ends.push_back(step.t1);
  }
};

auto NoObserver() {
  return [](const auto&) {};
}

double GrowthError(const IntegratorOptions& options, double t1) {
  Growth system;
  VectorX<double> y(1);
  y << 1.0;
  Integrate(system, 0.0, t1, &y, options, NoObserver());
  return std::abs(y[0] - Growth::Exact(1.0, t1));
}

// Parses the number after "t = " in a message.
double TimeInMessage(const std::string& message) {
  const auto at = message.find("t = ");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(message.c_str() + at + 4, nullptr);
}

}  // namespace cablefit::integrator_testing
