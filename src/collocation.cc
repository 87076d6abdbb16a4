// LGL nodes, weights and the barycentric differentiation matrix (see collocation.h).
#include "src/collocation.h"

#include <cmath>
#include <numbers>
#include <string>

#include "src/error.h"

namespace cablefit {

void LegendreAndDerivative(int n, long double x, long double* value, long double* derivative) {
  long double p_prev = 1.0L, p = x;  // L_0, L_1
  if (n == 0) {
    *value = 1.0L;
    *derivative = 0.0L;
    return;
  }
  for (int k = 2; k <= n; ++k) {
    const long double p_next = ((2 * k - 1) * x * p - (k - 1) * p_prev) / k;
    p_prev = p;
    p = p_next;
  }
  *value = p;
  // L_n'(x) = n (x L_n - L_{n-1}) / (x^2 - 1); at x = +-1 use L_n'(+-1) = (+-1)^{n+1} n(n+1)/2.
  if (std::fabs(1.0L - x * x) < 1e-30L) {
    const long double sign = (x > 0 || n % 2 == 1) ? 1.0L : -1.0L;
    *derivative = sign * n * (n + 1) / 2.0L;
  } else {
    *derivative = n * (x * p - p_prev) / (x * x - 1.0L);
  }
}

Collocation MakeLglCollocation(int num_nodes) {
  if (num_nodes < kMinNodes || num_nodes > kMaxNodes) {
    throw InputError("numerics.nodes = " + std::to_string(num_nodes) + ": must be between " +
                     std::to_string(kMinNodes) + " and " + std::to_string(kMaxNodes));
  }
  const int n = num_nodes - 1;
  std::vector<long double> x(n + 1);
  x[0] = -1.0L;
  x[n] = 1.0L;
  // Interior nodes: Newton on q(x) = L_{n+1}(x) - L_{n-1}(x), whose roots are +-1 and the
  // zeros of L_n'; q'(x) = (2n + 1) L_n(x). Chebyshev–Gauss–Lobatto points start it.
  for (int j = 1; j < n; ++j) {
    long double xj = -std::cos(std::numbers::pi_v<long double> * j / n);
    for (int iter = 0; iter < 100; ++iter) {
      long double ln1, dln1, lnm1, dlnm1, ln, dln;
      LegendreAndDerivative(n + 1, xj, &ln1, &dln1);
      LegendreAndDerivative(n - 1, xj, &lnm1, &dlnm1);
      LegendreAndDerivative(n, xj, &ln, &dln);
      const long double step = (ln1 - lnm1) / ((2 * n + 1) * ln);
      xj -= step;
      if (std::fabs(step) < 1e-19L) break;
    }
    x[j] = xj;
  }
  Collocation c;
  c.n = n;
  c.sigma.resize(n + 1);
  c.weight.resize(n + 1);
  for (int j = 0; j <= n; ++j) {
    long double ln, dln;
    LegendreAndDerivative(n, x[j], &ln, &dln);
    c.sigma[j] = static_cast<double>((1.0L + x[j]) / 2.0L);
    c.weight[j] = static_cast<double>(1.0L / (n * (n + 1) * ln * ln));
  }
  c.sigma[0] = 0.0;
  c.sigma[n] = 1.0;
  // Barycentric weights in long double, then D in double with the negative-sum diagonal.
  std::vector<long double> s(n + 1), b(n + 1, 1.0L);
  for (int j = 0; j <= n; ++j) s[j] = (1.0L + x[j]) / 2.0L;
  for (int j = 0; j <= n; ++j)
    for (int k = 0; k <= n; ++k)
      if (k != j) b[j] /= (s[j] - s[k]);
  c.d.assign((n + 1) * (n + 1), 0.0);
  for (int i = 0; i <= n; ++i) {
    long double diagonal = 0.0L;
    for (int j = 0; j <= n; ++j) {
      if (j == i) continue;
      const long double dij = (b[j] / b[i]) / (s[i] - s[j]);
      c.d[i * (n + 1) + j] = static_cast<double>(dij);
      diagonal -= dij;
    }
    c.d[i * (n + 1) + i] = static_cast<double>(diagonal);
  }
  return c;
}

}  // namespace cablefit
