// The cost of one experiment for Ceres (see experiment_cost.h).
#include "fit/experiment_cost.h"

#include <ceres/jet.h>

#include <exception>

namespace cablefit {

ExperimentCost::ExperimentCost(const Experiment& experiment, std::vector<double> sigma, std::vector<double> scales)
    : experiment_(experiment), sigma_(std::move(sigma)), scales_(std::move(scales)) {
  if (scales_.empty()) scales_.assign(kNumCoefficients + experiment_.histories.size(), 1.0);
  int total = 0;
  for (const MeasuredHistory& h : experiment_.histories) {
    offsets_.push_back(total);
    total += static_cast<int>(h.time_s.size());
  }
  set_num_residuals(total);
  for (int k = 0; k < kNumCoefficients; ++k) mutable_parameter_block_sizes()->push_back(1);
  for (size_t h = 0; h < experiment_.histories.size(); ++h) mutable_parameter_block_sizes()->push_back(1);
}

std::string ExperimentCost::last_error() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return last_error_;
}

std::vector<SampleRequest> ExperimentCost::Requests(double const* const* parameters) const {
  std::vector<SampleRequest> requests;
  requests.reserve(num_residuals());
  for (size_t h = 0; h < experiment_.histories.size(); ++h) {
    const MeasuredHistory& history = experiment_.histories[h];
    const double shift = scales_[kNumCoefficients + h] * parameters[kNumCoefficients + h][0];
    for (double t : history.time_s) requests.push_back({history.quantity, t - shift});
  }
  return requests;
}

bool ExperimentCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  try {
    const std::vector<SampleRequest> requests = Requests(parameters);
    const bool want_coefficients =
        jacobians != nullptr && [&] {
          for (int k = 0; k < kNumCoefficients; ++k)
            if (jacobians[k] != nullptr) return true;
          return false;
        }();
    std::vector<double> values(requests.size()), rates;
    std::vector<std::array<double, kNumCoefficients>> derivatives;
    if (want_coefficients) {
      using Jet = ceres::Jet<double, kNumCoefficients>;
      auto p = [&](int k) { return scales_[k] * parameters[k][0]; };
      const Coefficients<Jet> c{Jet(p(0), 0), Jet(p(1), 1), Jet(p(2), 2), Jet(p(3), 3), Jet(p(4), 4), Jet(p(5), 5)};
      const ModelSamples<Jet> samples = SampleModel(experiment_.spec, c, requests);
      derivatives.resize(requests.size());
      for (size_t i = 0; i < requests.size(); ++i) {
        values[i] = samples.value[i].a;
        for (int k = 0; k < kNumCoefficients; ++k) derivatives[i][k] = samples.value[i].v[k];
      }
      rates = samples.time_derivative;
    } else {
      auto p = [&](int k) { return scales_[k] * parameters[k][0]; };
      const Coefficients<double> c{p(0), p(1), p(2), p(3), p(4), p(5)};
      const ModelSamples<double> samples = SampleModel(experiment_.spec, c, requests);
      values = samples.value;
      rates = samples.time_derivative;
    }
    for (size_t h = 0; h < experiment_.histories.size(); ++h) {
      const MeasuredHistory& history = experiment_.histories[h];
      const double inv_sigma = 1.0 / sigma_[h];
      for (size_t k = 0; k < history.time_s.size(); ++k) {
        const int i = offsets_[h] + static_cast<int>(k);
        residuals[i] = (values[i] - history.value[k]) * inv_sigma;
        if (!std::isfinite(residuals[i])) throw NumericalError("a residual is not finite");
      }
    }
    if (jacobians != nullptr) {
      const int m = num_residuals();
      for (int k = 0; k < kNumCoefficients; ++k) {
        if (jacobians[k] == nullptr) continue;
        for (int i = 0; i < m; ++i) jacobians[k][i] = scales_[k] * derivatives[i][k] / sigma_[HistoryOf(i)];
      }
      for (size_t h = 0; h < experiment_.histories.size(); ++h) {
        double* column = jacobians[kNumCoefficients + h];
        if (column == nullptr) continue;
        for (int i = 0; i < m; ++i) column[i] = 0.0;
        const int count = static_cast<int>(experiment_.histories[h].time_s.size());
        // d/dshift of model(t - shift) = -d model/dt.
        for (int k = 0; k < count; ++k)
          column[offsets_[h] + k] = -scales_[kNumCoefficients + h] * rates[offsets_[h] + k] / sigma_[h];
      }
    }
    return true;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    last_error_ = experiment_.name + ": " + e.what();
    return false;
  }
}

}  // namespace cablefit
