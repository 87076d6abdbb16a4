// SampleModel's definition (declared and explained in src/model_sampler.h). Included by
// src/model_sampler.cc (double) and by the fit's Jet passes (fit/experiment_cost.cc).
#pragma once

#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>
#include <vector>

#include "src/cable_model_impl.h"
#include "src/error.h"
#include "src/initial_state.h"
#include "src/model_integration.h"
#include "src/model_sampler.h"
#include "src/spectral_mesh.h"

namespace cablefit {

// The quantity of a request from a model evaluation's workspace.
template <typename S>
S QuantityOf(const CableWorkspace<S>& w, Quantity q) {
  const int n = static_cast<int>(w.te.size()) - 1;
  switch (q) {
    case Quantity::kTopTension: return w.te[n];
    case Quantity::kSphereTension: return w.te[0];
    case Quantity::kSphereX: return w.px[0];
    case Quantity::kSphereY: return w.py[0];
    case Quantity::kSphereVx: return w.vx[0];
    case Quantity::kSphereVy: return w.vy[0];
  }
  return w.te[n];
}

inline double ValuePart(double x) { return x; }
template <typename T>
double ValuePart(const T& x) {
  return x.a;
}

template <typename T>
ModelSamples<T> SampleModel(const CaseSpec& spec_in, const Coefficients<T>& c,
                            const std::vector<SampleRequest>& requests, TimeDerivatives time_derivatives) {
  constexpr bool kJet = !std::is_same_v<T, double>;
  Coefficients<double> values;
  for (int k = 0; k < kNumCoefficients; ++k) values[k] = ValuePart(c[k]);
  double last = 0.0;
  for (const SampleRequest& r : requests) last = std::max(last, r.time_s);
  const CaseSpec spec = ModelCase(spec_in, values, last);
  const CableSystem sys = MakeCableSystem(spec);
  const SpectralMesh mesh = MakeSpectralMesh(spec.numerics);
  const InitialState init = MakeInitialState(spec, sys, mesh);

  CableModel<T> model(sys, c, mesh, init.lambda0);
  CableModel<double> value_model(sys, values, mesh, init.lambda0);
  VectorX<T> y(init.y.size());
  if constexpr (kJet) {
    const Eigen::MatrixXd dy0 = InitialStateSensitivity(spec, sys, mesh, init);
    for (int i = 0; i < y.size(); ++i) {
      y[i] = T(init.y[i]);
      for (int k = 0; k < kNumCoefficients; ++k) y[i].v += dy0(i, k) * c[k].v;
    }
  } else {
    y = init.y;
  }

  // Requests in time order.
  std::vector<size_t> order(requests.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return requests[a].time_s < requests[b].time_s; });
  ModelSamples<T> out;
  out.value.assign(requests.size(), T(0.0));
  out.time_derivative.assign(requests.size(), 0.0);
  size_t next = 0;
  VectorX<T> state(y.size()), slope(y.size());
  VectorX<double> yd(y.size()), fd(y.size());

  // Before t = 0 the system is at rest in its initial state.
  {
    const CableWorkspace<T>& w = model.Evaluate(0.0, y.data(), slope.data());
    while (next < order.size() && requests[order[next]].time_s <= 0.0) {
      out.value[order[next]] = QuantityOf(w, requests[order[next]].quantity);
      ++next;
    }
  }
  const IntegratorOptions options = IntegratorOptionsFor(spec.numerics);

  // The time derivative of a quantity on a step's dense output, by the central difference
  // of the cubic (one-sided at the step's ends).
  auto value_at = [&](const DenseStep<T>& step, double t, Quantity q) {
    const double tt = std::clamp(t, step.t0, step.t1);
    const double s = step.t1 > step.t0 ? (tt - step.t0) / (step.t1 - step.t0) : 1.0;
    const double h = step.t1 - step.t0;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    for (int i = 0; i < yd.size(); ++i)
      yd[i] = h00 * ValuePart((*step.y0)[i]) + h10 * h * ValuePart((*step.f0)[i]) + h01 * ValuePart((*step.y1)[i]) +
              h11 * h * ValuePart((*step.f1)[i]);
    return QuantityOf(value_model.Evaluate(tt, yd.data(), fd.data()), q);
  };

  auto observer = [&](const DenseStep<T>& step) {
      while (next < order.size() && requests[order[next]].time_s <= step.t1) {
        const SampleRequest& r = requests[order[next]];
        step.Evaluate(r.time_s, &state);
        const CableWorkspace<T>& w = model.Evaluate(r.time_s, state.data(), slope.data());
        out.value[order[next]] = QuantityOf(w, r.quantity);
        const double delta = 1e-4 * (step.t1 - step.t0);
        const double lo = std::max(step.t0, r.time_s - delta), hi = std::min(step.t1, r.time_s + delta);
        if (time_derivatives == TimeDerivatives::kWith && hi > lo)
          out.time_derivative[order[next]] = (value_at(step, hi, r.quantity) - value_at(step, lo, r.quantity)) / (hi - lo);
        ++next;
      }
  };
  // The implicit scheme carries the Jets through its own Newton iteration (exact
  // sensitivities with stiffness-free steps), and runs the same iteration and grid on
  // double for residual-only evaluations.
  if (next < order.size())
    out.stats = IntegrateModel(model, value_model, 0.0, spec.numerics.duration_s, &y, options, observer);
  return out;
}

}  // namespace cablefit
