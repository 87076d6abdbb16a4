// The Ceres cost of one experiment: residual_i = (model(t_i - shift_h) - y_i) / sigma_h for
// every sample i of every history h, the model sampled from the simulator's dense output
// (src/model_sampler.h).
//
// Parameter blocks, all of size 1: the seven coefficients EA, Cn, Ct, Cm, CD, CLm, friction (in that
// order; shared with other experiments by passing the same pointers), then one time shift
// per clock (HistoryClocks, fit/experiment.h: one for the histories on the experiment's
// clock, one for each history with its own), each in units of its scale (p = scale u).
// Jacobians: dual numbers (ceres::Jet) through the simulation for the coefficients Ceres
// asks for (exact), or central differences where the experiment asks for them
// ([numerics] derivatives); the dense output's time derivative for the shifts. Evaluate never throws:
// a failed simulation (e.g. an unphysical trial step) returns false, which Ceres treats
// as an unsuccessful step, and its message is kept for the report.
#pragma once

#include <ceres/cost_function.h>

#include <algorithm>
#include <array>
#include <mutex>
#include <string>
#include <vector>

#include "fit/coefficient_table.h"
#include "fit/experiment.h"
#include "fit/spare_threads.h"
#include "src/model_sampler.h"

namespace cablefit {


class ExperimentCost final : public ceres::CostFunction {
 public:
  // sigma: per history, SI units (the measurement's, or the current estimate).
  // scales: per parameter block (the seven coefficients, then the clocks' shifts), the factor between
  // the solver's variable and the physical value, p = scale u, so that every variable the
  // solver sees is of order 1 (empty: all 1).
  // parallel_directions: compute the coefficient derivatives wanted in two chunks of
  // (nearly) equal size on two threads (for a fit with a thread to spare, e.g. one
  // experiment on two threads). The chunks give the same Jacobian, bit for bit, as one
  // six-direction pass (src/integrator_sdirk3.h says why), so results do not depend
  // on it. spare_threads (may be null): where parallel_directions is false, a thread
  // borrowed from there, when one is spare, does the second chunk.
  ExperimentCost(const Experiment& experiment, std::vector<double> sigma, std::vector<double> scales = {},
                 bool parallel_directions = false, SpareThreads* spare_threads = nullptr);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  // New sigmas (per history, SI), keeping the cached model values and derivatives, which
  // do not depend on them. Not while the cost is being evaluated.
  void set_sigma(std::vector<double> sigma) { sigma_ = std::move(sigma); }

  int num_histories() const { return static_cast<int>(experiment_.histories.size()); }
  int num_clocks() const { return num_clocks_; }
  // The parameter block of history h's time shift.
  int shift_block(int h) const { return kNumCoefficients + clocks_[h]; }
  // Index of the first residual of history h.
  int offset(int h) const { return offsets_[h]; }
  const Experiment& experiment() const { return experiment_; }
  // The model values that Evaluate(parameters, residuals, nullptr) subtracts the data
  // from, one per residual, and the requests (quantity, model time) they answer: the
  // same numbers, by the same path. False (with last_error) where the model fails.
  bool ModelValues(double const* const* parameters, std::vector<SampleRequest>* requests,
                   std::vector<double>* values) const;

  // The message of the last failed evaluation ("" if none).
  std::string last_error() const;

 private:
  std::vector<SampleRequest> Requests(double const* const* parameters) const;
  // The model values and time derivatives at the requests, and d value / d coefficient k
  // for the coefficients wanted (derivatives sized only if any_jacobian): from the cache
  // at its point, else by a simulation with or without duals.
  // `rates`: whether the time derivatives are wanted (a shift's column); without them
  // `rates` holds zeros.
  void Values(double const* const* parameters, const std::vector<SampleRequest>& requests,
              const std::array<bool, kNumCoefficients>& wanted, bool any_jacobian, TimeDerivatives rates_wanted,
              std::vector<double>* values, std::vector<double>* rates,
              std::vector<std::array<double, kNumCoefficients>>* derivatives) const;
  // Model values, their time derivatives and d value / d coefficient k for the requested
  // coefficients (wanted[k]; derivatives[i][k] stays 0 for the others).
  // `centre`: the values and rates at these parameters if they are at hand (the solver's
  // accepted trial point), or null.
  void EvaluateWithDerivatives(double const* const* parameters, const std::vector<SampleRequest>& requests,
                               const std::array<bool, kNumCoefficients>& wanted, TimeDerivatives rates_wanted,
                               const ModelSamples<double>* centre, std::vector<double>* values,
                               std::vector<double>* rates,
                               std::vector<std::array<double, kNumCoefficients>>* derivatives) const;
  // The same by central differences of simulations in double (Derivatives, fit/experiment.h),
  // the values and time derivatives from the centre's, which is simulated only if not given.
  void DifferenceDerivatives(const double coefficients[kNumCoefficients], const std::vector<int>& directions,
                             const std::vector<SampleRequest>& requests, TimeDerivatives rates_wanted,
                             const ModelSamples<double>* centre, std::vector<double>* values,
                             std::vector<double>* rates,
                             std::vector<std::array<double, kNumCoefficients>>* derivatives) const;
  // Whether an evaluation without derivatives computes the time derivatives anyway: where
  // a history's shift is free, the solver's Jacobian at an accepted trial point wants them,
  // and then takes the trial's simulation as its centre.
  TimeDerivatives trial_rates_ = TimeDerivatives::kWithout;
  int HistoryOf(int residual) const {
    return static_cast<int>(std::upper_bound(offsets_.begin(), offsets_.end(), residual) - offsets_.begin()) - 1;
  }

  Experiment experiment_;
  std::vector<double> sigma_;
  std::vector<double> scales_;
  std::vector<int> offsets_;
  std::vector<int> clocks_;  // per history
  int num_clocks_ = 0;
  bool parallel_directions_ = false;
  SpareThreads* spare_threads_ = nullptr;
  // The last evaluation with derivatives, by its exact parameter values: the solver's
  // final Jacobian, the identifiability check's and the covariance's are at one point,
  // and a simulation with duals is the expensive part of a fit. Evaluations without
  // coefficient derivatives at that point (the residuals for the sigma estimate and the
  // report, a shift's column) take its values too.
  struct DerivativeCache {
    bool valid = false;
    std::vector<double> parameters;
    std::array<bool, kNumCoefficients> wanted{};
    TimeDerivatives rates = TimeDerivatives::kWithout;
    std::vector<double> values, rates_values;
    std::vector<std::array<double, kNumCoefficients>> derivatives;
  };
  mutable std::mutex cache_mutex_;
  mutable DerivativeCache cache_;
  // The last evaluation without coefficient derivatives: the solver evaluates a trial point
  // so, then, if it accepts it, the Jacobian there, whose central differences take it as
  // their centre (one simulation fewer per iteration). Separate from cache_, which a
  // rejected trial must not displace: the covariance asks for the optimum's Jacobian again.
  struct ValueCache {
    bool valid = false;
    std::vector<double> parameters;
    TimeDerivatives rates = TimeDerivatives::kWithout;
    ModelSamples<double> samples;
  };
  mutable ValueCache value_cache_;
  mutable std::mutex error_mutex_;
  mutable std::string last_error_;
};

}  // namespace cablefit
