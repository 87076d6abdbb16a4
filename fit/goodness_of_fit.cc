// See goodness_of_fit.h.
#include "fit/goodness_of_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fit/chi_square.h"
#include "fit/experiment.h"
#include "fit/fit.h"

namespace cablefit {
namespace {

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string Tail(double p) { return p < 1e-99 ? "< 1e-99" : "= " + Format("%.2g", p); }

std::string TestText(double chi_square, double dof, double tail) {
  return "chi-square " + Format("%.4g", chi_square) + " on " + Format("%.4g", dof) + " degrees of freedom, P " +
         Tail(tail);
}

}  // namespace

double AutocorrelationInflation(double rho) {
  if (!(rho > 0.0)) return 1.0;
  const double r = std::min(rho, 0.999);
  return (1 + r) / (1 - r);
}

HistoryGoodness AssessHistory(const std::vector<double>& r, double dof, bool sigma_given) {
  HistoryGoodness g;
  const size_t n = r.size();
  if (n >= 3) {
    double mean = 0;
    for (double x : r) mean += x / n;
    double lagged = 0, squares = 0;
    for (size_t i = 0; i < n; ++i) {
      squares += (r[i] - mean) * (r[i] - mean);
      if (i + 1 < n) lagged += (r[i] - mean) * (r[i + 1] - mean);
    }
    g.lag1_autocorrelation = squares > 0 ? lagged / squares : 0.0;
  }
  if (!sigma_given || !(dof >= 1.0)) return g;
  g.tested = true;
  g.chi_square = 0;
  for (double x : r) g.chi_square += x * x;
  g.dof = dof;
  g.lower_tail = ChiSquareLowerTail(g.chi_square, dof);
  g.upper_tail = ChiSquareUpperTail(g.chi_square, dof);
  return g;
}

GoodnessOfFit AssessGoodnessOfFit(const std::vector<HistoryFit>& histories, int free_parameters) {
  GoodnessOfFit fit;
  fit.free_parameters = free_parameters;
  for (const HistoryFit& h : histories) fit.samples += h.samples;
  const std::string prefix = "goodness of fit: ";
  if (fit.samples <= free_parameters)
    fit.warnings.push_back(prefix + std::to_string(fit.samples) + " samples for " + std::to_string(free_parameters) +
                           " free parameters: the data cannot determine them, and the values and intervals mean "
                           "nothing; fix some coefficients (--free) or add data");
  bool any_history_failed = false;
  for (const HistoryFit& h : histories) {
    const HistoryGoodness& g = h.goodness;
    const std::string name = prefix + h.experiment + "/" + h.label + ": ";
    const std::string sigma = Format("%.4g", h.sigma) + " " + SiUnit(h.quantity);
    if (g.tested && g.upper_tail < kGoodnessTail) {
      any_history_failed = true;
      fit.warnings.push_back(name + "the residuals are " + Format("%.3g", h.rms_normalised_residual) +
                             " sigma RMS, far more than noise of the stated sigma " + sigma + " gives (" +
                             TestText(g.chi_square, g.dof, g.upper_tail) +
                             "): the model, a fixed coefficient or time shift, or the sigma is wrong, and the "
                             "intervals are not to be trusted");
    }
    if (g.tested && g.lower_tail < kGoodnessTail) {
      any_history_failed = true;
      fit.warnings.push_back(name + "the residuals are only " + Format("%.3g", h.rms_normalised_residual) +
                             " sigma RMS, far less than noise of the stated sigma " + sigma + " gives (" +
                             TestText(g.chi_square, g.dof, g.lower_tail) +
                             "): the sigma is too large, and the intervals too wide. sigma is read in the unit of "
                             "the CSV column (here converted to " + SiUnit(h.quantity) +
                             "): was it given in another unit?");
    }
    const double rho = g.lag1_autocorrelation;
    if (IsGiven(rho) && rho > kStrongAutocorrelation && rho > 4.0 / std::sqrt(h.samples)) {
      fit.warnings.push_back(name + "the residuals are strongly autocorrelated (lag-1 correlation " +
                             Format("%.2f", rho) + " over " + std::to_string(h.samples) +
                             " samples): the model misses part of the signal, or the samples are closer than "
                             "the noise's correlation time; intervals that assumed independent noise would be "
                             "too narrow by a factor of about " +
                             Format("%.2g", std::sqrt(AutocorrelationInflation(rho))) +
                             ", so the printed table and the report give those that allow for it (fit.json: "
                             "std_error_autocorrelated and ci95_autocorrelated; std_error and ci95 assume "
                             "independent noise)");
    }
    if (g.tested) {
      fit.tested_histories += 1;
      fit.chi_square = (fit.tested_histories == 1 ? 0.0 : fit.chi_square) + g.chi_square;
      fit.dof = (fit.tested_histories == 1 ? 0.0 : fit.dof) + g.dof;
    }
  }
  if (fit.tested_histories > 0) {
    fit.lower_tail = ChiSquareLowerTail(fit.chi_square, fit.dof);
    fit.upper_tail = ChiSquareUpperTail(fit.chi_square, fit.dof);
    // One history's failure says it already; the sum can fail where none alone does.
    if (fit.tested_histories > 1 && !any_history_failed &&
        std::min(fit.lower_tail, fit.upper_tail) < kGoodnessTail)
      fit.warnings.push_back(prefix + "over the " + std::to_string(fit.tested_histories) +
                             " histories with a given sigma, the residuals are " +
                             (fit.upper_tail < fit.lower_tail ? "larger" : "smaller") +
                             " than the stated noise gives (" +
                             TestText(fit.chi_square, fit.dof, std::min(fit.lower_tail, fit.upper_tail)) + ")");
  }
  return fit;
}

}  // namespace cablefit
