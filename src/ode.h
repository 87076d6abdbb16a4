// The contract between an ODE system dy/dt = f(t, y) and the time integrators
// (src/integrate.h), and the dense output through which results are sampled.
//
// A System provides, for its scalar type T (double, or an autodiff type such as
// ceres::Jet, which arrives only through the template parameter):
//   using Scalar = T;
//   int Size() const;
//   void Rhs(double t, const T* y, T* dydt) const;        // may throw cablefit::Error
//   double MaxFrequency(double t, const T* y) const;      // estimate of the spectral
//        radius of df/dy (rad/s), for the explicit schemes' stability cap
//   std::vector<double> Breakpoints() const;             // times where f has a kink:
//        integrators land on them exactly
//   std::string DescribeComponent(int i) const;          // "node 3 velocity y", for errors
// and, for the implicit scheme (double only):
//   void Jacobian(double t, const double* y, Eigen::MatrixXd* J) const;   // df/dy
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "src/case_spec.h"

namespace cablefit {

template <typename T>
using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// The value part of a scalar: itself for double, .a for ceres::Jet, .value() for
// Eigen's AutoDiffScalar. Step sizes and error norms are computed from values only, so
// derivatives are those of the discrete scheme with its steps held fixed.
inline double ValueOf(double x) { return x; }
template <typename T>
double ValueOf(const T& x) {
  if constexpr (requires { x.a; }) {
    return static_cast<double>(x.a);
  } else {
    return static_cast<double>(x.value());
  }
}

// One accepted step [t0, t1] with the end values and slopes: the cubic Hermite
// interpolant through them is the dense output (local error O(h^4), uniformly valid for
// every scheme here, and it needs no scheme-specific interpolation coefficients).
template <typename T>
struct DenseStep {
  double t0, t1;
  const VectorX<T>* y0;
  const VectorX<T>* f0;
  const VectorX<T>* y1;
  const VectorX<T>* f1;

  // y(t) for t in [t0, t1]. Writes into out (resized).
  void Evaluate(double t, VectorX<T>* out) const {
    const double h = t1 - t0;
    const double s = (h > 0) ? (t - t0) / h : 1.0;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
    const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    *out = h00 * (*y0) + (h10 * h) * (*f0) + h01 * (*y1) + (h11 * h) * (*f1);
  }
  // dy/dt(t), the derivative of the same interpolant.
  void EvaluateDerivative(double t, VectorX<T>* out) const {
    const double h = t1 - t0;
    const double s = (h > 0) ? (t - t0) / h : 1.0;
    const double s2 = s * s;
    const double d00 = (6 * s2 - 6 * s) / h, d10 = 3 * s2 - 4 * s + 1;
    const double d01 = (-6 * s2 + 6 * s) / h, d11 = 3 * s2 - 2 * s;
    *out = d00 * (*y0) + d10 * (*f0) + d01 * (*y1) + d11 * (*f1);
  }
};

struct IntegratorOptions {
  IntegratorKind kind = IntegratorKind::kRk4;
  double step_s = kNotGiven;  // fixed-step schemes; not given: safety * limit / omega_max
  double safety = 0.8;        // fraction of the scheme's imaginary-axis stability limit
  double rtol = 1e-6;         // adaptive schemes: per-component tolerance
  double atol = 1e-9;
  double max_step_s = kNotGiven;  // upper bound on any step (e.g. the output interval)
  // Steps between MaxFrequency estimates. Every step by default: omega_max grows like
  // 1/lambda during reel-in, and an estimate (one D P product) costs far less than a step.
  int reestimate_every = 1;
  long max_steps = 50'000'000;    // a run that needs more stops with an error
};

struct IntegratorStats {
  long steps = 0;
  long rejected_steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long lu_factorizations = 0;
  long newton_iterations = 0;
  double min_step_s = 0.0;
  double max_step_s = 0.0;
};

}  // namespace cablefit
