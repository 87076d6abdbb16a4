// Quantiles of Student's t distribution, for the fit's confidence intervals: with sigmas
// estimated from the residuals, value +- t_{0.975, dof} * standard error is the 95%
// interval (the normal factor 1.96 holds only when the sigmas are known).
//
// Upper tail for t >= 0: P(T > t) = I_x(dof/2, 1/2) / 2 with x = dof / (dof + t^2), I the
// regularized incomplete beta function (Abramowitz & Stegun 26.7.1, 26.5.8), evaluated by
// its continued fraction (A&S 26.5.8) with the modified Lentz method; the quantile by
// bisection on that tail, to the last bits (it is needed once per fit, never in a loop).
#pragma once

namespace cablefit {

// P(T <= t) for T ~ Student t with `dof` > 0 degrees of freedom (dof need not be an
// integer). Throws std::invalid_argument for dof <= 0 or a NaN.
double StudentTCdf(double t, double dof);

// The p-quantile, 0 < p < 1: StudentTCdf(StudentTQuantile(p, dof), dof) = p. For dof
// above 1e5 (dof = infinity included) the Cornish-Fisher expansion about the normal
// quantile to 1/dof^4, exact to ~1e-14 there. Throws std::invalid_argument for p
// outside (0, 1) or dof <= 0.
double StudentTQuantile(double p, double dof);

// The standard normal p-quantile, 0 < p < 1 (bisection on erfc's tail).
double NormalQuantile(double p);

}  // namespace cablefit
