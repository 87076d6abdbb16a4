// CompareHistories (reports/metrics.h), which pairs and compares a measured and a computed
// history: row 3 of docs/metrics.md's reference table through it, its defaults (the last
// 10% as the steady state, the pairing gap, the amplitude reference), the pairing of
// extrema where one side has extra ones, and the phase-removed amplitude. Signals from
// tests/metrics_signals.h, each test's reference in its comment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "reports/metrics.h"
#include "src/error.h"
#include "tests/metrics_signals.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace compare_histories_test {

using testing::Bump;
using testing::DecayingSine;
using testing::DecayingSineCurvature;
using testing::kOmega;
using testing::kPi;
using testing::Sample;
using testing::Transient;
using testing::TransientEnergy;

// Row 3 through CompareHistories at dt = 1e-3 (the O(n K) lag search at 1e-5 would take
// minutes). Steady values 0, the static values before the transient, so that c_s = 1.1 m_s;
// the reference is then the measured range.
//  - lag: exactly -0.1 for the continuous correlation; c switches on at t = 0.1 with a slope,
//    which puts a one-sided |tau|^3 term into the peak and an O(dt^2) bias into the parabola:
//    3.3e-7 s at dt = 1e-3, 3.3e-5 s at 1e-2 (measured). Tolerance 1e-6 s = dt/1000.
//  - extrema: the shift is 100 samples, so c's samples are 1.1 times m's and the pairs match
//    to round-off (1e-12); the extremum time itself has the parabola's bias, 2e-7 s (measured),
//    against t_k = (atan(1.5 w) + k pi)/w: tolerance 1e-6 s; values to 1e-8 (measured 1e-9).
//  - phase removed: c read at t_m - tau* by linear interpolation between its samples, which
//    undercuts a peak by at most |c''| dt^2/8 (c'' = 1.1 m''(t_m), closed form) and never
//    overshoots it: (plain - phase removed) has the sign of the extremum and is at most that
//    bound (x 100/reference); the slack 1e-7 % covers the parabola's value error of c_k and
//    the 3e-7 s lag error times the interpolant's slope there (both ~1e-9 absolute).
//  - S&G and Russell: the trapezoid error at dt = 1e-3 against 1e-5 is at most 3.6e-7 (O(dt^2),
//    from c's kink at t = 0.1), so the table's 1e-6 still holds with 2e-6.
TEST(CompareHistories, ReferenceRowThreeLagsAndScalesItsExtrema) {
  const double dt = 1e-3;
  const UniformSignal measured = Sample(DecayingSine, 0.0, 5.0, dt);
  const UniformSignal computed =
      Sample([](double t) { return t >= 0.1 ? 1.1 * DecayingSine(t - 0.1) : 0.0; }, 0.0, 5.0, dt);
  MetricOptions options;
  options.measured_steady = 0.0;
  options.computed_steady = 0.0;
  const ComparisonMetrics r = CompareHistories(measured, computed, options);
  EXPECT_NEAR(r.lag_s, -0.1, 1e-6);
  EXPECT_DOUBLE_EQ(r.amplitude_reference, *std::max_element(measured.value.begin(), measured.value.end()) -
                                              *std::min_element(measured.value.begin(), measured.value.end()));
  // Extrema at 0.276 + 0.6 k s, k = 0..7, inside [0, 5] for m and, 0.1 s later, for c.
  ASSERT_EQ(r.extrema.size(), 8u);
  const double first_extremum = std::atan(1.5 * kOmega) / kOmega;
  for (size_t k = 0; k < r.extrema.size(); ++k) {
    const ExtremumPair& p = r.extrema[k];
    const double t_k = first_extremum + static_cast<double>(k) * kPi / kOmega;
    EXPECT_EQ(p.measured.maximum, k % 2 == 0) << k;
    EXPECT_EQ(p.computed.maximum, p.measured.maximum) << k;
    EXPECT_NEAR(p.measured.time_s, t_k, 1e-6) << k;
    EXPECT_NEAR(p.measured.value, DecayingSine(t_k), 1e-8) << k;
    EXPECT_NEAR(p.time_error_s, 0.1, 1e-12) << k;  // the model lags
    EXPECT_NEAR(p.computed.value, 1.1 * p.measured.value, 1e-12) << k;
    const double expected_pct = 0.1 * p.measured.value / r.amplitude_reference * 100.0;
    EXPECT_NEAR(p.amplitude_error_pct, expected_pct, 1e-9) << k;
    const double undercut = (p.measured.maximum ? 1.0 : -1.0) *
                            (p.amplitude_error_pct - p.amplitude_error_phase_removed_pct);
    const double bound =
        1.1 * std::fabs(DecayingSineCurvature(t_k)) * dt * dt / 8.0 / r.amplitude_reference * 100.0;
    EXPECT_GE(undercut, -1e-7) << k;
    EXPECT_LE(undercut, bound + 1e-7) << k;
  }
  EXPECT_TRUE(r.unpaired_measured.empty());
  EXPECT_TRUE(r.unpaired_computed.empty());
  EXPECT_NEAR(r.sprague_geers.magnitude, 0.099900, 2e-6);
  EXPECT_NEAR(r.sprague_geers.phase, 0.164316, 2e-6);
  EXPECT_NEAR(r.sprague_geers.comprehensive, 0.192301, 2e-6);
  EXPECT_NEAR(r.russell.magnitude, 0.075812, 2e-6);
  EXPECT_NEAR(r.russell.comprehensive, 0.160373, 2e-6);
  // Steady values 0: the dynamic parts are the raw signals.
  EXPECT_DOUBLE_EQ(r.sprague_geers_raw.phase, r.sprague_geers.phase);
}

// Row 1 (c = 1.2 m) with every option left to its default. Steady values: the means of the
// last 10% (t in [4.5, 5]); c's is 1.2 times m's, so the dynamic parts keep c = 1.2 m and M =
// 0.2, P = 0 to round-off. m's steady value against the integral mean of m over [4.5, 5]
// (closed form below): the mean of the 501 samples differs from it by dt/(0.5 + dt) times
// ((m(4.5) + m(5))/2 - mean) = 2.2e-6 (the end-point term of Euler-Maclaurin); tolerance 1e-5.
// The reference is |m_s| (0.0106, not zero). Identical sample times:
// the time errors vanish to round-off, the lag to 1e-3 dt (the parabola through a peak that
// is symmetric up to the window edges).
TEST(CompareHistories, DefaultsUseTheLastTenPercent) {
  const double dt = 1e-3;
  const UniformSignal measured = Sample(DecayingSine, 0.0, 5.0, dt);
  const UniformSignal computed = Sample([](double t) { return 1.2 * DecayingSine(t); }, 0.0, 5.0, dt);
  const ComparisonMetrics r = CompareHistories(measured, computed);
  // integral of exp(-t/a) sin(w t) = -exp(-t/a) (sin(w t)/a + w cos(w t)) / (1/a^2 + w^2)
  const auto antiderivative = [](double t) {
    const double a = 1.5;
    return -std::exp(-t / a) * (std::sin(kOmega * t) / a + kOmega * std::cos(kOmega * t)) /
           (1.0 / (a * a) + kOmega * kOmega);
  };
  const double tail_mean = (antiderivative(5.0) - antiderivative(4.5)) / 0.5;
  EXPECT_NEAR(r.measured_steady, tail_mean, 1e-5);
  EXPECT_NEAR(r.computed_steady, 1.2 * r.measured_steady, 1e-15);
  EXPECT_DOUBLE_EQ(r.amplitude_reference, std::fabs(r.measured_steady));
  EXPECT_NEAR(r.lag_s, 0.0, 1e-3 * dt);
  EXPECT_NEAR(r.sprague_geers.magnitude, 0.2, 1e-12);
  EXPECT_NEAR(r.sprague_geers.phase, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.t1, 0.0);
  EXPECT_NEAR(r.t2, 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.dt, dt);
  ASSERT_EQ(r.extrema.size(), 8u);
  for (const ExtremumPair& p : r.extrema) {
    EXPECT_NEAR(p.time_error_s, 0.0, 1e-12);
    const double expected = 0.2 * (p.measured.value - r.measured_steady) / r.amplitude_reference * 100.0;
    EXPECT_NEAR(p.amplitude_error_pct, expected, 1e-9 * std::fabs(expected));
  }
}

// The model lags by 0.4 s with 1.1 times the amplitude, and has an extra pulse 0.2 Bump(t, 0.9,
// 0.06) before its transient (from t = 1.4): one extra maximum (0.9 s) and minimum (the ~0
// between pulse and transient). k-th-with-k-th pairing would be off by one throughout. Once
// the lag is removed, each transient extremum of c sits at t_m (c's samples are 1.1 times m's
// 40 samples earlier, to round-off) while the pulse's two are >= 0.3 s from every m extremum
// of their kind, beyond the default gap (a quarter of the 0.6 s spacing): 8 pairs with time
// error +0.4 s and amplitude error 0.1 m_k / range x 100 (both to 1e-9: round-off), the pulse's
// two extrema unpaired. (The lag is above a quarter of the 1.2 s period: with the wrong sign,
// |t_c - tau* - t_m| = 0.8 s, nothing would pair.) Phase removed: c(t_m + 0.4) by linear
// interpolation, the 10% less the interpolation's undercut, at most max |c''| dt^2/8 over the
// sample interval (c'' by central differences of the closed form, h = 1e-4, at t_c and
// t_c +- dt, as c'' varies by ~6% over dt here; measured undercuts up to 98% of the bound),
// slack 1e-7 %.
// Lag: the pulse is zero (below e^-25) where m(t + tau) is not and at the overlap's start
// (t <= 0.6), so it only adds its energy E_p to c's over the overlap: the correlation peaks at
// -0.4, 40 samples (parabola bias as in the pure-shift test, 1e-3 dt; measured 4e-16 s, the
// peak being on the grid), with the value 1.1 E_m / sqrt((1.21 E_m + E_p) E_m) = 1/sqrt(1 +
// E_p/(1.21 E_m)) = 0.9934 (E_m, E_p closed forms). The trapezoid sums match those integrals
// to round-off (smooth integrands vanishing at both ends; measured 7e-16): tolerance 1e-9.
TEST(CompareHistories, ExtraComputedExtremaAreLeftUnpaired) {
  const double dt = 0.01;
  const UniformSignal measured = Sample(Transient, 0.0, 20.0, dt);
  const auto model = [](double t) { return 1.1 * Transient(t - 0.4) + 0.2 * Bump(t, 0.9, 0.06); };
  const UniformSignal computed = Sample(model, 0.0, 20.0, dt);
  MetricOptions options;
  options.measured_steady = 0.0;
  options.computed_steady = 0.0;
  options.min_prominence = 0.01;
  options.max_lag_s = 0.6;
  const ComparisonMetrics r = CompareHistories(measured, computed, options);
  EXPECT_NEAR(r.lag_s, -0.4, 1e-3 * dt);
  const double pulse_energy = 0.04 * 0.06 * std::sqrt(kPi / 2.0);
  EXPECT_NEAR(r.lag_correlation, 1.0 / std::sqrt(1.0 + pulse_energy / (1.21 * TransientEnergy())), 1e-9);
  ASSERT_EQ(FindExtrema(computed, 0.01).size(), FindExtrema(measured, 0.01).size() + 2);
  ASSERT_EQ(r.extrema.size(), 8u);
  for (size_t k = 0; k < r.extrema.size(); ++k) {
    const ExtremumPair& p = r.extrema[k];
    EXPECT_NEAR(p.time_error_s, 0.4, 1e-9) << k;
    const double expected_pct = 0.1 * p.measured.value / r.amplitude_reference * 100.0;
    EXPECT_NEAR(p.amplitude_error_pct, expected_pct, 1e-9) << k;
    double curvature = 0.0;
    for (const double t : {p.computed.time_s - dt, p.computed.time_s, p.computed.time_s + dt}) {
      const double h = 1e-4;
      curvature = std::max(curvature, std::fabs(model(t + h) - 2.0 * model(t) + model(t - h)) / (h * h));
    }
    const double bound = curvature * dt * dt / 8.0 / r.amplitude_reference * 100.0;
    const double undercut =
        (p.measured.maximum ? 1.0 : -1.0) * (expected_pct - p.amplitude_error_phase_removed_pct);
    EXPECT_GE(undercut, -1e-7) << k;
    EXPECT_LE(undercut, bound + 1e-7) << k;
  }
  ASSERT_EQ(r.unpaired_computed.size(), 2u);
  EXPECT_TRUE(r.unpaired_computed[0].maximum);
  EXPECT_NEAR(r.unpaired_computed[0].time_s, 0.9, 1e-3);
  EXPECT_FALSE(r.unpaired_computed[1].maximum);
  EXPECT_TRUE(r.unpaired_measured.empty());
}

// The review's case (a rubber payout: a 0.06 N noise dip in the data at 0.33 s was paired
// with the model's real first minimum, while the data's own was dropped), on the transient:
// m = Transient + a dip -0.06 Bump(t, 0.33, 0.02) where m is otherwise 0, c = 1.1 m(t - 0.24)
// without the dip. With a 1% threshold the dip is an extremum (prominence 0.06); k-th-with-k-th
// pairing would pair it with c's first minimum. It is over 1 s from every c minimum after the lag
// (-0.24 s, exact: the dip meets c = 0 and adds a constant to m's overlap energy), beyond the
// default gap: unpaired, and all the transient's pairs have time error +0.24 s and amplitude
// error 0.1 m_k / range x 100 (round-off: 1e-9). Default threshold with noise_sigma = 0.03 N:
// 3 sigma = 0.09 > 5% of the range (0.05 x 0.99 = 0.049) and above the dip's 0.06, so the dip
// is no extremum; without noise_sigma it is (0.06 > 0.049).
TEST(CompareHistories, ExtraMeasuredNoiseDipIsLeftUnpaired) {
  const double dt = 0.01;
  const UniformSignal measured =
      Sample([](double t) { return Transient(t) - 0.06 * Bump(t, 0.33, 0.02); }, 0.0, 20.0, dt);
  const UniformSignal computed = Sample([](double t) { return 1.1 * Transient(t - 0.24); }, 0.0, 20.0, dt);
  MetricOptions options;
  options.measured_steady = 0.0;
  options.computed_steady = 0.0;
  options.max_lag_s = 0.6;
  MetricOptions one_percent = options;
  one_percent.min_prominence = 0.01;
  const ComparisonMetrics r = CompareHistories(measured, computed, one_percent);
  EXPECT_NEAR(r.lag_s, -0.24, 1e-3 * dt);
  ASSERT_EQ(r.unpaired_measured.size(), 1u);
  EXPECT_FALSE(r.unpaired_measured[0].maximum);
  EXPECT_NEAR(r.unpaired_measured[0].time_s, 0.33, 1e-3);
  EXPECT_TRUE(r.unpaired_computed.empty());
  ASSERT_EQ(r.extrema.size(), 8u);
  for (size_t k = 0; k < r.extrema.size(); ++k) {
    const ExtremumPair& p = r.extrema[k];
    EXPECT_NEAR(p.time_error_s, 0.24, 1e-9) << k;
    EXPECT_NEAR(p.amplitude_error_pct, 0.1 * p.measured.value / r.amplitude_reference * 100.0, 1e-9) << k;
  }
  const auto [lo, hi] = std::minmax_element(measured.value.begin(), measured.value.end());
  ASSERT_LT(0.05 * (*hi - *lo), 0.06);
  ASSERT_GT(0.05 * (*hi - *lo), 0.0);
  EXPECT_EQ(CompareHistories(measured, computed, options).unpaired_measured.size(), 1u);  // 5%: the dip counts
  MetricOptions noisy = options;
  noisy.noise_sigma = 0.03;
  const ComparisonMetrics quiet = CompareHistories(measured, computed, noisy);
  EXPECT_TRUE(quiet.unpaired_measured.empty());
  ASSERT_FALSE(quiet.extrema.empty());
  for (const ExtremumPair& p : quiet.extrema) EXPECT_NEAR(p.time_error_s, 0.24, 1e-9);
}

// Extrema at known times: bumps +-Bump(t, T_k, 0.02) at T = 1, 2, 3, 4, 5.8 s (signs +-+-+)
// in m, and at 1, 2, 3.28, 4, 6 s in c, on [0, 7] at dt = 1e-3 (on the grid: the parabola puts
// each extremum at its bump's centre to round-off, 1e-9). The lag is 0 (three bumps aligned;
// the displaced ones overlap their partners by e^-49 at most): to 1e-3 dt. m's spacings are
// 1, 1, 1, 1.8 s, median 1 s (mean 1.2), so the default gap is 0.25 s: the maximum at 6 pairs
// (0.2 s off), the one at 3.28 does not (0.28 s; it would with the mean, or a third): m's 3
// and c's 3.28 are listed unpaired, and the pair after them is still 5.8 with 6 (k-th-with-k-th
// would pair 3 with 3.28). A gap of 0.35 s pairs all five, one of 0.15 s leaves 6 unpaired too.
// With fewer than two extrema the gap is 10% of the window: single bumps (width 0.1) at 2 (m)
// and 2.45 s (c) with the lag held to -0.05 s by max_lag_s (the boundary, since the correlation
// rises towards -0.45 s), 0.4 s apart after it: paired on [0, 6] (gap 0.6 s), not on [0, 3.5]
// (0.35 s). There the correlation at the lag, exp(-(0.4)^2 / (2 0.1^2)) = 3.4e-4 for two equal
// Gaussians, says the lag is ill-defined (checked < 1e-3).
TEST(CompareHistories, PairingGapDefaultsToAQuarterOfTheMedianSpacing) {
  const double dt = 1e-3;
  const auto train = [](std::vector<double> centers) {
    return [centers](double t) {
      double x = 0.0;
      for (size_t k = 0; k < centers.size(); ++k) x += (k % 2 == 0 ? 1.0 : -1.0) * Bump(t, centers[k], 0.02);
      return x;
    };
  };
  const UniformSignal measured = Sample(train({1, 2, 3, 4, 5.8}), 0.0, 7.0, dt);
  const UniformSignal computed = Sample(train({1, 2, 3.28, 4, 6}), 0.0, 7.0, dt);
  MetricOptions options;
  options.measured_steady = 0.0;
  options.computed_steady = 0.0;
  const ComparisonMetrics r = CompareHistories(measured, computed, options);
  EXPECT_NEAR(r.lag_s, 0.0, 1e-3 * dt);
  ASSERT_EQ(r.extrema.size(), 4u);
  const std::vector<double> measured_times = {1, 2, 4, 5.8}, time_errors = {0, 0, 0, 0.2};
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(r.extrema[k].measured.time_s, measured_times[k], 1e-9) << k;
    EXPECT_NEAR(r.extrema[k].time_error_s, time_errors[k], 1e-9) << k;
  }
  ASSERT_EQ(r.unpaired_measured.size(), 1u);
  EXPECT_NEAR(r.unpaired_measured[0].time_s, 3.0, 1e-9);
  ASSERT_EQ(r.unpaired_computed.size(), 1u);
  EXPECT_NEAR(r.unpaired_computed[0].time_s, 3.28, 1e-9);
  MetricOptions wide = options;
  wide.max_pair_gap_s = 0.35;
  EXPECT_EQ(CompareHistories(measured, computed, wide).extrema.size(), 5u);
  MetricOptions narrow = options;
  narrow.max_pair_gap_s = 0.15;
  const ComparisonMetrics n = CompareHistories(measured, computed, narrow);
  EXPECT_EQ(n.extrema.size(), 3u);
  EXPECT_EQ(n.unpaired_computed.size(), 2u);

  MetricOptions held = options;
  held.max_lag_s = 0.05;
  for (const double t2 : {6.0, 3.5}) {
    const UniformSignal one_m = Sample([](double t) { return Bump(t, 2.0, 0.1); }, 0.0, t2, dt);
    const UniformSignal one_c = Sample([](double t) { return Bump(t, 2.45, 0.1); }, 0.0, t2, dt);
    const ComparisonMetrics single = CompareHistories(one_m, one_c, held);
    EXPECT_NEAR(single.lag_s, -0.05, 1e-12) << t2;
    EXPECT_LT(single.lag_correlation, 1e-3) << t2;
    EXPECT_EQ(single.extrema.size(), t2 > 5.0 ? 1u : 0u) << t2;
    EXPECT_EQ(single.unpaired_measured.size(), t2 > 5.0 ? 0u : 1u) << t2;
  }
}

// Noisy data against a smooth model: the ripple adds extrema to the data only, so the gap
// comes from the sparser signal (the model's single dip: 10% of the 5 s window, 0.5 s),
// and the data's real dip pairs with the model's 0.11 s later. Reference: the constructed
// dips at 1.145 and 1.255 s (a dip -0.5 Bump; ripple -0.08 cos(2 pi 9 (t - 1.145)), whose
// prominence is above the explicit threshold 0.05 and whose minimum sits on the dip, so the
// sum's minimum is exactly there); tolerance 1e-5 s, the parabola refinement on a 1 ms grid.
TEST(CompareHistories, NoisyDataPairWithTheSmoothModelsFeature) {
  const double dt = 1e-3;
  const UniformSignal measured =
      Sample([](double t) { return 4.0 - 0.5 * Bump(t, 1.145, 0.3) - 0.08 * std::cos(2 * M_PI * 9 * (t - 1.145)); },
             0.0, 5.0, dt);
  const UniformSignal computed = Sample([](double t) { return 4.0 - 0.5 * Bump(t, 1.255, 0.3); }, 0.0, 5.0, dt);
  MetricOptions options;
  options.measured_steady = options.computed_steady = 4.0;
  options.min_prominence = 0.05;
  options.max_lag_s = 0.3;
  const ComparisonMetrics r = CompareHistories(measured, computed, options);
  ASSERT_GT(r.unpaired_measured.size(), 10u) << "the ripple's extrema stay unpaired";
  ASSERT_EQ(r.extrema.size(), 1u);
  EXPECT_FALSE(r.extrema[0].measured.maximum);
  EXPECT_NEAR(r.extrema[0].computed.time_s, 1.255, 1e-6);
  EXPECT_NEAR(r.extrema[0].time_error_s, 0.11, 1e-5);
}

// A computed extremum within the gap of two measured ones of its kind goes to the nearer one when
// that one would take it: m has maxima at 1.0 and 1.2 s (a minimum at 1.1 between), c a maximum
// at 1.15 s (and the minimum at 1.1), as +-Bump(t, T, 0.01) on [0, 2] at dt = 1e-3; the lag is
// held at 0 (max_lag_s below dt), the gap at 0.2 s. The walk meets m's 1.0 first (0.15 s from
// 1.15, within the gap), but 1.15 is m's 1.2's nearest (0.05 s): pairs (1.1, 1.1) and (1.2,
// 1.15), time error -0.05 s (to 1e-9: round-off of the parabola on bumps on the grid); m's 1.0
// unpaired. (Taking the first within the gap would leave 1.2 unpaired with 1.0 paired 0.15 s off.)
TEST(CompareHistories, PairingLeavesAComputedExtremumToTheNearerMeasuredOne) {
  const double dt = 1e-3;
  const UniformSignal measured =
      Sample([](double t) { return Bump(t, 1.0, 0.01) - Bump(t, 1.1, 0.01) + Bump(t, 1.2, 0.01); }, 0.0, 2.0, dt);
  const UniformSignal computed =
      Sample([](double t) { return Bump(t, 1.15, 0.01) - Bump(t, 1.1, 0.01); }, 0.0, 2.0, dt);
  MetricOptions options;
  options.measured_steady = 0.0;
  options.computed_steady = 0.0;
  options.max_lag_s = 0.5 * dt;
  options.max_pair_gap_s = 0.2;
  const ComparisonMetrics r = CompareHistories(measured, computed, options);
  EXPECT_EQ(r.lag_s, 0.0);
  ASSERT_EQ(r.extrema.size(), 2u);
  EXPECT_FALSE(r.extrema[0].measured.maximum);
  EXPECT_NEAR(r.extrema[0].time_error_s, 0.0, 1e-9);
  EXPECT_NEAR(r.extrema[1].measured.time_s, 1.2, 1e-9);
  EXPECT_NEAR(r.extrema[1].time_error_s, -0.05, 1e-9);
  ASSERT_EQ(r.unpaired_measured.size(), 1u);
  EXPECT_NEAR(r.unpaired_measured[0].time_s, 1.0, 1e-9);
  EXPECT_TRUE(r.unpaired_computed.empty());
}

// The phase-removed amplitude reads c at t_m - tau*: m = sin(2 pi t), c = 1.1 sin(2 pi (t + s))
// with s = 0.1234 s (the model leads, tau* = s), steady values 0 and reference 1, on [0, 6] at
// dt = 1e-3, the lag searched over +-0.45 s (one period's worth would include s - 1 and s + 1:
// equal correlation, up to the grid's edge effects, ~1e-9, which the tie rule cannot order).
// Plain: c_k = +-1.1 against m_k = +-1 at t_m = 1/4 + k/2 (on the grid): +-10%.
// Phase removed: c(t_m - s) = +-1.1 for the continuous c, and the code interpolates linearly
// between samples, so the reference is that interpolant of the closed form at t_m - s (undercut
// 1.1 (2 pi)^2 f(1 - f) dt^2/2 x 100 = 5e-4 %, f = 0.6 the position between samples). The
// other sign, c(t_m + s) = +-1.1 cos(4 pi s), would give -98%. Tolerance 1e-5 %: the lag's
// parabola error (4.7e-8 s measured, 1e-6 s guaranteed) times the interpolant's slope there,
// <= 1.1 (2 pi)^2 dt = 0.043 /s (measured 2e-8 %). The correlation at the lag is 1 (exact
// shift: Cauchy-Schwarz) less the vertex error of a parabola through cos at 3 points,
// O((2 pi dt)^4) = 2e-9: to 1e-8 (measured: 1 after the clamp to <= 1).
TEST(CompareHistories, PhaseRemovedAmplitudeReadsTheModelAtTheShiftedTime) {
  const double dt = 1e-3, s = 0.1234;
  const auto model = [s](double t) { return 1.1 * std::sin(2 * kPi * (t + s)); };
  const UniformSignal measured = Sample([](double t) { return std::sin(2 * kPi * t); }, 0.0, 6.0, dt);
  const UniformSignal computed = Sample(model, 0.0, 6.0, dt);
  MetricOptions options;
  options.measured_steady = 0.0;
  options.computed_steady = 0.0;
  options.amplitude_reference = 1.0;
  options.max_lag_s = 0.45;
  const ComparisonMetrics r = CompareHistories(measured, computed, options);
  EXPECT_NEAR(r.lag_s, s, 1e-3 * dt);
  EXPECT_NEAR(r.lag_correlation, 1.0, 1e-8);
  EXPECT_LE(r.lag_correlation, 1.0);
  ASSERT_GE(r.extrema.size(), 10u);
  for (const ExtremumPair& p : r.extrema) {
    const double sign = p.measured.maximum ? 1.0 : -1.0;
    EXPECT_NEAR(p.amplitude_error_pct, sign * 10.0, 1e-6) << p.measured.time_s;
    const double t = p.measured.time_s - s;
    ASSERT_GE(t, 0.0);
    const double i = std::floor(t / dt), f = t / dt - i;
    const double interpolated = (1.0 - f) * model(i * dt) + f * model((i + 1.0) * dt);
    EXPECT_NEAR(p.amplitude_error_phase_removed_pct, (interpolated - sign) * 100.0, 1e-5) << p.measured.time_s;
    EXPECT_NEAR(p.amplitude_error_phase_removed_pct, sign * 10.0, 6e-4) << p.measured.time_s;
  }
}

// A transient that has decayed by the end (to 1e-12 over the last 10%): its default steady
// value is round-off, not a scale, so the amplitude reference is the measured range (|m_s|
// would make the 10% amplitude errors ~1e13 %).
TEST(CompareHistories, DefaultReferenceIsTheRangeWhenTheSteadyValueVanishes) {
  const UniformSignal measured = Sample(Transient, 0.0, 20.0, 0.01);
  const UniformSignal computed = Sample([](double t) { return 1.1 * Transient(t); }, 0.0, 20.0, 0.01);
  const ComparisonMetrics r = CompareHistories(measured, computed);
  EXPECT_NE(r.measured_steady, 0.0);
  EXPECT_NEAR(r.measured_steady, 0.0, 1e-10);
  const auto [lo, hi] = std::minmax_element(measured.value.begin(), measured.value.end());
  EXPECT_DOUBLE_EQ(r.amplitude_reference, *hi - *lo);
  ASSERT_FALSE(r.extrema.empty());
  for (const ExtremumPair& p : r.extrema) EXPECT_LT(std::fabs(p.amplitude_error_pct), 10.0);
}

// A periodic response whose cycles differ a little (amplitude 1 + 0.05 t), and a model that
// is its exact copy shifted by 0.9 of a period, c(t) = m(t + 0.9 P): the correlation is 1
// (the energies are normalised over the overlap) at tau = 0.9 P, and just below 1 at
// -0.1 P, where the model's cycles meet the data's neighbours. Over a quarter of the 8 P
// window the search finds 0.9 P (checked: the case the option exists for); with period_s
// it finds the lag within half a period, -0.1 P. Tolerance 1e-4 P: the amplitude's slope
// biases the correlation's peak (measured 1.35e-5 P).
TEST(CompareHistories, PeriodicLagIsSearchedWithinHalfAPeriod) {
  const double period = 1.0, dt = 1e-3;
  const auto m = [&](double t) { return (1.0 + 0.05 * t) * std::sin(2.0 * kPi * t / period); };
  const UniformSignal measured = Sample(m, 0.0, 8.0 * period, dt);
  const UniformSignal computed = Sample([&](double t) { return m(t + 0.9 * period); }, 0.0, 8.0 * period, dt);
  MetricOptions options;
  options.measured_steady = options.computed_steady = 0.0;
  EXPECT_NEAR(CompareHistories(measured, computed, options).lag_s, 0.9 * period, 1e-3 * dt);
  options.period_s = period;
  EXPECT_NEAR(CompareHistories(measured, computed, options).lag_s, -0.1 * period, 1e-4 * period);
  options.period_s = -1.0;
  EXPECT_THROW(CompareHistories(measured, computed, options), InputError);
}

// Per-cycle errors of c(t) = 0.5 + 1.1 sin(w (t - delta)) against m(t) = 0.5 + sin(w t),
// P = 1 s, delta = 0.0123 s (between samples), on [0, 4 P] at dt = 1 ms. Exactly: each
// maximum is m 1.5 at t = 1/4 + k, c 1.6 at delta later (error 0.1, 5% of the given
// reference 2); each minimum m -0.5 at 3/4 + k, c -0.6 (error -0.1); and the RMS of c - m
// over a period is sqrt((1.1^2 + 1 - 2.2 cos(w delta)) / 2). The periods centred on the
// maxima at 1.25, 2.25, 3.25 s lie inside [0, 4] (0.25's starts before 0, 4.25's ends
// after 4), and those on the minima at 0.75, 1.75, 2.75 s: six cycles, by start time.
// Tolerances: the parabola through three samples of a sine places its vertex within
// (w dt)^2 dt ~ 4e-8 s and (w dt)^4 ~ 2e-9 of its value (measured 6e-10 s and 2e-11, set
// to 1e-8 s and 1e-9). The data's extrema lie on samples (k/4 at dt = 1 ms), so each
// cycle spans exactly one period of samples, over which the trapezoid rule integrates a
// trigonometric polynomial exactly: the RMS to round-off (measured 2e-14, set to 1e-12).
TEST(CompareHistories, PerCycleErrorsOfAShiftedScaledSine) {
  const double period = 1.0, dt = 1e-3, delta = 0.0123, w = 2.0 * kPi / period;
  const UniformSignal measured = Sample([&](double t) { return 0.5 + std::sin(w * t); }, 0.0, 4.0, dt);
  const UniformSignal computed =
      Sample([&](double t) { return 0.5 + 1.1 * std::sin(w * (t - delta)); }, 0.0, 4.0, dt);
  MetricOptions options;
  options.period_s = period;
  options.amplitude_reference = 2.0;
  options.measured_steady = options.computed_steady = 0.5;  // the lag of the dynamic parts is then delta
  const ComparisonMetrics r = CompareHistories(measured, computed, options);
  EXPECT_NEAR(r.lag_s, -delta, 1e-3 * dt);
  ASSERT_EQ(r.cycles.size(), 6u);
  const double rms = std::sqrt((1.21 + 1.0 - 2.2 * std::cos(w * delta)) / 2.0);
  for (size_t k = 0; k < r.cycles.size(); ++k) {
    const CycleErrors& c = r.cycles[k];
    const bool maximum = k % 2 == 1;  // 0.75 (min), 1.25 (max), 1.75 (min), ...
    const double centre = 0.75 + 0.5 * static_cast<double>(k);
    EXPECT_EQ(c.maximum, maximum) << k;
    EXPECT_NEAR(c.t_start, centre - 0.5, 1e-8) << k;
    EXPECT_NEAR(c.t_end, centre + 0.5, 1e-8) << k;
    EXPECT_NEAR(c.measured_time_s, centre, 1e-8) << k;
    EXPECT_NEAR(c.measured, maximum ? 1.5 : -0.5, 1e-9) << k;
    EXPECT_NEAR(c.computed, maximum ? 1.6 : -0.6, 1e-9) << k;
    EXPECT_NEAR(c.error, maximum ? 0.1 : -0.1, 1e-9) << k;
    EXPECT_NEAR(c.error_pct, maximum ? 5.0 : -5.0, 1e-7) << k;
    EXPECT_NEAR(c.time_error_s, delta, 1e-8) << k;
    EXPECT_NEAR(c.rms_error / rms, 1.0, 1e-12) << k;
  }
  // Without a period: no cycles.
  options.period_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(CompareHistories(measured, computed, options).cycles.empty());
}

// A growing model half a period and a little behind the data, c = (1 + t/2) sin(w (t -
// 0.52)): in each maximum's window its larger value is the right edge's (its next peak lies
// 0.02 s beyond, its peak inside is lower). The edge is taken as it is, not refined by a
// parabola that would put the extreme's time half a sample outside the window and its
// value off the signal; reference: the window and the signal's own samples, exactly.
TEST(CompareHistories, CycleExtremeOnTheWindowsEdgeStaysInTheWindow) {
  const double w = 2.0 * kPi, dt = 1e-3;
  const auto model = [&](double t) { return (1.0 + 0.5 * t) * std::sin(w * (t - 0.52)); };
  const UniformSignal measured = Sample([&](double t) { return std::sin(w * t); }, 0.0, 4.0, dt);
  const UniformSignal computed = Sample(model, 0.0, 4.0, dt);
  MetricOptions options;
  options.period_s = 1.0;
  const ComparisonMetrics r = CompareHistories(measured, computed, options);
  ASSERT_FALSE(r.cycles.empty());
  for (const CycleErrors& c : r.cycles) {
    EXPECT_GE(c.computed_time_s, c.t_start) << c.t_start;
    EXPECT_LE(c.computed_time_s, c.t_end) << c.t_start;
    if (c.maximum) {
      EXPECT_DOUBLE_EQ(c.computed_time_s, c.t_end) << c.t_start;  // the edge, on a sample here
    }
    EXPECT_DOUBLE_EQ(c.computed, model(c.computed_time_s)) << c.t_start;
  }
}

// Pearson's r at zero lag: 1 for any c = a + b m with b > 0, -1 with b < 0, and for m = sin,
// c = sin + cos over two whole periods psi(m, c) / sqrt(psi(m, m) psi(c, c)) =
// (1/2) / sqrt(1/2 x 1) = 1/sqrt(2). The trapezoid rule integrates these trigonometric
// polynomials over whole periods exactly: round-off, 1e-12.
TEST(CompareHistories, PearsonCorrelationOfKnownPairs) {
  const double w = 2.0 * kPi;
  const UniformSignal measured = Sample([&](double t) { return std::sin(w * t); }, 0.0, 2.0, 1e-3);
  const auto r = [&](const std::function<double(double)>& c) {
    MetricOptions options;
    options.max_lag_s = 0.2;
    return CompareHistories(measured, Sample(c, 0.0, 2.0, 1e-3), options).pearson_correlation;
  };
  EXPECT_NEAR(r([&](double t) { return 3.0 + 2.0 * std::sin(w * t); }), 1.0, 1e-12);
  EXPECT_NEAR(r([&](double t) { return 1.0 - 0.5 * std::sin(w * t); }), -1.0, 1e-12);
  EXPECT_NEAR(r([&](double t) { return std::sin(w * t) + std::cos(w * t); }), 1.0 / std::sqrt(2.0), 1e-12);
}

}  // namespace compare_histories_test
}  // namespace cablefit
