// The moving-block bootstrap (see bootstrap.h).
#include "fit/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <random>
#include <system_error>
#include <thread>

#include "fit/local_solve.h"
#include "src/error.h"

namespace cablefit {

int BlockLength(int n, double rho) {
  const double r = IsGiven(rho) ? std::clamp(rho, 0.0, 0.99) : 0.0;
  const double tau = (1 + r) / (1 - r);
  const int length = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n)) * std::sqrt(tau)));
  return std::clamp(length, 1, std::max(1, n / 4));
}

namespace {

// The p-quantile of sorted values, linearly interpolated.
double Quantile(const std::vector<double>& sorted, double p) {
  const double at = p * static_cast<double>(sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(at));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

}  // namespace

BootstrapSetup PrepareBootstrap(const std::vector<Experiment>& experiments, const Layout& layout,
                                const std::vector<double>& values,
                                const std::vector<std::vector<std::vector<double>>>& model,
                                const std::vector<std::vector<double>>& rho, const FitSettings& settings) {
  BootstrapSetup setup;
  setup.experiments = experiments;
  setup.model = model;
  // The centred residuals and block lengths.
  setup.residuals.resize(experiments.size());
  setup.block_length.resize(experiments.size());
  for (size_t e = 0; e < experiments.size(); ++e)
    for (size_t h = 0; h < experiments[e].histories.size(); ++h) {
      const MeasuredHistory& history = experiments[e].histories[h];
      std::vector<double> r;
      double mean = 0.0;
      for (size_t i = 0; i < history.value.size(); ++i) {
        r.push_back(history.value[i] - model[e][h][i]);
        mean += r.back() / static_cast<double>(history.value.size());
      }
      for (double& x : r) x -= mean;
      setup.residuals[e].push_back(r);
      setup.block_length[e].push_back(BlockLength(static_cast<int>(r.size()), rho[e][h]));
    }
  setup.at_optimum = layout;
  for (size_t i = 0; i < setup.at_optimum.parameters.size(); ++i) setup.at_optimum.parameters[i].start = values[i];
  setup.settings = settings;
  setup.settings.threads = 1;
  setup.settings.starts = 1;
  setup.settings.scan_time_shifts = false;
  setup.settings.progress = nullptr;
  setup.settings.spare_threads = nullptr;
  return setup;
}

std::vector<double> FitBootstrapReplicate(const BootstrapSetup& setup, size_t b) {
  std::mt19937_64 rng(b + 1);
  std::vector<Experiment> data = setup.experiments;
  for (size_t e = 0; e < data.size(); ++e)
    for (size_t h = 0; h < data[e].histories.size(); ++h) {
      const std::vector<double>& r = setup.residuals[e][h];
      const int n = static_cast<int>(r.size()), length = setup.block_length[e][h];
      std::uniform_int_distribution<int> start(0, n - 1);
      std::vector<double>& y = data[e].histories[h].value;
      for (int i = 0; i < n;) {
        const int first = start(rng);
        for (int k = 0; k < length && i < n; ++k, ++i) y[i] = setup.model[e][h][i] + r[(first + k) % n];
      }
    }
  LocalSolve solve = SolveLocally(data, setup.at_optimum, setup.settings, nullptr);
  std::vector<double> fitted;
  if (!solve.failure.empty() || !solve.converged) return fitted;
  for (size_t i = 0; i < setup.at_optimum.parameters.size(); ++i) fitted.push_back(solve.fit->Physical(i));
  return fitted;
}

void SummarizeBootstrap(const Layout& layout, const std::vector<std::vector<double>>& fitted, BootstrapResult* result) {
  const size_t count = layout.parameters.size();
  result->std_error.assign(count, kNotGiven);
  result->ci95_low.assign(count, kNotGiven);
  result->ci95_high.assign(count, kNotGiven);
  for (size_t i = 0; i < count; ++i) {
    if (!layout.parameters[i].free) continue;
    std::vector<double> v;
    for (const std::vector<double>& f : fitted)
      if (!f.empty()) v.push_back(f[i]);
    if (v.size() < 2) continue;
    double mean = 0.0;
    for (double x : v) mean += x / static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) ss += (x - mean) * (x - mean);
    result->std_error[i] = std::sqrt(ss / static_cast<double>(v.size() - 1));
    std::sort(v.begin(), v.end());
    result->ci95_low[i] = Quantile(v, 0.025);
    result->ci95_high[i] = Quantile(v, 0.975);
  }
}

BootstrapResult Bootstrap(const std::vector<Experiment>& experiments, const Layout& layout,
                          const std::vector<double>& values, const std::vector<std::vector<std::vector<double>>>& model,
                          const std::vector<std::vector<double>>& rho, int replicates, const FitSettings& settings) {
  BootstrapResult result;
  const BootstrapSetup setup = PrepareBootstrap(experiments, layout, values, model, rho, settings);
  result.block_length = setup.block_length;
  // Per replicate: the fitted values, or empty where its fit failed or did not converge.
  std::vector<std::vector<double>> fitted(static_cast<size_t>(replicates));
  std::vector<char> ran(static_cast<size_t>(replicates), 0);  // not vector<bool>: threads write apart
  std::atomic<size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto work = [&] {
    for (size_t b = next++; b < fitted.size(); b = next++) {
      if (settings.stop_requested != nullptr && settings.stop_requested->load()) return;
      try {
        fitted[b] = FitBootstrapReplicate(setup, b);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
      ran[b] = 1;
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < std::clamp(settings.threads, 1, replicates); ++w) {
    try {
      threads.emplace_back(work);
    } catch (const std::system_error&) {
      break;
    }
  }
  work();
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);

  std::vector<std::vector<double>> done;
  for (size_t b = 0; b < fitted.size(); ++b) {
    if (!ran[b]) continue;
    ++result.replicates;
    result.failed += fitted[b].empty();
    done.push_back(fitted[b]);
  }
  SummarizeBootstrap(layout, done, &result);
  return result;
}

// The moving-block bootstrap (fit/bootstrap.h) at the optimum: each history's model values
// and residual lag-1 correlation are the result's.
void AddBootstrap(const std::vector<Experiment>& experiments, const Layout& layout, const FitSettings& settings,
                  FitResult* result) {
  std::vector<double> values;
  for (const FittedParameter& p : result->parameters) values.push_back(p.value);
  std::vector<std::vector<std::vector<double>>> model(experiments.size());
  std::vector<std::vector<double>> rho(experiments.size());
  size_t k = 0;
  for (size_t e = 0; e < experiments.size(); ++e)
    for (size_t h = 0; h < experiments[e].histories.size(); ++h, ++k) {
      const HistoryFit& fitted = result->histories.at(k);
      if (fitted.model_value.size() != experiments[e].histories[h].value.size()) {
        result->warnings.push_back("no bootstrap: the model could not be evaluated at the optimum");
        return;
      }
      model[e].push_back(fitted.model_value);
      rho[e].push_back(fitted.goodness.lag1_autocorrelation);
    }
  const BootstrapResult b = Bootstrap(experiments, layout, values, model, rho, settings.bootstrap, settings);
  result->bootstrap_replicates = b.replicates;
  result->bootstrap_failed = b.failed;
  k = 0;
  for (size_t e = 0; e < experiments.size(); ++e)
    for (size_t h = 0; h < experiments[e].histories.size(); ++h) result->histories[k++].bootstrap_block_length = b.block_length[e][h];
  for (size_t i = 0; i < result->parameters.size(); ++i) {
    FittedParameter& p = result->parameters[i];
    p.std_error_bootstrap = b.std_error[i];
    p.ci95_bootstrap_low = b.ci95_low[i];
    p.ci95_bootstrap_high = b.ci95_high[i];
  }
  if (b.replicates < settings.bootstrap)
    result->warnings.push_back("the bootstrap was interrupted after " + std::to_string(b.replicates) + " of " +
                               std::to_string(settings.bootstrap) + " replicates: its intervals rest on those");
  if (b.failed > b.replicates / 10)
    result->warnings.push_back(std::to_string(b.failed) + " of " + std::to_string(b.replicates) +
                               " bootstrap replicates did not converge and are left out: the bootstrap intervals "
                               "may be too narrow (the replicates that fail are those far from the optimum)");
  for (const HistoryFit& h : result->histories) {
    const double rho = IsGiven(h.goodness.lag1_autocorrelation) ? std::clamp(h.goodness.lag1_autocorrelation, 0.0, 0.99) : 0.0;
    const double stretches = h.samples * (1 - rho) / (1 + rho);  // n / tau: the record's independent stretches
    if (stretches < 30)
      result->warnings.push_back(h.experiment + "/" + h.label + ": its residuals hold about " + FormatNumber(stretches, 2) +
                                 " independent stretches (lag-1 correlation " + FormatNumber(rho, 2) +
                                 "): too few for the block bootstrap, whose intervals then run narrow (the fitted "
                                 "parameters absorb the noise's low frequencies); prefer ci95_autocorrelated");
  }
  if (b.replicates - b.failed < 50)
    result->warnings.push_back("the bootstrap intervals rest on " + std::to_string(b.replicates - b.failed) +
                               " replicates: their 2.5% and 97.5% quantiles are rough below a few hundred");
}

}  // namespace cablefit
