// See chi_square.h.
#include "fit/chi_square.h"

#include <cmath>
#include <stdexcept>

namespace cablefit {
namespace {

constexpr double kTolerance = 1e-15;
constexpr int kMaxTerms = 100000;

void CheckArguments(double x, double nu) {
  if (!(nu > 0.0) || !(x >= 0.0) || std::isinf(nu))
    throw std::invalid_argument("chi-square tail: need nu > 0 (finite) and x >= 0");
}

// P(a, z) by the series e^-z z^a / Gamma(a+1) * sum_k z^k / ((a+1)...(a+k)), z < a + 1.
double LowerBySeries(double a, double z) {
  double term = 1.0 / a, sum = term;
  for (int k = 1; k < kMaxTerms; ++k) {
    term *= z / (a + k);
    sum += term;
    if (std::fabs(term) < std::fabs(sum) * kTolerance) break;
  }
  return sum * std::exp(-z + a * std::log(z) - std::lgamma(a));
}

// Q(a, z) by the continued fraction e^-z z^a / Gamma(a) * 1/(z+1-a- 1(1-a)/(z+3-a- ...)),
// z >= a + 1 (modified Lentz).
double UpperByContinuedFraction(double a, double z) {
  constexpr double tiny = 1e-300;
  double b = z + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < kMaxTerms; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < kTolerance) break;
  }
  return std::exp(-z + a * std::log(z) - std::lgamma(a)) * h;
}

}  // namespace

double ChiSquareLowerTail(double x, double nu) {
  CheckArguments(x, nu);
  if (x == 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  const double a = nu / 2, z = x / 2;
  return z < a + 1 ? LowerBySeries(a, z) : 1.0 - UpperByContinuedFraction(a, z);
}

double ChiSquareUpperTail(double x, double nu) {
  CheckArguments(x, nu);
  if (x == 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  const double a = nu / 2, z = x / 2;
  return z < a + 1 ? 1.0 - LowerBySeries(a, z) : UpperByContinuedFraction(a, z);
}

}  // namespace cablefit
