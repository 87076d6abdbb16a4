// Start points, the likelihood that ranks them and the distinct minima (see multi_start.h).
#include "fit/multi_start.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "fit/coefficient_table.h"
#include "src/error.h"

namespace cablefit {
namespace {

// The radical inverse of k in base b: the Halton sequence's coordinate.
double RadicalInverse(int k, int base) {
  double inverse = 0.0, digit = 1.0 / base;
  for (; k > 0; k /= base, digit /= base) inverse += digit * (k % base);
  return inverse;
}

constexpr int kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71};

}  // namespace

SearchBox SearchBoxOf(const Parameter& p) {
  SearchBox box;
  const bool bounded = IsGiven(p.bounds.lower) && IsGiven(p.bounds.upper);
  if (bounded) {
    box.lower = p.bounds.lower;
    box.upper = p.bounds.upper;
  } else if (p.start > 0) {
    box.lower = p.start / 4;
    box.upper = p.start * 4;
  } else {
    box.lower = 0.0;
    box.upper = 0.1;
  }
  if (IsGiven(p.bounds.lower)) box.lower = std::max(box.lower, p.bounds.lower);
  if (IsGiven(p.bounds.upper)) box.upper = std::min(box.upper, p.bounds.upper);
  box.log_scaled = box.lower > 0 && box.upper >= 10 * box.lower;
  return box;
}

std::vector<Layout> StartLayouts(const Layout& layout, int starts) {
  std::vector<Layout> layouts(static_cast<size_t>(std::max(1, starts)), layout);
  for (size_t k = 1; k < layouts.size(); ++k) {
    size_t dimension = 0;
    for (Parameter& p : layouts[k].parameters) {
      if (!p.free || p.coefficient == "time_shift") continue;
      const int base = kPrimes[dimension++ % std::size(kPrimes)];
      const double u = RadicalInverse(static_cast<int>(k), base);
      const SearchBox box = SearchBoxOf(p);
      p.start = box.log_scaled ? box.lower * std::pow(box.upper / box.lower, u) : box.lower + u * (box.upper - box.lower);
    }
  }
  return layouts;
}

double NegativeLogLikelihood(LocalSolve& solve) {
  if (!solve.failure.empty()) return std::numeric_limits<double>::infinity();
  FitProblem& fit = *solve.fit;
  double likelihood = 0.0;
  for (size_t e = 0; e < fit.experiments().size(); ++e) {
    ExperimentCost* cost = fit.cost(e);
    const std::vector<double*> blocks = fit.Blocks(e);
    std::vector<double> r(static_cast<size_t>(cost->num_residuals()));
    if (!cost->Evaluate(blocks.data(), r.data(), nullptr)) return std::numeric_limits<double>::infinity();
    const std::vector<MeasuredHistory>& histories = fit.experiments()[e].histories;
    for (size_t h = 0; h < histories.size(); ++h) {
      const double sigma = solve.sigmas.sigma[e][h];
      const size_t first = static_cast<size_t>(cost->offset(static_cast<int>(h)));
      double rss = 0.0;
      for (size_t i = 0; i < histories[h].time_s.size(); ++i) rss += std::pow(r[first + i] * sigma, 2);
      // (A noise-free fit's RSS can round to 0: its log stays finite.)
      likelihood += solve.sigmas.estimated[e][h] ? 0.5 * static_cast<double>(histories[h].time_s.size()) *
                                                       std::log(std::max(rss, 1e-300))
                                                 : 0.5 * rss / (sigma * sigma);
    }
  }
  return likelihood;
}

StartOutcome OutcomeOf(LocalSolve& solve) {
  StartOutcome outcome;
  outcome.failure = solve.failure;
  outcome.converged = solve.converged;
  outcome.iterations = solve.iterations;
  outcome.negative_log_likelihood = NegativeLogLikelihood(solve);
  if (solve.failure.empty())
    for (size_t i = 0; i < solve.layout->parameters.size(); ++i) outcome.values.push_back(solve.fit->Physical(i));
  return outcome;
}

std::vector<LocalMinimum> DistinctMinima(const std::vector<StartOutcome>& outcomes, size_t best,
                                         const LocalSolve& best_solve, const std::vector<FittedParameter>& fitted,
                                         std::vector<std::string>* warnings) {
  auto likelihood = [&](size_t k) { return outcomes[k].negative_log_likelihood; };
  std::vector<size_t> order;
  for (size_t k = 0; k < outcomes.size(); ++k)
    if (outcomes[k].failure.empty() && std::isfinite(likelihood(k))) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return likelihood(a) < likelihood(b); });
  // The best first, whatever a tie in L says.
  std::stable_partition(order.begin(), order.end(), [&](size_t k) { return k == best; });

  const Layout& reference = *best_solve.layout;
  auto value = [&](size_t k, size_t i) { return outcomes[k].values[i]; };
  auto same = [&](size_t a, size_t b) {
    for (size_t i = 0; i < fitted.size(); ++i) {
      const FittedParameter& p = fitted[i];
      if (!p.free) continue;
      const bool at_bound = i < best_solve.solve.held_at_bound.size() && best_solve.solve.held_at_bound[i];
      if (!p.identifiable && !at_bound) continue;  // undetermined: its own warning says so
      const double tolerance = IsGiven(p.std_error)
                                   ? 0.1 * p.std_error
                                   : 1e-3 * TypicalScale(p.coefficient, reference.parameters[i].start);
      if (std::fabs(value(a, i) - value(b, i)) > tolerance) return false;
    }
    return true;
  };
  std::vector<LocalMinimum> minima;
  std::vector<size_t> representative;
  for (size_t k : order) {
    size_t m = 0;
    while (m < minima.size() && !same(representative[m], k)) ++m;
    if (m == minima.size()) {
      LocalMinimum minimum;
      minimum.negative_log_likelihood = likelihood(k);
      minimum.converged = outcomes[k].converged;
      for (size_t i = 0; i < fitted.size(); ++i) minimum.values.push_back(value(k, i));
      minima.push_back(minimum);
      representative.push_back(k);
    }
    minima[m].starts.push_back(static_cast<int>(k) + 1);  // 1: the case files' values
  }
  for (LocalMinimum& m : minima) std::sort(m.starts.begin(), m.starts.end());
  for (size_t m = 1; m < minima.size(); ++m) {
    const double delta = 2 * (minima[m].negative_log_likelihood - minima[0].negative_log_likelihood);
    if (delta >= kNearTieDeltaChiSquare) continue;
    std::string where;
    for (size_t i = 0; i < fitted.size(); ++i) {
      if (!fitted[i].free || std::fabs(minima[m].values[i] - minima[0].values[i]) == 0.0) continue;
      where += (where.empty() ? "" : ", ") + fitted[i].coefficient + " " + FormatNumber(minima[m].values[i]) +
               " (best " + FormatNumber(minima[0].values[i]) + ")";
    }
    warnings->push_back("a second minimum, reached from start " + std::to_string(minima[m].starts.front()) +
                        ", fits the data almost as well as the best (2 dL = " + FormatNumber(delta, 3) + " < " +
                        FormatNumber(kNearTieDeltaChiSquare) + "): " + where +
                        "; the data do not single out one set of coefficients, and the best's intervals "
                        "describe its own minimum only");
  }
  return minima;
}

}  // namespace cablefit
