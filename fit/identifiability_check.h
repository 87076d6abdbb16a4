// The identifiability pre-check of `cablefit check` (issue 15): which coefficients a test
// can determine, and roughly how well, before anything is fitted.
//
// The fit's own covariance (fit/uncertainty.h), evaluated at the start values (the case
// files') instead of at an optimum: cov(p) = (J^T W J)^-1, J the sensitivities of the model
// at the data's times to each free parameter (exact, through the Jets), W = 1/sigma_h^2 per
// history. That is the Cramer-Rao bound of a test that behaves as the case files say, with
// the stated noise: the standard error a fit of such data would report. A history whose
// sigma is not given is taken at 1% of its range (the fit's first pass does the same), and
// the check says so, in a note and after each verdict ("at the assumed sigma"): the errors
// scale with it. A coefficient the data do not see (a zero or near-dependent column of
// J) is named; pairs correlated beyond 0.95 are warned of. Where the start values are far
// from the truth the sensitivities are too, so the figures are a guide for planning, not
// a result.
#pragma once

#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/fit.h"

namespace cablefit {

struct PlannedParameter {
  std::string name;         // as FittedParameter::name
  std::string coefficient;  // "EA", ..., "time_shift"
  std::string unit;
  double start = 0.0;
  double std_error = kNotGiven;   // predicted; kNotGiven where not determined
  double relative = kNotGiven;    // std_error / |start|; kNotGiven for a shift or a start of 0
  bool identifiable = false;
  bool at_bound = false;          // starts on a bound: the linearisation does not judge it
  std::string verdict;            // "well determined (+- 3.1%)", "not determined by these data", ...
};

struct IdentifiabilityCheck {
  std::vector<PlannedParameter> parameters;  // the free ones, in the fit's order
  std::vector<std::string> notes;            // assumptions (sigmas taken at 1% of a range)
  std::vector<std::string> warnings;         // from the covariance (unidentifiable, correlated)
};

// Throws as Fit() for an impossible request, NumericalError if the model cannot be
// evaluated at the start values.
IdentifiabilityCheck CheckIdentifiability(const std::vector<Experiment>& experiments, const FitSettings& settings);

// The verdict of a predicted relative standard error: <= 10% "well determined", <= 50%
// "roughly determined", above "poorly determined".
std::string DeterminationVerdict(const PlannedParameter& p);

// The check as a table for the terminal, with its notes and warnings.
std::string FormatIdentifiabilityCheck(const IdentifiabilityCheck& check);

}  // namespace cablefit
