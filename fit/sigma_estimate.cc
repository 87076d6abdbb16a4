// Per-history sigmas, given or estimated from the residuals (see sigma_estimate.h).
#include "fit/sigma_estimate.h"

#include <algorithm>
#include <cmath>

namespace cablefit {

double HistorySigmas::EstimatedDof() const {
  double sum = 0.0;
  for (std::size_t e = 0; e < estimated.size(); ++e)
    for (std::size_t h = 0; h < estimated[e].size(); ++h)
      if (estimated[e][h]) sum += dof[e][h];
  return sum;
}

HistorySigmas StartingSigmas(const std::vector<Experiment>& experiments, const Layout& layout) {
  HistorySigmas s;
  s.sigma.resize(experiments.size());
  s.estimated.resize(experiments.size());
  s.dof.resize(experiments.size());
  for (std::size_t e = 0; e < experiments.size(); ++e)
    for (const MeasuredHistory& h : experiments[e].histories) {
      const bool estimate = !IsGiven(h.sigma);
      double sigma = h.sigma;
      if (estimate) {
        double lo = h.value.front(), hi = h.value.front();
        for (double v : h.value) lo = std::min(lo, v), hi = std::max(hi, v);
        sigma = std::max(0.01 * (hi - lo), 1e-12);
      }
      s.sigma[e].push_back(sigma);
      s.estimated[e].push_back(estimate);
      s.any_estimated = s.any_estimated || estimate;
    }
  const int free_count = layout.FreeCount();
  int total = 0;
  for (const Experiment& e : experiments)
    for (const MeasuredHistory& h : e.histories) total += static_cast<int>(h.time_s.size());
  for (std::size_t e = 0; e < experiments.size(); ++e)
    for (const MeasuredHistory& h : experiments[e].histories) {
      const double n = static_cast<double>(h.time_s.size());
      s.dof[e].push_back(std::max(1.0, n - free_count * n / total));
    }
  return s;
}

void EstimateSigmasFromResiduals(FitProblem& fit, HistorySigmas* sigmas, std::vector<std::string>* warnings) {
  const std::vector<Experiment>& experiments = fit.experiments();
  for (std::size_t e = 0; e < experiments.size(); ++e) {
    ExperimentCost* cost = fit.cost(e);
    const std::vector<double*> blocks = fit.Blocks(e);
    std::vector<double> r(cost->num_residuals());
    if (!cost->Evaluate(blocks.data(), r.data(), nullptr)) {
      warnings->push_back(experiments[e].name +
                          ": sigma could not be estimated (the model failed where the first "
                          "solve ended: " +
                          cost->last_error() + "); it stays at 1% of each range");
      continue;
    }
    for (std::size_t h = 0; h < experiments[e].histories.size(); ++h) {
      if (!sigmas->estimated[e][h]) continue;
      const int n = static_cast<int>(experiments[e].histories[h].time_s.size());
      double rss = 0;
      // r is normalised by the sigma it was computed with.
      for (int k = 0; k < n; ++k)
        rss += std::pow(r[cost->offset(static_cast<int>(h)) + k] * sigmas->sigma[e][h], 2);
      sigmas->sigma[e][h] = std::max(std::sqrt(rss / sigmas->dof[e][h]), 1e-12);
    }
  }
}

}  // namespace cablefit
