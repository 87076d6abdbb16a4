// Tails of the chi-square distribution, for the fit's goodness-of-fit test (fit/goodness_of_fit.h).
//
// For X ~ chi-square with nu degrees of freedom, P(X <= x) = P(nu/2, x/2), the regularized
// lower incomplete gamma function (Abramowitz & Stegun 26.4.19, 6.5.1). It is evaluated by
// its power series (A&S 6.5.29) for x/2 < nu/2 + 1 and otherwise by the continued fraction
// of the upper function Q = 1 - P (A&S 6.5.31) with the modified Lentz method, each to a
// relative 1e-15; both tails are returned directly, so a tail of 1e-300 is not lost to
// cancellation.
#pragma once

namespace cablefit {

// P(X <= x), X ~ chi-square(nu), nu > 0 (need not be an integer), x >= 0.
// Throws std::invalid_argument for nu <= 0, x < 0 or a NaN.
double ChiSquareLowerTail(double x, double nu);

// P(X >= x), the complement of ChiSquareLowerTail, without cancellation.
double ChiSquareUpperTail(double x, double nu);

}  // namespace cablefit
