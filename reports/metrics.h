// Validation metrics between a measured history m(t) and a computed one c(t)
// (docs/metrics.md, from ../shared/docs/metrics.md), on one uniform grid over a common
// window [t1, t2]:
//   phase:      tau* = argmax_tau integral c(t) m(t + tau) dt of the dynamic parts,
//               refined by a parabola through the peak; tau* > 0: the model LEADS
//               (c(t) = m(t + tau*), the paper's "MWR leading"); extremum time errors
//               t_c,k - t_m,k of extrema paired in order.
//   amplitude:  per extremum pair ((c_k - c_s) - (m_k - m_s)) / T_s x 100 %, also with c
//               shifted by -tau*; peak, steady-state (mean of the last 10%), RMS and
//               normalised RMS errors; 2% settling times;
//   shape:      Pearson's r = psi(m - <m>, c - <c>) / sqrt(psi(m - <m>) psi(c - <c>)) at zero lag;
//   Sprague & Geers (2004): M = sqrt(psi_cc/psi_mm) - 1, P = acos(psi_mc/sqrt(psi_mm psi_cc))/pi,
//               C = sqrt(M^2 + P^2);
//   periodic (MetricOptions::period_s = P): |tau*| <= P/2, and per cycle the largest
//               (smallest) value of each signal within a period centred on the data's k-th
//               maximum (minimum): errors c - m in value, % of the reference and time;
//   Russell (1997): r = (psi_cc - psi_mm)/sqrt(psi_cc psi_mm), RM = sign(r) log10(1 + |r|),
//               RP = P, RC = sqrt(pi/4 (RM^2 + RP^2)),
// with psi_xy = 1/(t2 - t1) integral x y dt (trapezoid rule). Sources: Sprague & Geers,
// Int. J. Numer. Meth. Eng. 60 (2004) 2467-2499; Schwer, Eng. with Computers 23 (2007)
// 295-309; Russell, Proc. 68th Shock and Vibration Symposium (1997).
// Pure functions on double vectors; no simulator, no I/O.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "reports/extrema.h"
#include "reports/uniform_signal.h"

namespace cablefit {

// Linear interpolation of scattered (strictly increasing) samples onto [t1, t2] at step
// dt (t2 included when it falls on the grid to 1e-9 dt). Throws InputError if the
// window is not inside the samples' span or dt <= 0.
UniformSignal ResampleLinear(const std::vector<double>& time_s, const std::vector<double>& value, double t1,
                             double t2, double dt);

struct SpragueGeers {
  double magnitude = 0.0;      // M
  double phase = 0.0;          // P
  double comprehensive = 0.0;  // C
};

struct Russell {
  double magnitude = 0.0;      // RM
  double phase = 0.0;          // RP
  double comprehensive = 0.0;  // RC
};

// Both on the same grid (same t0, dt and length: InputError otherwise, or if either
// signal is identically zero: P is then 0/0).
SpragueGeers SpragueGeersMetrics(const UniformSignal& measured, const UniformSignal& computed);
Russell RussellMetrics(const UniformSignal& measured, const UniformSignal& computed);

// The lag tau* (s) maximising the cross-correlation of the two signals as given (pass
// dynamic parts), normalised by their energies over the overlap (metrics.cc says why),
// searched over |tau| <= max_lag_s on the grid and refined by a parabola through the peak
// and its neighbours. Positive: the computed signal leads. peak_correlation, if given,
// receives the normalised correlation at tau* (the parabola's vertex value, at most 1).
// Known limit of the refinement: its bias is below 1e-4 dt on smooth signals (the 1e-3 dt
// guarantee), but a signal with a kink (a ramp or step start, switched on with a slope)
// puts a one-sided |tau|^3 term into the peak and biases the parabola by a few 1e-3 dt
// (measured 3e-3 to 7e-3 dt): there the 1e-3 dt guarantee does not hold.
double CrossCorrelationLag(const UniformSignal& measured, const UniformSignal& computed, double max_lag_s,
                           double* peak_correlation = nullptr);

struct ExtremumPair {
  Extremum measured, computed;
  double time_error_s = 0.0;          // t_c - t_m (positive: the model lags this extremum)
  double amplitude_error_pct = 0.0;   // ((c_k - c_s) - (m_k - m_s)) / reference x 100
  // The same with the phase error removed: ((c(t_m - tau*) - c_s) - (m_k - m_s)) / reference
  // x 100, the computed signal (linearly interpolated) read at the data extremum's time moved
  // by the lag (c(t) = m(t + tau*) for a pure shift, so c(t_m - tau*) = m_k and this is zero
  // for a shifted copy); NaN when t_m - tau* is outside the window.
  double amplitude_error_phase_removed_pct = 0.0;
};

struct MetricOptions {
  // Steady values subtracted before the phase, amplitude and S&G/Russell metrics (the
  // static values before the transient); not given (NaN): the mean of the last 10% of
  // each signal's window.
  double measured_steady = std::numeric_limits<double>::quiet_NaN();
  double computed_steady = std::numeric_limits<double>::quiet_NaN();
  // The amplitude reference T_s (e.g. the steady tension); not given: |measured_steady|,
  // or the measured range where that is zero (below 1e-9 of the range).
  double amplitude_reference = std::numeric_limits<double>::quiet_NaN();
  double max_lag_s = std::numeric_limits<double>::quiet_NaN();  // not given: 1/4 of the window
  // Extrema smaller than this (in signal units) are noise; not given: the larger of 5% of
  // the measured dynamic range and 3 sqrt(2) noise_sigma (a prominence is a difference of
  // two noisy samples).
  double min_prominence = std::numeric_limits<double>::quiet_NaN();
  // The measurement's noise standard deviation, if known (signal units): raises the
  // default prominence threshold above the noise.
  double noise_sigma = std::numeric_limits<double>::quiet_NaN();
  // Extrema pair only if |t_c + tau* - t_m| is below this (t_c - t_m = -tau* for a pure
  // shift); not given: a quarter of the median spacing of consecutive extrema of the signal
  // with fewer of them (noise adds extrema; 10% of the window with fewer than two).
  // Unpaired extrema are listed, not forced into pairs.
  double max_pair_gap_s = std::numeric_limits<double>::quiet_NaN();
  // The settling band: +-settling_band x the signal's largest excursion from its final
  // value (mean of the last 10%), widened to 2 noise_sigma when that is larger.
  double settling_band = 0.02;
  // The period of a periodic response (a harmonic top's), if it is one. A periodic signal
  // matches itself a period later, and a measured record's cycles differ a little, so the
  // correlation of a shifted copy can peak a whole period from the shift: the lag is
  // searched within half a period (and within max_lag_s), where it is defined. Given: the
  // per-cycle errors (ComparisonMetrics::cycles) are computed.
  double period_s = std::numeric_limits<double>::quiet_NaN();
};

// A periodic response's extreme value in one cycle (MetricOptions::period_s): the cycle is
// the period [t_start, t_end] centred on the data's k-th maximum (or minimum: those cycles
// are centred on the data's minima, since a sinusoid's minimum lies on the edge of a
// maximum's period, where the two signals' could fall at opposite ends). In it, each
// signal's largest (smallest) sample, refined by a parabola through it and its neighbours.
struct CycleErrors {
  bool maximum = true;  // else the cycle of a minimum
  double t_start = 0.0, t_end = 0.0;
  double measured_time_s = 0.0, measured = 0.0;
  double computed_time_s = 0.0, computed = 0.0;
  double error = 0.0;         // computed - measured (signal units)
  double error_pct = 0.0;     // error / amplitude_reference x 100
  double time_error_s = 0.0;  // t_c - t_m (positive: the model lags)
  double rms_error = 0.0;     // of c - m over [t_start, t_end] (trapezoid mean)
};

inline constexpr double kLowSignalToNoise = 3.0;

struct ComparisonMetrics {
  double t1 = 0.0, t2 = 0.0, dt = 0.0;  // the common window and grid
  double measured_steady = 0.0, computed_steady = 0.0, amplitude_reference = 0.0;
  double lag_s = 0.0;  // tau*, positive: the model leads
  // The normalised cross-correlation at tau* (1 for a pure shift): a low value says the
  // lag is ill-defined (noise, unlike shapes).
  double lag_correlation = 0.0;
  std::vector<ExtremumPair> extrema;  // k-th max with k-th max, k-th min with k-th min; by t_m
  std::vector<Extremum> unpaired_measured, unpaired_computed;  // beyond max_pair_gap_s
  // Pearson's correlation coefficient of the raw signals at zero lag, each about its own
  // mean (trapezoid weights): the shape's agreement, whatever the offset and the scale.
  double pearson_correlation = 0.0;
  double rms_error = 0.0;             // of c - m on the grid (raw signals)
  double normalised_rms_error = 0.0;  // rms / (max m - min m)
  // c - m at the largest excursion of the dynamic part: with k = argmax |m - m_s| and j =
  // argmax |c - c_s| taken with the same sign, (c_j - c_s) - (m_k - m_s).
  double peak_error = 0.0;
  double steady_state_error = 0.0;    // mean of c - m over the last 10% of the window
  // 2% settling times, measured from t1 (the window's start): the last time the signal is
  // outside the settling band. NaN if it is outside at t2.
  double measured_settling_time_s = 0.0, computed_settling_time_s = 0.0;
  // The data's settling band was set by its noise (2 noise_sigma above the 2% band): its
  // settling time is then when the noise last crossed it, a statement about the noise.
  bool measured_settling_noise_limited = false;
  // RMS of the data's dynamic part over the noise sigma (NaN without a sigma): below
  // kLowSignalToNoise the signal is near its noise, and its lag, correlations and
  // settling time say little about the model.
  double signal_to_noise = std::numeric_limits<double>::quiet_NaN();
  SpragueGeers sprague_geers;      // of the dynamic parts
  Russell russell;                 // of the dynamic parts
  SpragueGeers sprague_geers_raw;  // of the raw signals, labelled as such in reports
  Russell russell_raw;
  // With MetricOptions::period_s: the cycles of the maxima and of the minima that lie
  // whole inside the window, by t_start.
  std::vector<CycleErrors> cycles;
};

// Everything above for two signals on the same grid.
ComparisonMetrics CompareHistories(const UniformSignal& measured, const UniformSignal& computed,
                                   const MetricOptions& options = {});

}  // namespace cablefit
