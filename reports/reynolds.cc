// Reynolds numbers of a simulated run (reports/reynolds.h).
#include "reports/reynolds.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>


namespace cablefit {

// The q-quantile of values with weights (a weighted empirical distribution, linear
// between the midpoints of the sorted values' weight intervals).
double WeightedPercentile(std::vector<std::pair<double, double>> values_weights, double q) {
  double total = 0;
  for (const auto& [v, w] : values_weights) total += w;
  if (values_weights.empty() || !(total > 0)) return std::nan("");
  std::sort(values_weights.begin(), values_weights.end());
  double below = 0;
  for (size_t i = 0; i < values_weights.size(); ++i) {
    const double mid = (below + 0.5 * values_weights[i].second) / total;
    if (mid >= q) {
      if (i == 0) return values_weights[0].first;
      const double previous_mid = (below - 0.5 * values_weights[i - 1].second) / total;
      const double f = (q - previous_mid) / (mid - previous_mid);
      return values_weights[i - 1].first + f * (values_weights[i].first - values_weights[i - 1].first);
    }
    below += values_weights[i].second;
  }
  return values_weights.back().first;
}

namespace {

ReynoldsRange RangeOf(const std::string& what, const std::vector<std::pair<double, double>>& reynolds_weights) {
  ReynoldsRange r;
  r.what = what;
  r.low = WeightedPercentile(reynolds_weights, 0.05);
  r.typical = WeightedPercentile(reynolds_weights, 0.50);
  r.high = WeightedPercentile(reynolds_weights, 0.95);
  return r;
}

}  // namespace

// Drag-weighted: each (sample, node) counts with its share of the drag force (reynolds.h).
std::vector<ReynoldsRange> ReynoldsNumbers(const SimulationResult& sim, double nu) {
  const CaseSpec& spec = sim.spec;
  const double ux = spec.water.current_m_s[0], uy = spec.water.current_m_s[1];
  const Eigen::Index nodes = sim.node_x_m.cols();
  if (static_cast<Eigen::Index>(sim.node_weight.size()) != nodes)
    throw std::invalid_argument("ReynoldsNumbers: " + std::to_string(sim.node_weight.size()) + " node weights for " +
                                std::to_string(nodes) + " nodes");
  std::vector<std::pair<double, double>> sphere, normal;
  for (size_t k = 0; k < sim.time_s.size(); ++k) {
    const double speed = std::hypot(sim.sphere_vx_m_s[k] - ux, sim.sphere_vy_m_s[k] - uy);
    if (speed > 0) sphere.push_back({speed * spec.sphere.diameter_m / nu, speed * speed});
    for (Eigen::Index j = 0; j < nodes; ++j) {
      const Eigen::Index a = std::max<Eigen::Index>(j - 1, 0), b = std::min<Eigen::Index>(j + 1, nodes - 1);
      double tx = sim.node_x_m(k, b) - sim.node_x_m(k, a), ty = sim.node_y_m(k, b) - sim.node_y_m(k, a);
      const double length = std::hypot(tx, ty);
      if (!(length > 0)) continue;
      tx /= length;
      ty /= length;
      const double vx = sim.node_vx_m_s(k, j) - ux, vy = sim.node_vy_m_s(k, j) - uy;
      const double un = std::fabs(-ty * vx + tx * vy);
      if (un > 0)
        normal.push_back({un * spec.cable.diameter_m / nu,
                          sim.node_weight[static_cast<size_t>(j)] * sim.unstretched_length_m[k] * un * un});
    }
  }
  return {RangeOf("sphere", sphere), RangeOf("cable normal", normal)};
}

}  // namespace cablefit
