// The cost of one experiment for Ceres (see experiment_cost.h).
#include "fit/experiment_cost.h"

#include <ceres/jet.h>

#include <cmath>
#include <exception>
#include <functional>
#include <future>
#include <optional>
#include <system_error>

#include "src/model_sampler_impl.h"

namespace cablefit {

ExperimentCost::ExperimentCost(const Experiment& experiment, std::vector<double> sigma, std::vector<double> scales,
                               bool parallel_directions, SpareThreads* spare_threads)
    : experiment_(experiment),
      sigma_(std::move(sigma)),
      scales_(std::move(scales)),
      clocks_(HistoryClocks(experiment.histories)),
      parallel_directions_(parallel_directions),
      spare_threads_(spare_threads) {
  for (int c : clocks_) num_clocks_ = std::max(num_clocks_, c + 1);
  for (const MeasuredHistory& h : experiment_.histories)
    if (h.fit_time_shift) trial_rates_ = TimeDerivatives::kWith;
  if (scales_.empty()) scales_.assign(kNumCoefficients + num_clocks_, 1.0);
  int total = 0;
  for (const MeasuredHistory& h : experiment_.histories) {
    offsets_.push_back(total);
    total += static_cast<int>(h.time_s.size());
  }
  set_num_residuals(total);
  for (int k = 0; k < kNumCoefficients; ++k) mutable_parameter_block_sizes()->push_back(1);
  for (int c = 0; c < num_clocks_; ++c) mutable_parameter_block_sizes()->push_back(1);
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
    const int block = shift_block(static_cast<int>(h));
    const double shift = scales_[block] * parameters[block][0];
    for (double t : history.time_s) requests.push_back({history.quantity, ModelTime(experiment_.steady_state, t, shift)});
  }
  return requests;
}

namespace {

// One pass of the model with dual numbers of K directions, seeded with the coefficients
// in `directions` (at most K of them, in order); writes the values and time derivatives
// if asked (values != nullptr) and the derivatives of those coefficients.
template <int K>
void DualPass(const CaseSpec& spec, const double coefficients[kNumCoefficients], const std::vector<int>& directions,
              const std::vector<SampleRequest>& requests, TimeDerivatives time_derivatives,
              std::vector<double>* values, std::vector<double>* rates,
              std::vector<std::array<double, kNumCoefficients>>* derivatives) {
  using Jet = ceres::Jet<double, K>;
  Jet c[kNumCoefficients];
  for (int k = 0; k < kNumCoefficients; ++k) c[k] = Jet(coefficients[k]);
  for (size_t d = 0; d < directions.size(); ++d) c[directions[d]].v[static_cast<int>(d)] = 1.0;
  Coefficients<Jet> seeded;
  for (int k = 0; k < kNumCoefficients; ++k) seeded[k] = c[k];
  const ModelSamples<Jet> samples =
      SampleModel(spec, seeded, requests, values != nullptr ? time_derivatives : TimeDerivatives::kWithout);
  if (values != nullptr) {
    for (size_t i = 0; i < requests.size(); ++i) (*values)[i] = samples.value[i].a;
    *rates = samples.time_derivative;
  }
  for (size_t i = 0; i < requests.size(); ++i)
    for (size_t d = 0; d < directions.size(); ++d)
      (*derivatives)[i][directions[d]] = samples.value[i].v[static_cast<int>(d)];
}

}  // namespace

void ExperimentCost::EvaluateWithDerivatives(double const* const* parameters, const std::vector<SampleRequest>& requests,
                                             const std::array<bool, kNumCoefficients>& wanted,
                                             TimeDerivatives rates_wanted, const ModelSamples<double>* centre,
                                             std::vector<double>* values, std::vector<double>* rates,
                                             std::vector<std::array<double, kNumCoefficients>>* derivatives) const {
  double c[kNumCoefficients];
  std::vector<int> directions;
  for (int k = 0; k < kNumCoefficients; ++k) {
    c[k] = scales_[k] * parameters[k][0];
    if (wanted[k]) directions.push_back(k);
  }
  values->assign(requests.size(), 0.0);
  derivatives->assign(requests.size(), {});
  const CaseSpec& spec = experiment_.spec;
  if (experiment_.derivatives.method == DerivativeMethod::kCentralDifferences) {
    DifferenceDerivatives(c, directions, requests, rates_wanted, centre, values, rates, derivatives);
    return;
  }
  // The cost of a pass grows with its Jet size K (each operation carries 1 + K numbers),
  // so each pass gets the smallest K that holds its directions, and on two threads the
  // directions are split evenly: 4 as 2 + 2 (Jet2 both) rather than 3 + 1, 3 as 2 + 1.
  // Any split gives the same bits: a derivative direction never mixes with another.
  // Jets of 2, 3 and 6 directions only (each size compiles the kernel once more): a chunk
  // of all seven runs as six and one.
  std::function<void(const std::vector<int>&, std::vector<double>*, std::vector<double>*)> pass =
      [&](const std::vector<int>& chunk, std::vector<double>* v, std::vector<double>* r) {
        if (chunk.size() <= 2) {
          DualPass<2>(spec, c, chunk, requests, rates_wanted, v, r, derivatives);
        } else if (chunk.size() == 3) {
          DualPass<3>(spec, c, chunk, requests, rates_wanted, v, r, derivatives);
        } else if (chunk.size() <= 6) {
          DualPass<6>(spec, c, chunk, requests, rates_wanted, v, r, derivatives);
        } else {
          pass(std::vector<int>(chunk.begin(), chunk.begin() + 6), v, r);
          pass(std::vector<int>(chunk.begin() + 6, chunk.end()), nullptr, nullptr);
        }
      };
  SpareThreads::Loan loan;
  if (!parallel_directions_ && directions.size() > 1 && spare_threads_ != nullptr) loan = spare_threads_->Borrow();
  if ((!parallel_directions_ && !loan) || directions.size() <= 1) {
    pass(directions, values, rates);
    return;
  }
  // Two chunks on two threads: the second writes only its own derivative columns.
  const auto half = directions.begin() + static_cast<std::ptrdiff_t>((directions.size() + 1) / 2);
  const std::vector<int> first(directions.begin(), half), second(half, directions.end());
  std::future<void> other;
  try {
    other = std::async(std::launch::async, [&] { pass(second, nullptr, nullptr); });
  } catch (const std::system_error&) {  // no thread to be had: the same numbers, in turn
    pass(first, values, rates);
    pass(second, nullptr, nullptr);
    return;
  }
  std::exception_ptr failure;
  try {
    pass(first, values, rates);
  } catch (...) {
    failure = std::current_exception();
  }
  other.get();  // rethrows the other chunk's failure; waits for it in any case
  if (failure) std::rethrow_exception(failure);
}

void ExperimentCost::DifferenceDerivatives(const double coefficients[kNumCoefficients],
                                           const std::vector<int>& directions,
                                           const std::vector<SampleRequest>& requests, TimeDerivatives rates_wanted,
                                           const ModelSamples<double>* centre, std::vector<double>* values,
                                           std::vector<double>* rates,
                                           std::vector<std::array<double, kNumCoefficients>>* derivatives) const {
  // The points: the centre, then c_k + h and c_k - h for each direction k, h relative to
  // c_k. Every coefficient is >= 0, so where c_k - h would be negative the difference is
  // a forward one from the centre.
  struct Point {
    std::array<double, kNumCoefficients> c;
  };
  std::vector<Point> points(1);
  std::copy_n(coefficients, kNumCoefficients, points[0].c.begin());
  std::vector<double> steps;
  std::vector<bool> central;
  for (int k : directions) {
    const double h = experiment_.derivatives.relative_step * (coefficients[k] != 0.0 ? std::fabs(coefficients[k]) : 0.01);
    Point up = points[0], down = points[0];
    up.c[k] += h;
    down.c[k] -= h;
    steps.push_back(h);
    central.push_back(down.c[k] >= 0.0);
    points.push_back(up);
    if (central.back()) points.push_back(down);
  }
  std::vector<ModelSamples<double>> samples(points.size());
  // The centre's values (and its time derivatives, where a shift needs them) are its own;
  // the other points give only values.
  if (centre != nullptr) samples[0] = *centre;
  auto run = [&](std::size_t i) {
    const auto& c = points[i].c;
    Coefficients<double> at;
    for (int k = 0; k < kNumCoefficients; ++k) at[k] = c[k];
    samples[i] = SampleModel(experiment_.spec, at, requests, i == 0 ? rates_wanted : TimeDerivatives::kWithout);
  };
  // The points still to simulate, split over the threads in turn.
  std::vector<std::size_t> pending;
  for (std::size_t i = centre != nullptr ? 1 : 0; i < points.size(); ++i) pending.push_back(i);
  // On two threads (a fit with a thread to spare): every second point still to simulate on
  // the other one. Each point is its own simulation, so the split does not change a bit.
  std::future<void> other;
  SpareThreads::Loan loan;
  if (!parallel_directions_ && pending.size() > 1 && spare_threads_ != nullptr) loan = spare_threads_->Borrow();
  if ((parallel_directions_ || loan) && pending.size() > 1) {
    try {
      other = std::async(std::launch::async, [&] {
        for (std::size_t j = 1; j < pending.size(); j += 2) run(pending[j]);
      });
    } catch (const std::system_error&) {  // no thread to be had: all of them here
    }
  }
  std::exception_ptr failure;
  try {
    for (std::size_t j = 0; j < pending.size(); ++j)
      if (!other.valid() || j % 2 == 0) run(pending[j]);
  } catch (...) {
    failure = std::current_exception();
  }
  if (other.valid()) other.get();  // rethrows the other thread's failure
  if (failure) std::rethrow_exception(failure);

  *values = samples[0].value;
  *rates = samples[0].time_derivative;
  std::size_t next = 1;
  for (std::size_t d = 0; d < directions.size(); ++d) {
    const ModelSamples<double>& up = samples[next++];
    const ModelSamples<double>& down = central[d] ? samples[next++] : samples[0];
    const double width = central[d] ? 2.0 * steps[d] : steps[d];
    for (std::size_t i = 0; i < requests.size(); ++i)
      (*derivatives)[i][directions[d]] = (up.value[i] - down.value[i]) / width;
  }
}

void ExperimentCost::Values(double const* const* parameters, const std::vector<SampleRequest>& requests,
                            const std::array<bool, kNumCoefficients>& wanted, bool any_jacobian,
                            TimeDerivatives rates_wanted, std::vector<double>* values_out, std::vector<double>* rates_out,
                            std::vector<std::array<double, kNumCoefficients>>* derivatives_out) const {
  std::vector<double>& values = *values_out;
  std::vector<double>& rates = *rates_out;
  std::vector<std::array<double, kNumCoefficients>>& derivatives = *derivatives_out;
  bool want_coefficients = false;
  for (int k = 0; k < kNumCoefficients; ++k) want_coefficients = want_coefficients || wanted[k];
  const bool want_rates = rates_wanted == TimeDerivatives::kWith;
  values.assign(requests.size(), 0.0);
  std::vector<double> key;
  for (int b = 0; b < static_cast<int>(parameter_block_sizes().size()); ++b) key.push_back(parameters[b][0]);
  // At a cached point the values are at hand whatever is asked, the time derivatives if
  // they were computed then, the coefficient derivatives only if they were computed then.
  std::optional<ModelSamples<double>> centre;
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    if (cache_.valid && cache_.parameters == key && (!want_rates || cache_.rates == TimeDerivatives::kWith)) {
      bool hit = true;
      for (int k = 0; k < kNumCoefficients; ++k) hit = hit && (!wanted[k] || cache_.wanted[k]);
      if (hit) {
        values = cache_.values;
        rates = cache_.rates_values;
        derivatives = cache_.derivatives;
        return;
      }
    }
    if (value_cache_.valid && value_cache_.parameters == key &&
        (!want_rates || value_cache_.rates == TimeDerivatives::kWith))
      centre = value_cache_.samples;
  }
  if (want_coefficients) {
    EvaluateWithDerivatives(parameters, requests, wanted, rates_wanted, centre ? &*centre : nullptr, &values, &rates,
                            &derivatives);
    std::lock_guard<std::mutex> lock(cache_mutex_);
    cache_ = {true, key, wanted, rates_wanted, values, rates, derivatives};
    return;
  }
  if (!centre) {
    Coefficients<double> c;
    for (int k = 0; k < kNumCoefficients; ++k) c[k] = scales_[k] * parameters[k][0];
    const TimeDerivatives computed = want_rates ? TimeDerivatives::kWith : trial_rates_;
    centre = SampleModel(experiment_.spec, c, requests, computed);
    std::lock_guard<std::mutex> lock(cache_mutex_);
    value_cache_ = {true, key, computed, *centre};
  }
  values = centre->value;
  rates = centre->time_derivative;
  if (any_jacobian) derivatives.assign(requests.size(), {});
}

bool ExperimentCost::ModelValues(double const* const* parameters, std::vector<SampleRequest>* requests,
                                 std::vector<double>* values) const {
  try {
    *requests = Requests(parameters);
    std::vector<double> rates;
    std::vector<std::array<double, kNumCoefficients>> derivatives;
    Values(parameters, *requests, {}, false, TimeDerivatives::kWithout, values, &rates, &derivatives);
    return true;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    last_error_ = experiment_.name + ": " + e.what();
    return false;
  }
}

bool ExperimentCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  try {
    const std::vector<SampleRequest> requests = Requests(parameters);
    std::array<bool, kNumCoefficients> wanted{};
    for (int k = 0; k < kNumCoefficients; ++k) wanted[k] = jacobians != nullptr && jacobians[k] != nullptr;
    std::vector<double> values, rates;
    std::vector<std::array<double, kNumCoefficients>> derivatives;
    bool shift_columns = false;
    for (int c = 0; c < num_clocks_; ++c)
      shift_columns = shift_columns || (jacobians != nullptr && jacobians[kNumCoefficients + c] != nullptr);
    Values(parameters, requests, wanted, jacobians != nullptr,
           shift_columns ? TimeDerivatives::kWith : TimeDerivatives::kWithout, &values, &rates, &derivatives);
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
      for (int c = 0; c < num_clocks_; ++c)
        if (jacobians[kNumCoefficients + c] != nullptr) std::fill_n(jacobians[kNumCoefficients + c], m, 0.0);
      for (size_t h = 0; h < experiment_.histories.size(); ++h) {
        const int block = shift_block(static_cast<int>(h));
        double* column = jacobians[block];
        if (column == nullptr) continue;
        const int count = static_cast<int>(experiment_.histories[h].time_s.size());
        // d/dshift of model(t - shift) = -d model/dt.
        for (int k = 0; k < count; ++k)
          column[offsets_[h] + k] = -scales_[block] * rates[offsets_[h] + k] / sigma_[h];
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
