// The global part of a fit's search over the coefficients (issue 13): `--starts N` local
// solves (fit/local_solve.h) from N start points, the best of them kept, and the distinct
// minima they found reported with their costs.
//
// Start 1 is the case files' values. Starts 2 .. N are the points 1 .. N-1 of a Halton
// sequence (bases 2, 3, 5, ... one per free coefficient, in the layout's order) mapped into
// each free coefficient's search box (SearchBoxOf): deterministic, space-filling in every
// projection, and the same first points whatever N. The time shifts are not sampled: each
// start scans them at its own coefficients (fit/time_shift_scan.h).
//
// The starts are compared by the negative log-likelihood of their optimum up to a
// constant, the same function of the data for every start:
//   L = sum over histories with a given sigma of 1/2 RSS_h / sigma_h^2
//     + sum over histories whose sigma is estimated of n_h / 2 ln RSS_h
// (the second is the first maximised over an unknown sigma_h), RSS_h the sum of squared
// residuals in SI units. Where every sigma is given, L is the fit's cost. Two optima are
// the same minimum when every free identifiable parameter agrees within a tenth of its
// standard error at the best one (a local solve stops within ~1e-3 of one), and every
// other free parameter within 1e-3 of its scale, parameters the data cannot determine
// left out (they are warned of on their own). A distinct minimum with 2 (L - L_best) <
// 3.84, the 95% point of chi-square with one degree of freedom, is one the data do not
// tell from the best: the fit says so.
#pragma once

#include <string>
#include <vector>

#include "fit/fit.h"
#include "fit/local_solve.h"
#include "fit/parameter_layout.h"

namespace cablefit {

inline constexpr double kNearTieDeltaChiSquare = 3.84;

// Where the starts of a free coefficient are drawn: its bounds where both are given, else
// a factor of 4 either side of its start (a start of 0: [0, 0.1]), inside its bounds;
// log-scaled where the box spans a factor of 10 or more with a positive lower end.
struct SearchBox {
  double lower = 0.0, upper = 0.0;
  bool log_scaled = false;
};
SearchBox SearchBoxOf(const Parameter& p);

// The N start layouts: `layout` itself, then the Halton points.
std::vector<Layout> StartLayouts(const Layout& layout, int starts);

// L of a solve at its optimum (above); +inf if its residuals cannot be evaluated.
double NegativeLogLikelihood(LocalSolve& solve);

// What a solve ended in (fit/fit.h StartOutcome), its L included.
StartOutcome OutcomeOf(LocalSolve& solve);

// Groups the starts' outcomes into distinct minima, ordered by L (ties by the lowest
// start), with `best` (an index into outcomes) first; `best_solve` is its solve (its
// layout and the parameters it held at their bounds); fitted: at the best optimum.
// Failed starts (failure set) are left out. Adds a warning for each distinct minimum
// within the margin.
std::vector<LocalMinimum> DistinctMinima(const std::vector<StartOutcome>& outcomes, size_t best,
                                         const LocalSolve& best_solve, const std::vector<FittedParameter>& fitted,
                                         std::vector<std::string>* warnings);

}  // namespace cablefit
