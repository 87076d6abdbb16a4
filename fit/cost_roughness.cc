// The roughness of a fit's cost (see cost_roughness.h).
#include "fit/cost_roughness.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cablefit {
namespace {

double Cost(ceres::Problem* problem, int num_threads) {
  ceres::Problem::EvaluateOptions options;
  options.num_threads = num_threads;
  double cost = 0.0;
  if (!problem->Evaluate(options, &cost, nullptr, nullptr, nullptr) || !std::isfinite(cost))
    return std::numeric_limits<double>::quiet_NaN();
  return cost;
}

}  // namespace

bool UsesCentralDifferences(const std::vector<Experiment>& experiments) {
  return std::any_of(experiments.begin(), experiments.end(), [](const Experiment& e) {
    return e.derivatives.method == DerivativeMethod::kCentralDifferences;
  });
}

double MeasureCostRoughness(FitProblem& fit, int num_threads) {
  ceres::Problem* problem = fit.problem();
  const double centre = Cost(problem, num_threads);
  if (!std::isfinite(centre)) return centre;
  double roughness = 0.0;
  for (int i : fit.FreeIndices()) {
    double* u = fit.value(static_cast<std::size_t>(i));
    if (problem->IsParameterBlockConstant(u)) continue;  // held on a bound
    const double start = *u, d = kRoughnessProbe;
    const double lower = problem->GetParameterLowerBound(u, 0);
    const double upper = problem->GetParameterUpperBound(u, 0);
    // Symmetric about the value where the bounds allow, else two probes on the inside.
    double first = start - d, second = start + d;
    if (first < lower) first = start + 2 * d;
    if (second > upper) second = start - 2 * d;
    if (first < lower || first > upper || second < lower || second > upper) continue;  // a box narrower than 2d
    double costs[2];
    bool evaluated = true;
    for (int k = 0; k < 2; ++k) {
      *u = k == 0 ? first : second;
      costs[k] = Cost(problem, num_threads);
      evaluated = evaluated && std::isfinite(costs[k]);
    }
    *u = start;
    if (!evaluated) continue;
    // The second difference through the three points (a linear part cancels): for points
    // at -d, 0, +d, (C- + C+ - 2 C0) / 2; for 0, d, 2d, (C0 - 2 Cd + C2d) / 2.
    const double lo = std::min(first, second), hi = std::max(first, second);
    const double c_lo = first < second ? costs[0] : costs[1], c_hi = first < second ? costs[1] : costs[0];
    double second_difference;
    if (lo < start && hi > start) {
      second_difference = c_lo + c_hi - 2 * centre;
    } else if (lo > start) {
      second_difference = centre - 2 * c_lo + c_hi;
    } else {
      second_difference = c_lo - 2 * c_hi + centre;
    }
    roughness = std::max(roughness, 0.5 * std::fabs(second_difference));
  }
  return roughness;
}

}  // namespace cablefit
