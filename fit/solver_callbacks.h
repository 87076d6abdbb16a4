// Ceres iteration callbacks of a fit (fit/fit.cc, fit/active_set.cc): the bound-touch
// watcher of the active set, the stop request (Ctrl-C) and the per-iteration progress line.
#pragma once

#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <iomanip>
#include <ostream>
#include <utility>
#include <vector>

#include "fit/fit.h"

namespace cablefit {

// Ceres keeps a bounded parameter in its box by clamping each trust-region step. When the
// Gauss-Newton step pushes a parameter through its bound, the clamped step is not the one
// the model predicted: it is rejected, the radius shrinks and the next step is clamped
// again (the anchor-last's Cm and Ct lost 3 to 5 rejected steps each this way, and crept
// along their bound for a dozen more). This stops a solve after the first successful step
// that leaves a watched parameter on its bound (within 1e-4 in scaled units) with the
// cost's gradient pushing it out of the box; the caller then holds it there and solves
// for the rest: an active set, released again at the end where the gradient points back
// into the box. A parameter on its bound that the gradient pulls inward stays free.
class BoundTouchWatcher : public ceres::IterationCallback {
 public:
  // gradient(i): d cost / d values[i] at the current values (NaN if unavailable).
  BoundTouchWatcher(std::vector<double*> values, std::vector<ParameterBounds> bounds,
                    std::function<double(size_t)> gradient)
      : values_(std::move(values)), bounds_(std::move(bounds)), gradient_(std::move(gradient)),
        pushed_out_(values_.size(), false) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (!s.step_is_successful || s.iteration == 0) return ceres::SOLVER_CONTINUE;
    for (size_t i = 0; i < values_.size(); ++i) {
      const int side = Side(*values_[i], bounds_[i]);
      if (side != 0 && side * gradient_(i) > 0) pushed_out_[i] = stalled_ = true;
    }
    return stalled_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }
  // Whether the solve stopped with parameter i on its bound, pushed outward.
  bool PushedOut(size_t i) const { return pushed_out_[i]; }
  bool stalled() const { return stalled_; }
  // +1 if x is on (within 1e-4 of) its lower bound, -1 on its upper, 0 inside: the
  // gradient pushes it out of the box where Side * gradient > 0.
  static int Side(double x, const ParameterBounds& bounds) {
    const double tol = 1e-4 * std::max(1.0, std::fabs(x));
    if (std::fabs(x - bounds.lower) < tol) return 1;
    if (IsGiven(bounds.upper) && std::fabs(x - bounds.upper) < tol) return -1;
    return 0;
  }

 private:
  std::vector<double*> values_;
  std::vector<ParameterBounds> bounds_;
  std::function<double(size_t)> gradient_;
  std::vector<bool> pushed_out_;
  bool stalled_ = false;
};

// Ends the solve after the current iteration once a stop is requested. Ceres then keeps
// the last accepted iterate, which with monotonic steps is the best point so far.
class StopRequestWatcher : public ceres::IterationCallback {
 public:
  explicit StopRequestWatcher(const std::atomic<bool>* stop) : stop_(stop) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return Requested() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }
  bool Requested() const { return stop_ != nullptr && stop_->load(); }

 private:
  const std::atomic<bool>* stop_;
};

// Ends a solve on a rough cost (fit/cost_roughness.h) once a step's predicted gain, the
// quadratic model's cost change cost_change / relative_decrease, falls below the cost's
// roughness: such a step's outcome is noise, and the point is an optimum to within it.
// Inactive for a roughness of 0 or NaN (a smooth cost, or one not measured).
class CostRoughnessWatcher : public ceres::IterationCallback {
 public:
  explicit CostRoughnessWatcher(double roughness) : roughness_(roughness) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (s.iteration == 0 || !s.step_is_valid || !(roughness_ > 0.0)) return ceres::SOLVER_CONTINUE;
    if (s.relative_decrease == 0.0 || !std::isfinite(s.relative_decrease)) return ceres::SOLVER_CONTINUE;
    const double predicted = s.cost_change / s.relative_decrease;
    if (!(std::fabs(predicted) < roughness_)) return ceres::SOLVER_CONTINUE;
    fired_ = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  double roughness() const { return roughness_; }
  bool fired() const { return fired_; }
  void Reset() { fired_ = false; }

 private:
  double roughness_;
  bool fired_ = false;
};

class ProgressPrinter : public ceres::IterationCallback {
 public:
  explicit ProgressPrinter(std::ostream* out) : out_(out) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (out_ != nullptr) {
      *out_ << "  iteration " << std::setw(3) << s.iteration << "  cost " << std::setw(12) << std::setprecision(6)
            << s.cost << "  |gradient| " << std::setw(10) << std::setprecision(3) << s.gradient_max_norm << "  |step| "
            << std::setw(10) << s.step_norm << (s.step_is_successful ? "" : "  (rejected)") << '\n';
      out_->flush();
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::ostream* out_;
};

}  // namespace cablefit
