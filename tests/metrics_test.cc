// Validation metrics (reports/metrics.h) one by one, against closed forms and the reference
// table of docs/metrics.md: the lag, Sprague-Geers and Russell, extrema, settling, the RMS,
// peak and steady-state errors, resampling, and the bad inputs of each. Signals are sampled
// from analytic functions on the grid (tests/metrics_signals.h), so the only errors are the
// metrics' own: the trapezoid rule of the psi integrals, the three-point parabolas of the
// lag and the extrema, and the linear interpolation of settling crossings. A further
// reference signal here: the exponential x(t) = 1 - exp(-t/tau), 2% settling at tau ln 50.
// CompareHistories, which combines them, is tested in compare_histories_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "reports/metrics.h"
#include "src/error.h"
#include "tests/metrics_signals.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace metrics_test {

using testing::Bump;
using testing::DecayingSine;
using testing::kInf;
using testing::kPi;
using testing::Sample;
using testing::Transient;

// `statement` throws an InputError whose message contains `fragment`.
#define EXPECT_INPUT_ERROR(statement, fragment)                                                        \
  do {                                                                                                  \
    EXPECT_THROW((void)(statement), InputError);                                                       \
    try {                                                                                               \
      (void)(statement);                                                                                \
    } catch (const InputError& error) {                                                                 \
      EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << "message: " << error.what(); \
    }                                                                                                   \
  } while (0)

// ---------------------------------------------------------------------------------------
// Phase: a pure time shift.

// c(t) = x(t + 0.0337): the model leads by 0.0337 s, 3.37 samples at dt = 0.01. Reference:
// the normalised correlation is exactly 1 at the shift (Cauchy-Schwarz), so what is left is
// the bias of the three-point parabola, x0 (w dt)^2 (x0^2/3 - 1/12) dt for a cosine-like peak
// (x0 = 0.37: 4e-5 dt; measured 4.8e-5 dt); tolerance 1e-3 dt, the issue's. The transient
// starts smoothly on purpose: one switched on with a slope (exp(-t) sin(w t) for t >= t_on)
// gives a correlation peak with a one-sided |tau|^3 term, and the parabola is then off by
// 3e-3 to 7e-3 dt at this dt (measured), an O(dt^2) bias of such data, not of the search.
TEST(CrossCorrelationLag, PureShiftRecoveredToAThousandthOfTheSampleInterval) {
  const double dt = 0.01;
  const UniformSignal measured = Sample(Transient, 0.0, 20.0, dt);
  for (const double shift : {0.0337, -0.0337, 0.1234}) {
    const UniformSignal computed = Sample([shift](double t) { return Transient(t + shift); }, 0.0, 20.0, dt);
    EXPECT_NEAR(CrossCorrelationLag(measured, computed, 0.5), shift, 1e-3 * dt) << "shift " << shift;
    double correlation = 0.0;
    EXPECT_NEAR(CrossCorrelationLag(measured, computed, 0.5, &correlation), shift, 1e-3 * dt);
    // rho(shift) = 1 exactly; the parabola's vertex value through the three grid values misses
    // it by a higher-order term, O((w dt)^4) with (w dt)^4 = 7.5e-6 and a small coefficient
    // (measured 1.5e-7): tolerance 1e-6.
    EXPECT_NEAR(correlation, 1.0, 1e-6) << "shift " << shift;
    EXPECT_LE(correlation, 1.0);
  }
}

// Table row 2, a 1 Hz sine lagging by 0.05 s, searched over +-1.5 s: the normalised
// correlation is exactly 1 at -1.05, -0.05 and 0.95 s (c is a shifted m over each overlap),
// a tie to round-off that must go to the smallest |tau| (without the rule: 0.95 here). The
// peak is on the grid; the parabola's O(dt^2) bias from the overlap's asymmetry is 1.5e-7 s
// at dt = 1e-3 (measured); tolerance 1e-3 dt.
TEST(CrossCorrelationLag, PeriodicTiesGoToTheSmallestLag) {
  const double dt = 1e-3;
  const UniformSignal measured = Sample([](double t) { return std::sin(2 * kPi * t); }, 0.0, 6.0, dt);
  const UniformSignal computed = Sample([](double t) { return std::sin(2 * kPi * (t - 0.05)); }, 0.0, 6.0, dt);
  EXPECT_NEAR(CrossCorrelationLag(measured, computed, 1.5), -0.05, 1e-3 * dt);
}

// The same shift has M = 0: both copies lie inside the window (zero before t = 0.966, below
// 1e-13 at t = 20), so psi_cc = psi_mm up to the trapezoid rule's error on a smooth integrand
// that vanishes with its derivatives at both ends (spectrally small; measured 4e-14).
// Tolerance 1e-12: 25 times that.
TEST(SpragueGeers, PureShiftHasNoMagnitudeError) {
  const double dt = 0.01;
  const UniformSignal measured = Sample(Transient, 0.0, 20.0, dt);
  const UniformSignal computed = Sample([](double t) { return Transient(t + 0.0337); }, 0.0, 20.0, dt);
  const SpragueGeers sg = SpragueGeersMetrics(measured, computed);
  EXPECT_NEAR(sg.magnitude, 0.0, 1e-12);
  EXPECT_GT(sg.phase, 0.01);  // a shift is a phase error
  EXPECT_NEAR(RussellMetrics(measured, computed).magnitude, 0.0, 1e-12);
}

// ---------------------------------------------------------------------------------------
// Sprague-Geers and Russell.

// c = k m: psi_cc = k^2 psi_mm and psi_mc = k psi_mm sample by sample, so M = k - 1, P = 0 and
// r = (k^2 - 1)/k to round-off (1e-12: 1e4 ulp). P from acos(psi_mc/sqrt(psi_mm psi_cc)) would
// be sqrt(2 eps)/pi ~ 1e-8 here; c = -m is the opposite phase, P = 1.
TEST(SpragueGeers, PureScalingIsAMagnitudeErrorOnly) {
  const UniformSignal measured = Sample(DecayingSine, 0.0, 5.0, 1e-3);
  for (const double k : {0.5, 1.2, 3.0, -1.0}) {
    UniformSignal computed = measured;
    for (double& v : computed.value) v *= k;
    const SpragueGeers sg = SpragueGeersMetrics(measured, computed);
    EXPECT_NEAR(sg.magnitude, std::fabs(k) - 1.0, 1e-12) << "k " << k;
    EXPECT_NEAR(sg.phase, k > 0 ? 0.0 : 1.0, 1e-12) << "k " << k;
    EXPECT_NEAR(sg.comprehensive, std::hypot(std::fabs(k) - 1.0, k > 0 ? 0.0 : 1.0), 1e-12) << "k " << k;
    const Russell russell = RussellMetrics(measured, computed);
    const double r = (k * k - 1.0) / std::fabs(k);
    EXPECT_NEAR(russell.magnitude, std::copysign(std::log10(1.0 + std::fabs(r)), r), 1e-12) << "k " << k;
    EXPECT_NEAR(russell.phase, sg.phase, 1e-12) << "k " << k;
  }
}

// The table of docs/metrics.md at its own dt = 1e-5. Its values are accurate to ~1e-6 and
// printed to 6 decimals (rounding: 5e-7); ours differ from them by at most 4.5e-7. Tolerance
// 1e-6.
struct TableRow {
  const char* name;
  std::function<double(double)> measured, computed;
  double t2;
  double m, p, c, rm, rp, rc;
};

TEST(SpragueGeers, ReferenceTableOfTheDocs) {
  const std::vector<TableRow> rows = {
      {"1: 1.2 m(t)", DecayingSine, [](double t) { return 1.2 * DecayingSine(t); }, 5.0,  //
       0.200000, 0.0, 0.200000, 0.135663, 0.0, 0.120228},
      {"2: sin(2 pi (t - 0.05))", [](double t) { return std::sin(2 * kPi * t); },
       [](double t) { return std::sin(2 * kPi * (t - 0.05)); }, 6.0,  //
       0.0, 0.100000, 0.100000, 0.0, 0.100000, 0.088623},
      {"3: 1.1 m(t - 0.1)", DecayingSine, [](double t) { return t >= 0.1 ? 1.1 * DecayingSine(t - 0.1) : 0.0; },
       5.0,  //
       0.099900, 0.164316, 0.192301, 0.075812, 0.164316, 0.160373},
  };
  const double dt = 1e-5, tolerance = 1e-6;
  for (const TableRow& row : rows) {
    const UniformSignal m = Sample(row.measured, 0.0, row.t2, dt);
    const UniformSignal c = Sample(row.computed, 0.0, row.t2, dt);
    const SpragueGeers sg = SpragueGeersMetrics(m, c);
    const Russell russell = RussellMetrics(m, c);
    EXPECT_NEAR(sg.magnitude, row.m, tolerance) << row.name;
    EXPECT_NEAR(sg.phase, row.p, tolerance) << row.name;
    EXPECT_NEAR(sg.comprehensive, row.c, tolerance) << row.name;
    EXPECT_NEAR(russell.magnitude, row.rm, tolerance) << row.name;
    EXPECT_NEAR(russell.phase, row.rp, tolerance) << row.name;
    EXPECT_NEAR(russell.comprehensive, row.rc, tolerance) << row.name;
  }
}

// ---------------------------------------------------------------------------------------
// Extrema.

// The transient shifted by 0.0337 s: every extremum of c comes 0.0337 s before m's, so each
// time error is -0.0337 (the model leads). The parabola through samples at xi - dt, xi,
// xi + dt around a peak (|xi| <= dt/2 from it) puts its vertex off by (x'''/x'')(xi^2 - dt^2/3)/2;
// m and c sample each peak at different xi, so their difference is at most |x'''/x''| dt^2/8,
// with x'''/x'' ~ 3 A'/A for the envelope A = u^2 e^-u: |A'/A| ~ 3 /s at the first extremum
// (u = 0.8), 2 /s late: 1.1e-4 s at most (measured 3.6e-5 s). Tolerance 2e-4 s = dt/50; without
// the refinement the errors would reach dt/2.
TEST(Extrema, TimingErrorsOfAShiftedSignal) {
  const double dt = 0.01;
  for (const double shift : {0.0337, -0.0337}) {
    const UniformSignal measured = Sample(Transient, 0.0, 20.0, dt);
    const UniformSignal computed = Sample([shift](double t) { return Transient(t + shift); }, 0.0, 20.0, dt);
    MetricOptions options;
    options.measured_steady = 0.0;
    options.computed_steady = 0.0;
    options.min_prominence = 0.01;  // 1% of the range: 8 extrema, none near the threshold
    const ComparisonMetrics r = CompareHistories(measured, computed, options);
    EXPECT_NEAR(r.lag_s, shift, 1e-3 * dt);
    ASSERT_EQ(r.extrema.size(), 8u) << "shift " << shift;
    for (size_t k = 0; k < r.extrema.size(); ++k) {
      const ExtremumPair& p = r.extrema[k];
      EXPECT_EQ(p.measured.maximum, p.computed.maximum) << k;
      EXPECT_NEAR(p.time_error_s, -shift, 2e-4) << "shift " << shift << ", pair " << k;
      if (k > 0) {
        EXPECT_NE(p.measured.maximum, r.extrema[k - 1].measured.maximum) << "not alternating at " << k;
      }
      // Extrema of the same curve: equal amplitudes up to the parabola's value error (dt^3).
      EXPECT_NEAR(p.amplitude_error_pct, 0.0, 1e-3) << k;
    }
  }
}

// A 1 Hz sine with a 40 Hz ripple of 2% amplitude: the ripple's slope (5 /s) exceeds the
// sine's over 59% of each period, so without a prominence filter there are hundreds of
// extrema; the ripple's own prominence is at most 0.04, the sine's ~2. With 0.1, exactly the
// sine's 10 extrema in (0, 5.1) remain, alternating, within half a ripple period (0.0125 s)
// of 0.25 + 0.5 k s and within the ripple amplitude of +-1.
TEST(Extrema, ProminenceFilterIgnoresRipple) {
  const auto rippled = [](double t) { return std::sin(2 * kPi * t) + 0.02 * std::sin(2 * kPi * 40.0 * t + 0.4); };
  const UniformSignal signal = Sample(rippled, 0.0, 5.1, 1e-3);
  EXPECT_GT(FindExtrema(signal, 0.0).size(), 200u);
  const std::vector<Extremum> extrema = FindExtrema(signal, 0.1);
  ASSERT_EQ(extrema.size(), 10u);
  for (size_t k = 0; k < extrema.size(); ++k) {
    EXPECT_EQ(extrema[k].maximum, k % 2 == 0) << k;
    EXPECT_NEAR(extrema[k].time_s, 0.25 + 0.5 * static_cast<double>(k), 0.0125) << k;
    EXPECT_NEAR(extrema[k].value, k % 2 == 0 ? 1.0 : -1.0, 0.0201) << k;
  }
}

// Topographic prominence on a hand-made sequence 0 5 1 3 2 4 -1 (t = 0, 1, ..., dt = 1):
// prominences 5 (max 5), 3 (min 1: up to min(5, 4)), 1 (max 3: down to 2, the higher base),
// 1 (min 2), 3 (max 4: down to 1). With 1.5, the extrema 5, 1, 4 remain. (The drop to the
// deeper neighbour would be 2 for the max 3 and keep it.) Times and values: the parabola
// through each sample and its neighbours, e.g. 0 5 1: vertex at 1 + 1/18, value 5 + 1/72.
TEST(Extrema, ProminenceIsTopographic) {
  UniformSignal signal;
  signal.t0 = 0.0;
  signal.dt = 1.0;
  signal.value = {0, 5, 1, 3, 2, 4, -1};
  EXPECT_EQ(FindExtrema(signal, 0.5).size(), 5u);
  const std::vector<Extremum> e = FindExtrema(signal, 1.5);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_TRUE(e[0].maximum);
  EXPECT_NEAR(e[0].time_s, 1.0 + 1.0 / 18.0, 1e-14);
  EXPECT_NEAR(e[0].value, 5.0 + 1.0 / 72.0, 1e-14);
  EXPECT_FALSE(e[1].maximum);
  EXPECT_NEAR(e[1].time_s, 2.0 + 0.5 * (5.0 - 3.0) / (5.0 - 2.0 + 3.0), 1e-14);
  EXPECT_TRUE(e[2].maximum);
  EXPECT_NEAR(e[2].time_s, 5.0 + 0.5 * (2.0 + 1.0) / (2.0 - 8.0 - 1.0), 1e-14);
  // A flat top counts once, at its middle.
  signal.value = {0, 1, 3, 3, 3, 1, 0};
  const std::vector<Extremum> flat = FindExtrema(signal, 0.5);
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_DOUBLE_EQ(flat[0].time_s, 3.0);
  EXPECT_DOUBLE_EQ(flat[0].value, 3.0);
}

// ---------------------------------------------------------------------------------------
// Amplitude: settling, RMS, peak and steady-state errors.

// x = 1 - exp(-t/tau) over 25 tau or more: final value 1 to 2e-10 (the last-10% mean), 2% band
// reached when exp(-t/tau) = 0.02, t = tau ln 50. The crossing is interpolated linearly:
// error <= dt^2/8 |x''/x'| = dt^2/(8 tau) = 2.5e-7 s; tolerance 1e-6 s. The computed signal
// approaches its final value from above (the other band edge) with another tau.
TEST(Settling, ExponentialSettlesAtTauLn50) {
  const double dt = 1e-3, tau_m = 0.5, tau_c = 0.8;
  const UniformSignal measured = Sample([&](double t) { return 1.0 - std::exp(-t / tau_m); }, 0.0, 20.0, dt);
  const UniformSignal computed = Sample([&](double t) { return -1.0 + std::exp(-t / tau_c); }, 0.0, 20.0, dt);
  const ComparisonMetrics r = CompareHistories(measured, computed);
  EXPECT_NEAR(r.measured_settling_time_s, tau_m * std::log(50.0), 1e-6);
  EXPECT_NEAR(r.computed_settling_time_s, tau_c * std::log(50.0), 1e-6);
  // 5% band: exp(-t/tau) = 0.05.
  MetricOptions five_percent;
  five_percent.settling_band = 0.05;
  EXPECT_NEAR(CompareHistories(measured, computed, five_percent).measured_settling_time_s, tau_m * std::log(20.0),
              1e-6);
}

// A ramp never settles (its last-10% mean is inside the ramp, the last sample outside the
// band): NaN. A constant model (with a given steady value, so that it has a dynamic part) is
// inside its zero band throughout: settled at t1, 0. (Changed with the band's definition: the
// old band, 2% of the net change, was zero here and gave NaN.)
TEST(Settling, NeverSettledIsNaN) {
  const double dt = 1e-2;
  const UniformSignal measured = Sample([](double t) { return 1.0 - std::exp(-t); }, 0.0, 10.0, dt);
  const UniformSignal ramp = Sample([](double t) { return 0.1 * t; }, 0.0, 10.0, dt);
  EXPECT_TRUE(std::isnan(CompareHistories(measured, ramp).computed_settling_time_s));
  EXPECT_FALSE(std::isnan(CompareHistories(measured, ramp).measured_settling_time_s));
  UniformSignal constant = measured;
  for (double& v : constant.value) v = 0.7;
  MetricOptions options;
  options.computed_steady = 0.0;
  EXPECT_EQ(CompareHistories(measured, constant, options).computed_settling_time_s, 0.0);
}

// A tension pulse that returns to its start level, x = 500 + 200 Bump(t, 2, 0.2) N on
// [0.5, 6] s: the net change is 0 (the old band, 2% of it, was ~0 and settled nowhere
// sensible); the band is 2% of the 200 N excursion (the peak is on the grid; the final value
// 500 to round-off, the pulse being e^-400 there), left when Bump = 0.02: t = 2 + 0.2
// sqrt(ln 50), 1.5 + 0.2 sqrt(ln 50) from t1 = 0.5. With noise_sigma = 5 N the band widens to
// 2 sigma = 10 N = 5% of the excursion: Bump = 0.05, sqrt(ln 20). (0.5 N: 1 N is below the 4 N
// band, which stays.) The linear interpolation of the crossing is off by at most dt^2/8
// |x''/x'| = dt^2 (4 z^2 - 2)/(16 z 0.2) with z = sqrt(ln 50): 2.2e-6 s at dt = 1e-3;
// tolerance 5e-6 s. The model, the same pulse 0.1 s later, settles 0.1 s later.
TEST(Settling, PulseReturningToItsStartSettlesAtTheAnalyticTime) {
  const double dt = 1e-3;
  const auto pulse = [](double delay) {
    return [delay](double t) { return 500.0 + 200.0 * Bump(t, 2.0 + delay, 0.2); };
  };
  const UniformSignal measured = Sample(pulse(0.0), 0.5, 6.0, dt);
  const UniformSignal computed = Sample(pulse(0.1), 0.5, 6.0, dt);
  const ComparisonMetrics r = CompareHistories(measured, computed);
  EXPECT_NEAR(r.measured_settling_time_s, 1.5 + 0.2 * std::sqrt(std::log(50.0)), 5e-6);
  EXPECT_NEAR(r.computed_settling_time_s, 1.6 + 0.2 * std::sqrt(std::log(50.0)), 5e-6);
  MetricOptions noisy;
  noisy.noise_sigma = 5.0;
  const ComparisonMetrics n = CompareHistories(measured, computed, noisy);
  EXPECT_NEAR(n.measured_settling_time_s, 1.5 + 0.2 * std::sqrt(std::log(20.0)), 5e-6);
  EXPECT_NEAR(n.computed_settling_time_s, 1.6 + 0.2 * std::sqrt(std::log(20.0)), 5e-6);
  noisy.noise_sigma = 0.5;
  EXPECT_NEAR(CompareHistories(measured, computed, noisy).measured_settling_time_s,
              1.5 + 0.2 * std::sqrt(std::log(50.0)), 5e-6);
}

// The data's signal-to-noise ratio and its noise-set settling band, for the pulse above
// with its steady value given (500 N: the dynamic part is the 200 N pulse). Reference: the
// Gaussian's energy integral, int (200 Bump)^2 dt = 200^2 w sqrt(pi/2) (the window holds
// +-7.5 widths: the tails are e^-56), so the dynamic part's RMS over the 5.5 s window is
// sqrt(200^2 0.2 sqrt(pi/2) / 5.5); the trapezoid rule is exact to round-off for this
// smooth, decaying integrand, hence 1e-9 relative. The band is noise-set where 2 sigma
// exceeds 2% of the 200 N excursion, 4 N: at sigma = 5 N, not at 0.5 N. Without a sigma
// the ratio is NaN (nothing to compare with) and the band is the 2% one.
TEST(Settling, SignalToNoiseAndTheNoiseSetBand) {
  const double dt = 1e-3;
  const UniformSignal measured = Sample([](double t) { return 500.0 + 200.0 * Bump(t, 2.0, 0.2); }, 0.5, 6.0, dt);
  const UniformSignal computed = Sample([](double t) { return 500.0 + 190.0 * Bump(t, 2.05, 0.2); }, 0.5, 6.0, dt);
  const double rms = std::sqrt(200.0 * 200.0 * 0.2 * std::sqrt(kPi / 2.0) / 5.5);
  MetricOptions options;
  options.measured_steady = options.computed_steady = 500.0;
  const ComparisonMetrics plain = CompareHistories(measured, computed, options);
  EXPECT_TRUE(std::isnan(plain.signal_to_noise));
  EXPECT_FALSE(plain.measured_settling_noise_limited);
  options.noise_sigma = 5.0;
  const ComparisonMetrics noisy = CompareHistories(measured, computed, options);
  EXPECT_NEAR(noisy.signal_to_noise, rms / 5.0, 1e-9 * rms / 5.0);
  EXPECT_TRUE(noisy.measured_settling_noise_limited);
  options.noise_sigma = 0.5;
  const ComparisonMetrics quiet = CompareHistories(measured, computed, options);
  EXPECT_NEAR(quiet.signal_to_noise, rms / 0.5, 1e-9 * rms / 0.5);
  EXPECT_FALSE(quiet.measured_settling_noise_limited);
}

// m = sin(2 pi t) + 0.2, c = m + A sin(10 pi t) + B on [0, 4] at dt = 0.01. The trapezoid rule
// is exact (to round-off) for these trigonometric polynomials over whole periods sampled
// above their Nyquist rate, so RMS = sqrt(B^2 + A^2/2) to 1e-12. Grid max/min of m: 1.2 and
// -0.8 (t = 0.25, 0.75 on the grid), range 2. Peak, on the dynamic parts with the steady
// values given as the static ones (m_s = 0, c_s = B): m - m_s peaks at 1.2 (t = 0.25), c - c_s
// at 1.2 + A there too (both sines peak there, and sin x + A sin 5x <= 1 + A): peak error A.
// (Updated: the old raw definition gave A + B, the offset counted twice with the steady-state
// error.) Last 10%: two whole periods of the 5 Hz sine plus one sample at a zero of it:
// steady-state error = B. Mirrored (-m, -c): the larger excursion is negative, so the peak
// error is the minima's, -A.
TEST(AmplitudeErrors, RmsPeakAndSteadyStateOfConstructedSignals) {
  const double a = 0.05, b = 0.03, dt = 0.01;
  const auto m_of = [](double t) { return std::sin(2 * kPi * t) + 0.2; };
  for (const double sign : {1.0, -1.0}) {
    const UniformSignal measured = Sample([&](double t) { return sign * m_of(t); }, 0.0, 4.0, dt);
    const UniformSignal computed =
        Sample([&](double t) { return sign * (m_of(t) + a * std::sin(10 * kPi * t) + b); }, 0.0, 4.0, dt);
    MetricOptions options;
    options.measured_steady = 0.0;
    options.computed_steady = sign * b;
    const ComparisonMetrics r = CompareHistories(measured, computed, options);
    const double rms = std::sqrt(b * b + a * a / 2);
    EXPECT_NEAR(r.rms_error, rms, 1e-12) << sign;
    EXPECT_NEAR(r.normalised_rms_error, rms / 2.0, 1e-12) << sign;
    EXPECT_NEAR(r.peak_error, sign * a, 1e-12) << sign;
    EXPECT_NEAR(r.steady_state_error, sign * b, 1e-12) << sign;
  }
}

// The peak error takes c's excursion of the same sign as m's largest one. m = sin(2 pi t) - 0.2
// (dynamic part, steady 0 given): largest excursion -1.2 at t = 0.75. c = m + 0.5 max(0, sin)^2
// - 0.05 max(0, -sin)^2: +1.3 at 0.25 (its largest), -1.25 at 0.75. Same sign: -1.25 - (-1.2) =
// -0.05 (c's largest excursion, 1.3, would give 2.5). All on the grid (dt = 0.01): to 1e-12.
TEST(AmplitudeErrors, PeakErrorComparesExcursionsOfTheSameSign) {
  const auto m_of = [](double t) { return std::sin(2 * kPi * t) - 0.2; };
  const auto c_of = [&](double t) {
    const double x = std::sin(2 * kPi * t);
    return m_of(t) + 0.5 * std::pow(std::max(0.0, x), 2) - 0.05 * std::pow(std::max(0.0, -x), 2);
  };
  const UniformSignal measured = Sample(m_of, 0.0, 4.0, 0.01);
  const UniformSignal computed = Sample(c_of, 0.0, 4.0, 0.01);
  MetricOptions options;
  options.measured_steady = 0.0;
  options.computed_steady = 0.0;
  EXPECT_NEAR(CompareHistories(measured, computed, options).peak_error, -0.05, 1e-12);
}

// ---------------------------------------------------------------------------------------
// Resampling.

// Linear interpolation reproduces piecewise-linear data exactly: (0, 0) (1, 2) (3, 0) gives
// 2t on [0, 1] and 3 - t on [1, 3]. The end point 2.2 of [0.2, 2.2] at dt = 0.5 is on the grid
// (to round-off) and included; [0.2, 2.4] ends at 2.2.
TEST(ResampleLinear, ReproducesPiecewiseLinearData) {
  const std::vector<double> time_s = {0.0, 1.0, 3.0}, value = {0.0, 2.0, 0.0};
  const UniformSignal s = ResampleLinear(time_s, value, 0.2, 2.2, 0.5);
  ASSERT_EQ(s.value.size(), 5u);
  EXPECT_DOUBLE_EQ(s.t0, 0.2);
  EXPECT_DOUBLE_EQ(s.dt, 0.5);
  const std::vector<double> expected = {0.4, 1.4, 1.8, 1.3, 0.8};
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(s.value[i], expected[i], 1e-12) << i;
  EXPECT_EQ(ResampleLinear(time_s, value, 0.2, 2.4, 0.5).value.size(), 5u);
  // The whole span, both ends included.
  const UniformSignal whole = ResampleLinear(time_s, value, 0.0, 3.0, 0.1);
  ASSERT_EQ(whole.value.size(), 31u);
  EXPECT_NEAR(whole.value.back(), 0.0, 1e-12);
  EXPECT_NEAR(whole.value[10], 2.0, 1e-12);
}

// ---------------------------------------------------------------------------------------
// Bad inputs: an InputError naming the problem, never a crash or a NaN.

TEST(BadInput, SignalsAndGrids) {
  const UniformSignal good = Sample(DecayingSine, 0.0, 1.0, 0.01);
  UniformSignal empty = good;
  empty.value.clear();
  UniformSignal shorter = good;
  shorter.value.pop_back();
  UniformSignal other_dt = good;
  other_dt.dt = 0.02;
  UniformSignal other_t0 = good;
  other_t0.t0 = 0.005;
  UniformSignal zero_dt = good;
  zero_dt.dt = 0.0;
  UniformSignal negative_dt = good;
  negative_dt.dt = -0.01;
  UniformSignal nan_value = good;
  nan_value.value[7] = std::nan("");
  UniformSignal inf_value = good;
  inf_value.value[3] = -kInf;
  UniformSignal zero = good;
  for (double& v : zero.value) v = 0.0;
  UniformSignal single = good;
  single.value.resize(1);

  EXPECT_INPUT_ERROR(SpragueGeersMetrics(empty, good), "empty");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(good, empty), "empty");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(good, shorter), "different lengths");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(good, other_dt), "different sample intervals");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(good, other_t0), "start at different times");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(zero_dt, zero_dt), "dt = 0");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(negative_dt, negative_dt), "dt = -0.01");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(good, nan_value), "value[7]");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(inf_value, good), "not finite");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(zero, good), "measured signal is identically zero");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(good, zero), "computed signal is identically zero");
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(single, single), "single sample");
  EXPECT_INPUT_ERROR(RussellMetrics(good, other_t0), "start at different times");
  EXPECT_INPUT_ERROR(RussellMetrics(zero, good), "identically zero");

  EXPECT_INPUT_ERROR(CrossCorrelationLag(good, good, -0.1), "max_lag_s = -0.1");
  EXPECT_INPUT_ERROR(CrossCorrelationLag(good, good, 1.0), "shorter than the window");
  EXPECT_INPUT_ERROR(CrossCorrelationLag(good, good, std::nan("")), "max_lag_s");
  EXPECT_INPUT_ERROR(CrossCorrelationLag(good, zero, 0.2), "computed signal is identically zero");
  EXPECT_INPUT_ERROR(CrossCorrelationLag(good, shorter, 0.2), "different lengths");

  UniformSignal huge = good;
  for (double& v : huge.value) v *= 1e200;
  EXPECT_INPUT_ERROR(SpragueGeersMetrics(huge, huge), "overflow");
  EXPECT_INPUT_ERROR(CrossCorrelationLag(huge, good, 0.2), "overflows");
  UniformSignal tiny = good;
  for (double& v : tiny.value) v *= 1e-200;
  EXPECT_INPUT_ERROR(RussellMetrics(good, tiny), "underflow");
  EXPECT_INPUT_ERROR(CrossCorrelationLag(good, tiny, 0.2), "underflows");

  EXPECT_INPUT_ERROR(FindExtrema(good, -1.0), "min_prominence");
  EXPECT_INPUT_ERROR(FindExtrema(good, kInf), "min_prominence");
  EXPECT_INPUT_ERROR(FindExtrema(nan_value, 0.1), "not finite");
  EXPECT_INPUT_ERROR(FindExtrema(zero_dt, 0.1), "dt");
}

TEST(BadInput, CompareHistoriesOptionsAndDegenerateSignals) {
  const UniformSignal good = Sample(DecayingSine, 0.0, 2.0, 0.01);
  const auto with = [](auto set) {
    MetricOptions o;
    set(o);
    return o;
  };
  EXPECT_INPUT_ERROR(CompareHistories(good, good, with([](MetricOptions& o) { o.settling_band = 0.0; })),
                     "settling_band");
  EXPECT_INPUT_ERROR(CompareHistories(good, good, with([](MetricOptions& o) { o.settling_band = 1.5; })),
                     "settling_band");
  EXPECT_INPUT_ERROR(CompareHistories(good, good, with([](MetricOptions& o) { o.amplitude_reference = -2.0; })),
                     "amplitude_reference = -2");
  EXPECT_INPUT_ERROR(CompareHistories(good, good, with([](MetricOptions& o) { o.max_lag_s = kInf; })),
                     "max_lag_s");
  EXPECT_INPUT_ERROR(CompareHistories(good, good, with([](MetricOptions& o) { o.max_lag_s = 5.0; })),
                     "shorter than the window");
  EXPECT_INPUT_ERROR(CompareHistories(good, good, with([](MetricOptions& o) { o.min_prominence = -0.1; })),
                     "min_prominence");
  EXPECT_INPUT_ERROR(CompareHistories(good, good, with([](MetricOptions& o) { o.measured_steady = kInf; })),
                     "measured_steady");
  EXPECT_INPUT_ERROR(CompareHistories(good, good, with([](MetricOptions& o) { o.noise_sigma = -0.1; })),
                     "noise_sigma = -0.1");
  EXPECT_INPUT_ERROR(CompareHistories(good, good, with([](MetricOptions& o) { o.noise_sigma = kInf; })),
                     "noise_sigma");
  EXPECT_INPUT_ERROR(CompareHistories(good, good, with([](MetricOptions& o) { o.max_pair_gap_s = 0.0; })),
                     "max_pair_gap_s = 0");
  UniformSignal constant = good;
  for (double& v : constant.value) v = 3.0;
  EXPECT_INPUT_ERROR(CompareHistories(constant, good), "measured signal is constant");
  EXPECT_INPUT_ERROR(CompareHistories(good, constant), "no dynamic part");
  UniformSignal nan_value = good;
  nan_value.value.back() = std::nan("");
  EXPECT_INPUT_ERROR(CompareHistories(good, nan_value), "not finite");
}

TEST(BadInput, ResampleLinear) {
  const std::vector<double> t = {0.0, 1.0, 2.0}, v = {0.0, 1.0, 0.0};
  EXPECT_INPUT_ERROR(ResampleLinear(t, v, -0.5, 1.0, 0.1), "outside the samples' span");
  EXPECT_INPUT_ERROR(ResampleLinear(t, v, 0.0, 2.5, 0.1), "outside the samples' span");
  EXPECT_INPUT_ERROR(ResampleLinear(t, v, 1.5, 1.0, 0.1), "not an interval");
  EXPECT_INPUT_ERROR(ResampleLinear(t, v, 0.0, 1.0, 0.0), "dt = 0");
  EXPECT_INPUT_ERROR(ResampleLinear(t, v, 0.0, 1.0, -0.1), "dt = -0.1");
  EXPECT_INPUT_ERROR(ResampleLinear({0.0, 1.0, 1.0}, v, 0.0, 1.0, 0.1), "increase strictly");
  EXPECT_INPUT_ERROR(ResampleLinear({0.0, 2.0, 1.0}, v, 0.0, 1.0, 0.1), "increase strictly");
  EXPECT_INPUT_ERROR(ResampleLinear({0.0, 1.0}, v, 0.0, 1.0, 0.1), "2 times but 3 values");
  EXPECT_INPUT_ERROR(ResampleLinear({0.0}, {1.0}, 0.0, 0.0, 0.1), "at least 2");
  EXPECT_INPUT_ERROR(ResampleLinear(t, {0.0, std::nan(""), 0.0}, 0.0, 1.0, 0.1), "not finite");
  EXPECT_INPUT_ERROR(ResampleLinear(t, v, 0.0, 2.0, 1e-12), "would need");
}

}  // namespace metrics_test
}  // namespace cablefit
