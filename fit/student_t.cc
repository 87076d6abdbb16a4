// Student's t distribution (see student_t.h).
#include "fit/student_t.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cablefit {
namespace {

// The continued fraction of I_x(a, b) (A&S 26.5.8), by the modified Lentz method; it
// converges fast for x < (a + 1) / (a + b + 2).
double IncompleteBetaFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEpsilon = 1e-16;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double fraction = d;
  for (int m = 1; m <= 10000; ++m) {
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
    if (std::fabs(change - 1.0) < kEpsilon) break;
  }
  return fraction;
}

// log Gamma(a + b) - log Gamma(a). For large a the two lgamma values (6e6 at a = 5e5)
// cancel to a few units and would keep only ~1e-10 of relative accuracy, so there it
// comes from the difference of the two Stirling series, log1p carrying the small ratio.
double LogGammaRatio(double a, double b) {
  if (a < 20.0) return std::lgamma(a + b) - std::lgamma(a);
  const auto series = [](double x) { return 1.0 / (12.0 * x) - 1.0 / (360.0 * x * x * x) + 1.0 / (1260.0 * std::pow(x, 5)); };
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

void CheckDof(double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("Student t: degrees of freedom " + std::to_string(dof) + " must be > 0");
}

void CheckProbability(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("quantile: probability " + std::to_string(p) + " is not in (0, 1)");
}

// The x in [lo, hi] where increasing f crosses `target`, to the last bits of x.
template <typename F>
double Bisect(F f, double target, double lo, double hi) {
  for (int i = 0; i < 2000; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;  // no double left between them
    (f(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double StudentTCdf(double t, double dof) {
  CheckDof(dof);
  if (std::isnan(t)) throw std::invalid_argument("Student t CDF of NaN");
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  // P(T > |t|) = I_x(dof/2, 1/2) / 2, x = dof / (dof + t^2).
  const double x = dof / (dof + t * t), one_minus_x = t * t / (dof + t * t);
  const double tail = 0.5 * RegularizedIncompleteBeta(0.5 * dof, 0.5, x, one_minus_x);
  return t >= 0 ? 1.0 - tail : tail;
}

double NormalQuantile(double p) {
  CheckProbability(p);
  const auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  return Bisect(cdf, p, -40.0, 40.0);
}

double StudentTQuantile(double p, double dof) {
  CheckProbability(p);
  CheckDof(dof);
  if (dof > 1e7) return NormalQuantile(p);
  if (p < 0.5) return -StudentTQuantile(1.0 - p, dof);
  // The upper half: bracket [0, hi] with F(hi) >= p, then bisect.
  double hi = 1.0;
  while (StudentTCdf(hi, dof) < p && hi < 1e300) hi *= 2.0;
  return Bisect([dof](double t) { return StudentTCdf(t, dof); }, p, 0.0, hi);
}

}  // namespace cablefit
