// Student's t distribution (see student_t.h).
#include "fit/student_t.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cablefit {
namespace {

// The continued fraction of I_x(a, b) (A&S 26.5.8), by the modified Lentz method; it
// converges for x < (a + 1) / (a + b + 2), in O(sqrt(max(a, b))) terms.
double IncompleteBetaFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  // Stop when a term changes the fraction by a few ulps: 1 - DBL_EPSILON/2 is the
  // double just below 1, so a tighter test could only end on an exact 1.
  constexpr double kTolerance = 4 * DBL_EPSILON;
  const int max_terms = 1000 + static_cast<int>(20 * std::sqrt(std::max(a, b)));
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double fraction = d;
  for (int m = 1; m <= max_terms; ++m) {
    // Even step: d_{2m} = m (b - m) x / ((a + 2m - 1)(a + 2m)).
    double coefficient = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
    d = 1.0 + coefficient * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + coefficient / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    fraction *= d * c;
    // Odd step: d_{2m+1} = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)).
    coefficient = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
    d = 1.0 + coefficient * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + coefficient / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double change = d * c;
    fraction *= change;
    if (std::fabs(change - 1.0) < kTolerance) return fraction;
  }
  throw std::runtime_error("incomplete beta function: the continued fraction did not converge (a = " +
                           std::to_string(a) + ", b = " + std::to_string(b) + ", x = " + std::to_string(x) + ")");
}

// log Gamma(a + b) - log Gamma(a). For large a the two lgamma values (6e6 at a = 5e5)
// cancel to a few units and would keep only ~1e-10 of relative accuracy, so there it
// comes from the difference of the two Stirling series, log1p carrying the small ratio.
double LogGammaRatio(double a, double b) {
  if (a < 20.0) return std::lgamma(a + b) - std::lgamma(a);
  const auto series = [](double x) {
    return 1.0 / (12.0 * x) - 1.0 / (360.0 * x * x * x) + 1.0 / (1260.0 * std::pow(x, 5));
  };
  return b * std::log(a) + (a + b - 0.5) * std::log1p(b / a) - b + series(a + b) - series(a);
}

// The regularized incomplete beta function I_x(a, b), 0 <= x <= 1, given x and 1 - x
// (each computed by the caller without cancellation).
double RegularizedIncompleteBeta(double a, double b, double x, double one_minus_x) {
  if (x <= 0.0) return 0.0;
  if (one_minus_x <= 0.0) return 1.0;
  // x^a (1 - x)^b / B(a, b), in logarithms (a may be 5e6, so log x must keep its digits
  // where x is within 1e-6 of 1: from the accurate 1 - x by log1p).
  const double log_x = one_minus_x < 0.5 ? std::log1p(-one_minus_x) : std::log(x);
  const double log_one_minus_x = x < 0.5 ? std::log1p(-x) : std::log(one_minus_x);
  const double front = std::exp(LogGammaRatio(a, b) - std::lgamma(b) + a * log_x + b * log_one_minus_x);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * IncompleteBetaFraction(a, b, x) / a;
  return 1.0 - front * IncompleteBetaFraction(b, a, one_minus_x) / b;  // I_x(a, b) = 1 - I_{1-x}(b, a)
}

// Above this, quantiles come from the expansion about the normal (CornishFisher).
constexpr double kExpansionDof = 1e5;

void CheckDof(double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("Student t: degrees of freedom " + std::to_string(dof) + " must be > 0");
}

void CheckProbability(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("quantile: probability " + std::to_string(p) + " is not in (0, 1)");
}

// The x in [lo, hi] where the monotonic f crosses `target` (f(lo) and f(hi) on either
// side), to the last bits of x.
template <typename F>
double Bisect(F f, double target, double lo, double hi) {
  const bool increasing = f(lo) < f(hi);
  for (int i = 0; i < 5000; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;  // no double left between them
    ((f(mid) < target) == increasing ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// P(T > t) for t >= 0: I_x(dof/2, 1/2) / 2, x = dof / (dof + t^2), computed directly (not
// as 1 - F) so that far tails keep their relative accuracy.
double UpperTail(double t, double dof) {
  if (std::isinf(dof)) return 0.5 * std::erfc(t / std::sqrt(2.0));
  if (std::isinf(t)) return 0.0;
  // For |t| > 1e150, t^2 would overflow: x = (dof / t) / t.
  const double x = std::fabs(t) > 1e150 ? (dof / t) / t : dof / (dof + t * t);
  const double one_minus_x = std::fabs(t) > 1e150 ? 1.0 - x : t * t / (dof + t * t);
  return 0.5 * RegularizedIncompleteBeta(0.5 * dof, 0.5, x, one_minus_x);
}

// The t > 0 with UpperTail(t, dof) = q, 0 < q <= 1/2.
double UpperQuantile(double q, double dof) {
  double hi = 1.0;
  while (UpperTail(hi, dof) > q) {
    hi *= 2.0;
    if (!std::isfinite(hi)) throw std::runtime_error("Student t quantile: tail " + std::to_string(q) + " beyond range");
  }
  return Bisect([dof](double t) { return UpperTail(t, dof); }, q, 0.0, hi);
}

// The Cornish-Fisher expansion of the t quantile in powers of 1/dof (A&S 26.7.5), to
// 1/dof^4. For dof > 1e5 its next term is below 1e-19 at z = 1.96 and 1e-14 of t for
// |z| < 9 (p > 1e-19), where the continued fraction, O(sqrt(dof)) terms long, loses
// digits to rounding (3e-13 of t at dof = 1e5, 6e-11 at 5e6).
double CornishFisher(double z, double dof) {
  const double z2 = z * z;
  const double g1 = z * (z2 + 1.0) / 4.0;
  const double g2 = z * ((5.0 * z2 + 16.0) * z2 + 3.0) / 96.0;
  const double g3 = z * (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) / 384.0;
  const double g4 = z * ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) / 92160.0;
  return z + (g1 + (g2 + (g3 + g4 / dof) / dof) / dof) / dof;
}

}  // namespace

double StudentTCdf(double t, double dof) {
  CheckDof(dof);
  if (std::isnan(t)) throw std::invalid_argument("Student t CDF of NaN");
  return t >= 0 ? 1.0 - UpperTail(t, dof) : UpperTail(-t, dof);
}

double NormalQuantile(double p) {
  CheckProbability(p);
  // Bisection on the tail probability of |x|, so that both tails keep their digits.
  const double q = p < 0.5 ? p : 1.0 - p;  // exact for p >= 1/2 (Sterbenz)
  const double x = Bisect([](double y) { return 0.5 * std::erfc(y / std::sqrt(2.0)); }, q, 0.0, 40.0);
  return p < 0.5 ? -x : x;
}

double StudentTQuantile(double p, double dof) {
  CheckProbability(p);
  CheckDof(dof);
  if (dof > kExpansionDof) return CornishFisher(NormalQuantile(p), dof);
  if (p == 0.5) return 0.0;
  const double q = p < 0.5 ? p : 1.0 - p;  // exact for p >= 1/2 (Sterbenz)
  const double t = UpperQuantile(q, dof);
  return p < 0.5 ? -t : t;
}

}  // namespace cablefit
