// Goodness of fit: do the fitted model's residuals look like the noise the experiment
// files state? (issue 13: a fit with a wrong fixed time shift, or a sigma in the wrong
// unit, used to report values and intervals without a word.)
//
// For a history with a given sigma, chi2_h = sum_i (r_i / sigma_h)^2 over its n_h samples
// is tested against chi-square with nu_h = n_h - p n_h / N degrees of freedom (its share
// of the p free parameters, N samples in all: as fit/sigma_estimate.h); all such histories
// together, chi2 = sum chi2_h against nu = sum nu_h. A tail below kGoodnessTail is a
// warning: the upper tail, residuals too large for the stated noise (the model, a fixed
// coefficient or time shift, or the sigma is wrong); the lower tail, residuals too small
// for it (sigma too large, often a sigma written in another unit than the CSV column's).
// An estimated sigma makes chi2_h = nu_h by construction: those histories are not tested.
//
// The lag-1 autocorrelation of each history's residuals in time order,
// rho_1 = sum_i (r_i - rbar)(r_{i+1} - rbar) / sum_i (r_i - rbar)^2, is a warning above
// kStrongAutocorrelation when it is also more than 4 standard deviations of white noise's
// (1/sqrt(n_h)): the intervals assume independent noise, and AR(1) noise of that rho_1
// makes them too narrow by about sqrt((1 + rho_1) / (1 - rho_1)).
//
// N <= p (no residual degree of freedom) is a warning of its own: nothing is determined.
#pragma once

#include <string>
#include <vector>

#include "src/case_spec.h"

namespace cablefit {

inline constexpr double kGoodnessTail = 1e-3;
inline constexpr double kStrongAutocorrelation = 0.5;

struct HistoryGoodness {
  bool tested = false;  // a given sigma and nu_h >= 1
  double chi_square = kNotGiven, dof = kNotGiven;
  double lower_tail = kNotGiven, upper_tail = kNotGiven;  // P(X <= chi2_h), P(X >= chi2_h)
  double lag1_autocorrelation = kNotGiven;                // kNotGiven below 3 samples
};

// `normalised_residuals`: r_i / sigma_h in time order; `dof`: nu_h.
HistoryGoodness AssessHistory(const std::vector<double>& normalised_residuals, double dof, bool sigma_given);

struct GoodnessOfFit {
  int samples = 0, free_parameters = 0;
  // Over the tested histories; kNotGiven when none was tested.
  double chi_square = kNotGiven, dof = kNotGiven, lower_tail = kNotGiven, upper_tail = kNotGiven;
  int tested_histories = 0;
  std::vector<std::string> warnings;  // each starts with "goodness of fit: "
  bool Passed() const { return warnings.empty(); }
};

// The factor by which noise of lag-1 autocorrelation rho inflates the variance of a
// smooth function of the data, against independent noise of the same sigma:
// (1 + rho) / (1 - rho) for AR(1) noise (the effective sample size n (1 - rho) / (1 + rho));
// 1 for rho <= 0 or not given, rho capped at 0.999 (a factor of 1999). Its square root
// multiplies a history's sigma for the autocorrelation-adjusted standard errors.
double AutocorrelationInflation(double rho);

struct HistoryFit;  // fit/fit.h, which holds a HistoryGoodness per history

// The combined test and every warning, from the histories' own assessments.
GoodnessOfFit AssessGoodnessOfFit(const std::vector<HistoryFit>& histories, int free_parameters);

}  // namespace cablefit
