// Validation metrics between a measured history m(t) and a computed one c(t) on one uniform
// grid over [t1, t2] (definitions: docs/metrics.md; detail: metrics.h):
//   psi_xy = 1/(t2 - t1) integral x y dt                        (trapezoid rule)
//   Sprague-Geers  M = sqrt(psi_cc/psi_mm) - 1,  P = acos(psi_mc/sqrt(psi_mm psi_cc))/pi,  C = sqrt(M^2 + P^2)
//   Russell        r = (psi_cc - psi_mm)/sqrt(psi_cc psi_mm),  RM = sign(r) log10(1 + |r|),  RP = P,
//                  RC = sqrt(pi/4 (RM^2 + RP^2))
//   lag            tau* = argmax_tau rho(tau),  rho = integral c(t) m(t + tau) dt / sqrt(E_c E_m) over the
//                  overlap (E: the two signals' energies over that overlap), parabola through the peak
//   amplitude      ((c_k - c_s) - (m_k - m_s)) / T_s x 100 per pair of extrema (k-th max with k-th max, ...,
//                  paired only within max_pair_gap_s of t_m once tau* is removed); phase removed: c read
//                  at t_m - tau* instead of c_k
//   peak           (c_j - c_s) - (m_k - m_s), k = argmax |m - m_s|, j = argmax |c - c_s| of the same sign
//   settling       last time |x - x_final| > max(band max|x - x_final|, 2 noise_sigma), from t1
// The extrema themselves and their prominence: reports/extrema.h.
#include "reports/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "src/error.h"

namespace cablefit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Two grids are the same when t0 and dt agree to this fraction of dt (round-off of t1 + i dt).
constexpr double kGridTolerance = 1e-9;
// A resampled grid this long is a unit mistake (dt in ms?), not a request: 800 MB of doubles.
constexpr double kMaxSamples = 1e8;
// Correlation peaks closer than this (rho is in [-1, 1]) are ties, e.g. the periods of a periodic
// signal; a tie goes to the smallest |tau|.
constexpr double kLagTieTolerance = 1e-9;

std::string Num(double x) { return FormatNumber(x, 10); }

// Both signals valid, on one grid, with at least two samples (a window of positive length).
void CheckPair(const UniformSignal& measured, const UniformSignal& computed, const std::string& where) {
  CheckUniformSignal(measured, where + ": measured");
  CheckUniformSignal(computed, where + ": computed");
  if (measured.value.size() != computed.value.size())
    throw InputError(where + ": measured and computed signals have different lengths (" +
                     std::to_string(measured.value.size()) + " vs " + std::to_string(computed.value.size()) +
                     " samples): resample them on one grid");
  if (std::fabs(measured.dt - computed.dt) > kGridTolerance * measured.dt)
    throw InputError(where + ": measured and computed signals have different sample intervals (dt " +
                     Num(measured.dt) + " vs " + Num(computed.dt) + " s)");
  if (std::fabs(measured.t0 - computed.t0) > kGridTolerance * measured.dt)
    throw InputError(where + ": measured and computed signals start at different times (t0 " + Num(measured.t0) +
                     " vs " + Num(computed.t0) + " s)");
  if (measured.value.size() < 2)
    throw InputError(where + ": the window has a single sample; the metrics need t2 > t1");
}

bool IdenticallyZero(const std::vector<double>& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return v == 0.0; });
}

// Trapezoid sum of x_i y_i over `count` samples with unit spacing: the integral / dt.
double TrapezoidDot(const double* x, const double* y, size_t count) {
  if (count < 2) return 0.0;
  double sum = 0.5 * (x[0] * y[0] + x[count - 1] * y[count - 1]);
  for (size_t i = 1; i + 1 < count; ++i) sum += x[i] * y[i];
  return sum;
}

// psi of two equal-length sample vectors: the trapezoid mean over the window.
double Psi(const std::vector<double>& x, const std::vector<double>& y) {
  return TrapezoidDot(x.data(), y.data(), x.size()) / static_cast<double>(x.size() - 1);
}

// Mean of the samples in the last 10% of the window, [t2 - 0.1 (t2 - t1), t2]. Written as
// x_first + mean(x - x_first) so that a constant signal gives exactly its value (its dynamic
// part is then exactly zero, not round-off).
double TailMean(const std::vector<double>& x) {
  const size_t n = x.size();
  const size_t first = static_cast<size_t>(std::ceil(0.9 * static_cast<double>(n - 1) - 1e-9));
  double sum = 0.0;
  for (size_t i = first; i < n; ++i) sum += x[i] - x[first];
  return x[first] + sum / static_cast<double>(n - first);
}

double Range(const std::vector<double>& x) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  return *hi - *lo;
}

UniformSignal Minus(const UniformSignal& s, double offset) {
  UniformSignal d = s;
  for (double& v : d.value) v -= offset;
  return d;
}

struct PsiValues {
  double mm = 0.0, cc = 0.0, mc = 0.0;
  double phase = 0.0;  // P = acos(psi_mc / sqrt(psi_mm psi_cc)) / pi
};

PsiValues ComputePsi(const UniformSignal& measured, const UniformSignal& computed, const std::string& where) {
  CheckPair(measured, computed, where);
  if (IdenticallyZero(measured.value)) throw InputError(where + ": the measured signal is identically zero");
  if (IdenticallyZero(computed.value))
    throw InputError(where + ": the computed signal is identically zero (its phase error is undefined)");
  const std::vector<double>& m = measured.value;
  const std::vector<double>& c = computed.value;
  PsiValues p;
  p.mm = Psi(m, m);
  p.cc = Psi(c, c);
  p.mc = Psi(m, c);
  if (!std::isfinite(p.mm) || !std::isfinite(p.cc) || !std::isfinite(p.mc))
    throw InputError(where + ": psi integrals overflow (values too large: rescale the signals)");
  if (!(p.mm > 0) || !(p.cc > 0))
    throw InputError(where + ": psi integrals underflow (values too small: rescale the signals)");
  // The angle between m and c from |u - v| and |u + v| of the unit vectors u = m/|m|, v = c/|c|:
  // theta = 2 atan2(|u - v|, |u + v|), accurate near 0 where acos(1 - eps) ~ sqrt(2 eps) would put
  // 1e-8 of round-off into P for an exact scaling c = k m.
  const double um = 1.0 / std::sqrt(p.mm), uc = 1.0 / std::sqrt(p.cc);
  std::vector<double> difference(m.size()), sum(m.size());
  for (size_t i = 0; i < m.size(); ++i) {
    difference[i] = um * m[i] - uc * c[i];
    sum[i] = um * m[i] + uc * c[i];
  }
  const double theta = 2.0 * std::atan2(std::sqrt(Psi(difference, difference)), std::sqrt(Psi(sum, sum)));
  p.phase = theta / std::numbers::pi;
  return p;
}

SpragueGeers SpragueGeersFrom(const PsiValues& p) {
  SpragueGeers s;
  s.magnitude = std::sqrt(p.cc / p.mm) - 1.0;
  s.phase = p.phase;
  s.comprehensive = std::hypot(s.magnitude, s.phase);
  return s;
}

Russell RussellFrom(const PsiValues& p) {
  Russell r;
  const double relative = (p.cc - p.mm) / std::sqrt(p.cc * p.mm);
  r.magnitude = std::copysign(std::log1p(std::fabs(relative)) / std::numbers::ln10, relative);
  r.phase = p.phase;
  r.comprehensive = std::sqrt(std::numbers::pi / 4.0 * (r.magnitude * r.magnitude + r.phase * r.phase));
  return r;
}

std::vector<Extremum> OfKind(const std::vector<Extremum>& extrema, bool maximum) {
  std::vector<Extremum> out;
  for (const Extremum& e : extrema)
    if (e.maximum == maximum) out.push_back(e);
  return out;
}

// Settling time from t1: the time the signal last enters the band |x - final| <= band for
// good, interpolated linearly between the last sample outside and the next one. The band is
// band_fraction of the largest excursion from the final value (a pulse that returns to its
// start level has a band of 2% of the pulse, not of its zero net change), at least
// noise_floor. A constant signal is inside its (zero) band throughout: settled at t1.
// The largest |x - final value| (the mean of the last 10%).
double LargestExcursion(const std::vector<double>& x) {
  const double final_value = TailMean(x);
  double excursion = 0.0;
  for (const double v : x) excursion = std::max(excursion, std::fabs(v - final_value));
  return excursion;
}

double SettlingTime(const UniformSignal& s, double band_fraction, double noise_floor) {
  const std::vector<double>& x = s.value;
  const double final_value = TailMean(x);
  const double band = std::max(band_fraction * LargestExcursion(x), noise_floor);
  size_t last_outside = x.size();
  for (size_t i = x.size(); i-- > 0;)
    if (std::fabs(x[i] - final_value) > band) {
      last_outside = i;
      break;
    }
  if (last_outside == x.size()) return 0.0;  // inside throughout (a band of >= 100%)
  if (last_outside + 1 == x.size()) return kNaN;  // still outside at t2
  const double d0 = x[last_outside] - final_value, d1 = x[last_outside + 1] - final_value;
  const double edge = d0 > 0 ? band : -band;
  return (static_cast<double>(last_outside) + (d0 - edge) / (d0 - d1)) * s.dt;
}

double Median(std::vector<double> x) {
  const size_t half = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + static_cast<long>(half), x.end());
  const double upper = x[half];
  if (x.size() % 2 == 1) return upper;
  return 0.5 * (*std::max_element(x.begin(), x.begin() + static_cast<long>(half)) + upper);
}

// Linear interpolation of s at time t; NaN outside [t0, End()] (beyond round-off of the grid).
double InterpolateAt(const UniformSignal& s, double t) {
  const double position = (t - s.t0) / s.dt;
  const double last = static_cast<double>(s.value.size() - 1);
  if (!(position >= -kGridTolerance && position <= last + kGridTolerance)) return kNaN;
  const double clamped = std::clamp(position, 0.0, last);
  const size_t i = std::min(static_cast<size_t>(clamped), s.value.size() - 2);
  const double fraction = clamped - static_cast<double>(i);
  return s.value[i] + fraction * (s.value[i + 1] - s.value[i]);
}

// Order-keeping pairing of extrema of one kind, each list in time order: walking the measured
// ones, each takes the nearest not-yet-passed computed one by |t_c + lag - t_m| below max_gap,
// except one that the next measured extremum is nearer to and would take itself (its own
// nearest); the computed ones skipped over stay unpaired. So an extra or a missing extremum (a
// noise dip, a model overshoot) leaves itself unpaired instead of shifting every later pair by
// one, and pairs never cross. Returns, per measured extremum, its computed partner's index or -1.
std::vector<long> PairInOrder(const std::vector<Extremum>& measured, const std::vector<Extremum>& computed,
                              double lag, double max_gap) {
  const auto distance = [&](size_t mi, size_t cj) {
    return std::fabs(computed[cj].time_s + lag - measured[mi].time_s);
  };
  // The computed extremum from index `from` on nearest to measured[mi] within max_gap, or -1.
  const auto nearest = [&](size_t mi, size_t from) {
    long best = -1;
    for (size_t j = from; j < computed.size(); ++j)
      if (distance(mi, j) < max_gap && (best < 0 || distance(mi, j) < distance(mi, static_cast<size_t>(best))))
        best = static_cast<long>(j);
    return best;
  };
  std::vector<long> match(measured.size(), -1);
  size_t next = 0;  // the first computed extremum not yet passed
  for (size_t i = 0; i < measured.size(); ++i) {
    long best = -1;
    for (size_t j = next; j < computed.size(); ++j) {
      const double d = distance(i, j);
      if (!(d < max_gap)) continue;
      const bool next_takes_it =
          i + 1 < measured.size() && distance(i + 1, j) < d && nearest(i + 1, next) == static_cast<long>(j);
      if (next_takes_it) continue;
      if (best < 0 || d < distance(i, static_cast<size_t>(best))) best = static_cast<long>(j);
    }
    if (best < 0) continue;
    match[i] = best;
    next = static_cast<size_t>(best) + 1;
  }
  return match;
}

// The largest (maximum) or smallest sample of s on [first, last], refined where it lies
// inside (at an end the window cuts a slope: no vertex there to refine to).
Extremum ExtremeOn(const UniformSignal& s, size_t first, size_t last, bool maximum) {
  size_t best = first;
  for (size_t i = first + 1; i <= last; ++i)
    if (maximum ? s.value[i] > s.value[best] : s.value[i] < s.value[best]) best = i;
  if (best == first || best == last) return Extremum{s.Time(best), s.value[best], maximum};
  return RefinedExtremum(s, best, maximum);
}

// Per-cycle errors of a periodic response (MetricOptions::period_s): periods centred on the
// data's maxima, from its largest sample in the window's first period on, and on its
// minima, from its smallest; those whole inside the window.
std::vector<CycleErrors> PerCycleErrors(const UniformSignal& m, const UniformSignal& c, double period,
                                        double reference) {
  std::vector<CycleErrors> out;
  const double t1 = m.t0, t2 = m.End(), tolerance = 1e-9 * m.dt;
  if (t2 - t1 < period || period < 4.0 * m.dt) return out;  // no whole cycle, or none resolved
  const size_t last = m.value.size() - 1;
  const size_t first_period_last = std::min(last, static_cast<size_t>(std::floor(period / m.dt + 1e-9)));
  for (const bool maximum : {true, false}) {
    const double first = ExtremeOn(m, 0, first_period_last, maximum).time_s;
    for (int k = 0;; ++k) {
      const double lo = first + (k - 0.5) * period, hi = first + (k + 0.5) * period;
      if (hi > t2 + tolerance) break;
      if (lo < t1 - tolerance) continue;
      const size_t i_lo = static_cast<size_t>(std::max(0.0, std::ceil((lo - t1) / m.dt - 1e-9)));
      const size_t i_hi = std::min(last, static_cast<size_t>(std::floor((hi - t1) / m.dt + 1e-9)));
      const Extremum em = ExtremeOn(m, i_lo, i_hi, maximum), ec = ExtremeOn(c, i_lo, i_hi, maximum);
      CycleErrors e;
      e.maximum = maximum;
      e.t_start = lo;
      e.t_end = hi;
      e.measured_time_s = em.time_s;
      e.measured = em.value;
      e.computed_time_s = ec.time_s;
      e.computed = ec.value;
      e.error = ec.value - em.value;
      e.error_pct = e.error / reference * 100.0;
      e.time_error_s = ec.time_s - em.time_s;
      std::vector<double> difference(i_hi - i_lo + 1);
      for (size_t i = i_lo; i <= i_hi; ++i) difference[i - i_lo] = c.value[i] - m.value[i];
      e.rms_error = std::sqrt(Psi(difference, difference));  // the trapezoid mean, as the record's
      out.push_back(e);
    }
  }
  std::sort(out.begin(), out.end(), [](const CycleErrors& a, const CycleErrors& b) { return a.t_start < b.t_start; });
  return out;
}

void CheckOptional(double x, const std::string& name, bool positive) {
  if (std::isnan(x)) return;
  if (!std::isfinite(x) || (positive && !(x > 0)))
    throw InputError("CompareHistories: MetricOptions::" + name + " = " + Num(x) + ": must be " +
                     (positive ? "positive and finite" : "finite") + " (or NaN: not given)");
}

}  // namespace

UniformSignal ResampleLinear(const std::vector<double>& time_s, const std::vector<double>& value, double t1,
                             double t2, double dt) {
  const std::string where = "ResampleLinear";
  if (time_s.size() != value.size())
    throw InputError(where + ": " + std::to_string(time_s.size()) + " times but " + std::to_string(value.size()) +
                     " values");
  if (time_s.size() < 2) throw InputError(where + ": needs at least 2 samples, got " + std::to_string(time_s.size()));
  for (size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i]) || !std::isfinite(value[i]))
      throw InputError(where + ": sample " + std::to_string(i) + " (t = " + Num(time_s[i]) + ", value " +
                       Num(value[i]) + ") is not finite");
    if (i > 0 && !(time_s[i] > time_s[i - 1]))
      throw InputError(where + ": times must increase strictly; sample " + std::to_string(i) + " has t = " +
                       Num(time_s[i]) + " after t = " + Num(time_s[i - 1]));
  }
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError(where + ": dt = " + Num(dt) + " must be positive and finite");
  if (!std::isfinite(t1) || !std::isfinite(t2) || !(t2 >= t1))
    throw InputError(where + ": window [" + Num(t1) + ", " + Num(t2) + "] s is not an interval");
  const double tolerance = kGridTolerance * dt;
  if (t1 < time_s.front() - tolerance || t2 > time_s.back() + tolerance)
    throw InputError(where + ": window [" + Num(t1) + ", " + Num(t2) + "] s is outside the samples' span [" +
                     Num(time_s.front()) + ", " + Num(time_s.back()) + "] s");
  const double intervals = std::floor((t2 - t1) / dt + kGridTolerance);
  if (intervals + 1 > kMaxSamples)
    throw InputError(where + ": window [" + Num(t1) + ", " + Num(t2) + "] s at dt = " + Num(dt) + " s would need " +
                     Num(intervals + 1) + " samples");
  UniformSignal out;
  out.t0 = t1;
  out.dt = dt;
  out.value.resize(static_cast<size_t>(intervals) + 1);
  size_t segment = 0;  // time_s[segment] <= t <= time_s[segment + 1], walking forward
  for (size_t i = 0; i < out.value.size(); ++i) {
    const double t = std::clamp(out.Time(i), time_s.front(), time_s.back());
    while (segment + 2 < time_s.size() && time_s[segment + 1] < t) ++segment;
    const double fraction = (t - time_s[segment]) / (time_s[segment + 1] - time_s[segment]);
    out.value[i] = value[segment] + fraction * (value[segment + 1] - value[segment]);
  }
  return out;
}

SpragueGeers SpragueGeersMetrics(const UniformSignal& measured, const UniformSignal& computed) {
  return SpragueGeersFrom(ComputePsi(measured, computed, "SpragueGeersMetrics"));
}

Russell RussellMetrics(const UniformSignal& measured, const UniformSignal& computed) {
  return RussellFrom(ComputePsi(measured, computed, "RussellMetrics"));
}

// The correlation at lag k dt is normalised by the two signals' energies over the overlap,
// rho_k = sum c_i m_{i+k} / sqrt(sum c_i^2 sum m_{i+k}^2) (trapezoid weights), rather than by the
// overlap length: for c(t) = a m(t + tau0), a > 0, rho(tau0) = 1 exactly (Cauchy-Schwarz) whatever the
// window, so window edges bias neither way. The raw integral favours small |tau| (its overlap
// shrinks) and the overlap mean favours large |tau| on a decaying transient (measured: -0.1073
// instead of -0.1 s on docs/metrics.md row 3).
double CrossCorrelationLag(const UniformSignal& measured, const UniformSignal& computed, double max_lag_s,
                           double* peak_correlation) {
  const std::string where = "CrossCorrelationLag";
  CheckPair(measured, computed, where);
  const size_t n = measured.value.size();
  const double window = measured.dt * static_cast<double>(n - 1);
  if (!(max_lag_s >= 0) || !(max_lag_s < window))
    throw InputError(where + ": max_lag_s = " + Num(max_lag_s) + " must be >= 0 and shorter than the window (" +
                     Num(window) + " s)");
  for (const auto& [signal, name] : {std::pair{&measured, "measured"}, std::pair{&computed, "computed"}}) {
    if (IdenticallyZero(signal->value)) throw InputError(where + ": the " + name + " signal is identically zero");
    // Every overlap's energy is at most the whole signal's: finite and nonzero here, so is rho.
    const double energy = TrapezoidDot(signal->value.data(), signal->value.data(), n);
    if (!std::isfinite(energy) || !(energy > 0))
      throw InputError(where + ": the " + name + " signal's energy " + (energy > 0 ? "overflows" : "underflows") +
                       " (values too large or too small: rescale the signals)");
  }
  // At least two samples overlap at every lag searched.
  const long max_k = std::min(static_cast<long>(std::floor(max_lag_s / measured.dt + kGridTolerance)),
                              static_cast<long>(n) - 2);
  const double* m = measured.value.data();
  const double* c = computed.value.data();
  std::vector<double> rho(2 * static_cast<size_t>(max_k) + 1);
  for (long k = -max_k; k <= max_k; ++k) {
    const size_t first = static_cast<size_t>(std::max(0L, -k));
    const size_t count = n - static_cast<size_t>(std::labs(k));
    const double* mk = m + first + k;
    const double cm = TrapezoidDot(c + first, mk, count);
    const double cc = TrapezoidDot(c + first, c + first, count);
    const double mm = TrapezoidDot(mk, mk, count);
    rho[k + max_k] = cc > 0 && mm > 0 ? cm / std::sqrt(cc * mm) : 0.0;  // nothing to correlate: no evidence
  }
  // Grid peak, ties to the smallest |k|; then climb to the local maximum of rho itself.
  long best = 0;
  double best_score = -kInf;
  for (long k = -max_k; k <= max_k; ++k) {
    const double score =
        rho[k + max_k] -
        kLagTieTolerance * static_cast<double>(std::labs(k)) / static_cast<double>(std::max(max_k, 1L));
    if (score > best_score) {
      best_score = score;
      best = k;
    }
  }
  auto r = [&](long k) { return rho[k + max_k]; };
  while (best < max_k && r(best + 1) > r(best)) ++best;
  while (best > -max_k && r(best - 1) > r(best)) --best;
  // A peak on the search boundary (or a search of lag 0 only) is returned as it is: the lag is
  // at least that large.
  if (std::labs(best) == max_k) {
    if (peak_correlation) *peak_correlation = r(best);
    return static_cast<double>(best) * measured.dt;
  }
  // Parabola p(x) = r0 + b x + (curvature/2) x^2 through k = best - 1, best, best + 1: vertex at
  // x = -b/curvature, value r0 - b^2/(2 curvature); r(best) is a local maximum, so |x| <= 1/2.
  const double slope = 0.5 * (r(best + 1) - r(best - 1));
  const double curvature = r(best - 1) - 2.0 * r(best) + r(best + 1);
  const double offset = curvature < 0 ? -slope / curvature : 0.0;
  if (peak_correlation)
    *peak_correlation = std::min(1.0, curvature < 0 ? r(best) - 0.5 * slope * slope / curvature : r(best));
  return (static_cast<double>(best) + offset) * measured.dt;
}

ComparisonMetrics CompareHistories(const UniformSignal& measured, const UniformSignal& computed,
                                   const MetricOptions& options) {
  const std::string where = "CompareHistories";
  CheckPair(measured, computed, where);
  CheckOptional(options.measured_steady, "measured_steady", false);
  CheckOptional(options.computed_steady, "computed_steady", false);
  CheckOptional(options.amplitude_reference, "amplitude_reference", true);
  CheckOptional(options.max_lag_s, "max_lag_s", true);
  if (!std::isnan(options.min_prominence) && !(options.min_prominence >= 0 && std::isfinite(options.min_prominence)))
    throw InputError(where + ": MetricOptions::min_prominence = " + Num(options.min_prominence) +
                     ": must be >= 0 and finite (or NaN: not given)");
  if (!std::isnan(options.noise_sigma) && !(options.noise_sigma >= 0 && std::isfinite(options.noise_sigma)))
    throw InputError(where + ": MetricOptions::noise_sigma = " + Num(options.noise_sigma) +
                     ": must be >= 0 and finite (or NaN: not given)");
  CheckOptional(options.max_pair_gap_s, "max_pair_gap_s", true);
  CheckOptional(options.period_s, "period_s", true);
  if (!(options.settling_band > 0 && options.settling_band < 1))
    throw InputError(where + ": MetricOptions::settling_band = " + Num(options.settling_band) +
                     ": must be in (0, 1) (0.02: the 2% band)");
  const std::vector<double>& m = measured.value;
  const std::vector<double>& c = computed.value;
  const double measured_range = Range(m);
  if (!(measured_range > 0))
    throw InputError(where + ": the measured signal is constant (" + Num(m.front()) + ") over the window");

  ComparisonMetrics out;
  out.t1 = measured.t0;
  out.t2 = measured.End();
  out.dt = measured.dt;
  out.measured_steady = std::isnan(options.measured_steady) ? TailMean(m) : options.measured_steady;
  out.computed_steady = std::isnan(options.computed_steady) ? TailMean(c) : options.computed_steady;
  // A steady value within round-off of zero (1e-9 of the range, e.g. the tail of a decayed
  // transient) is zero: a reference of 1e-14 would make every amplitude error 1e16 %.
  out.amplitude_reference = !std::isnan(options.amplitude_reference)              ? options.amplitude_reference
                            : std::fabs(out.measured_steady) > 1e-9 * measured_range ? std::fabs(out.measured_steady)
                                                                                   : measured_range;
  const UniformSignal measured_dynamic = Minus(measured, out.measured_steady);
  const UniformSignal computed_dynamic = Minus(computed, out.computed_steady);
  if (IdenticallyZero(computed_dynamic.value))
    throw InputError(where + ": the computed signal equals its steady value " + Num(out.computed_steady) +
                     " throughout: no dynamic part to compare (phase and S&G/Russell undefined)");

  // Phase.
  double max_lag = std::isnan(options.max_lag_s) ? 0.25 * (out.t2 - out.t1) : options.max_lag_s;
  if (!std::isnan(options.period_s)) max_lag = std::min(max_lag, 0.5 * options.period_s);
  out.lag_s = CrossCorrelationLag(measured_dynamic, computed_dynamic, max_lag, &out.lag_correlation);

  // Extrema, above the noise: the same threshold for both signals (one yardstick).
  const double noise_sigma = std::isnan(options.noise_sigma) ? 0.0 : options.noise_sigma;
  // A noise extremum's prominence is a difference of noisy samples (sigma sqrt 2): 3 of
  // those standard deviations.
  const double prominence = std::isnan(options.min_prominence)
                                ? std::max(0.05 * measured_range, 3.0 * std::sqrt(2.0) * noise_sigma)
                                : options.min_prominence;
  const std::vector<Extremum> measured_extrema = FindExtrema(measured, prominence);
  const std::vector<Extremum> computed_extrema = FindExtrema(computed, prominence);
  double max_gap = options.max_pair_gap_s;
  if (std::isnan(max_gap)) {
    // The spacing of the signal with fewer extrema: noise adds extrema (to either), so the
    // sparser one shows the features' spacing.
    const std::vector<Extremum>& sparser =
        computed_extrema.size() < measured_extrema.size() ? computed_extrema : measured_extrema;
    std::vector<double> spacing;
    for (size_t i = 1; i < sparser.size(); ++i) spacing.push_back(sparser[i].time_s - sparser[i - 1].time_s);
    max_gap = spacing.empty() ? 0.1 * (out.t2 - out.t1) : 0.25 * Median(spacing);
  }
  const auto amplitude_error = [&](double m_k, double c_k) {
    return ((c_k - out.computed_steady) - (m_k - out.measured_steady)) / out.amplitude_reference * 100.0;
  };
  for (const bool maximum : {true, false}) {
    const std::vector<Extremum> mk = OfKind(measured_extrema, maximum), ck = OfKind(computed_extrema, maximum);
    const std::vector<long> match = PairInOrder(mk, ck, out.lag_s, max_gap);
    std::vector<bool> computed_used(ck.size(), false);
    for (size_t i = 0; i < mk.size(); ++i) {
      if (match[i] < 0) {
        out.unpaired_measured.push_back(mk[i]);
        continue;
      }
      const Extremum& c_k = ck[static_cast<size_t>(match[i])];
      computed_used[static_cast<size_t>(match[i])] = true;
      ExtremumPair p;
      p.measured = mk[i];
      p.computed = c_k;
      p.time_error_s = c_k.time_s - mk[i].time_s;
      p.amplitude_error_pct = amplitude_error(mk[i].value, c_k.value);
      // c(t) = m(t + tau*) for a pure shift: m's extremum at t_m is c's at t_m - tau*.
      const double aligned = InterpolateAt(computed, mk[i].time_s - out.lag_s);
      p.amplitude_error_phase_removed_pct = std::isnan(aligned) ? kNaN : amplitude_error(mk[i].value, aligned);
      out.extrema.push_back(p);
    }
    for (size_t j = 0; j < ck.size(); ++j)
      if (!computed_used[j]) out.unpaired_computed.push_back(ck[j]);
  }
  std::sort(out.extrema.begin(), out.extrema.end(),
            [](const ExtremumPair& a, const ExtremumPair& b) { return a.measured.time_s < b.measured.time_s; });
  const auto by_time = [](const Extremum& a, const Extremum& b) { return a.time_s < b.time_s; };
  std::sort(out.unpaired_measured.begin(), out.unpaired_measured.end(), by_time);
  std::sort(out.unpaired_computed.begin(), out.unpaired_computed.end(), by_time);

  // Amplitude: RMS and steady-state errors on the raw signals, the peak on the dynamic parts.
  std::vector<double> difference(m.size());
  for (size_t i = 0; i < m.size(); ++i) difference[i] = c[i] - m[i];
  out.rms_error = std::sqrt(Psi(difference, difference));
  out.normalised_rms_error = out.rms_error / measured_range;
  {
    std::vector<double> ones(m.size(), 1.0);
    const double measured_mean = Psi(m, ones), computed_mean = Psi(c, ones);
    const UniformSignal mm = Minus(measured, measured_mean), cm = Minus(computed, computed_mean);
    const double mc = Psi(mm.value, cm.value), mmm = Psi(mm.value, mm.value), ccc = Psi(cm.value, cm.value);
    out.pearson_correlation = mmm > 0 && ccc > 0 ? mc / std::sqrt(mmm * ccc) : kNaN;
  }
  const std::vector<double>& md = measured_dynamic.value;
  const std::vector<double>& cd = computed_dynamic.value;
  const auto [md_min, md_max] = std::minmax_element(md.begin(), md.end());
  const auto [cd_min, cd_max] = std::minmax_element(cd.begin(), cd.end());
  // m's largest excursion, and c's largest of the same sign (a positive peak against a
  // positive one, even where c's larger excursion is negative).
  out.peak_error = *md_max >= -*md_min ? *cd_max - *md_max : *cd_min - *md_min;
  out.steady_state_error = TailMean(difference);
  out.measured_settling_time_s = SettlingTime(measured, options.settling_band, 2.0 * noise_sigma);
  out.measured_settling_noise_limited = 2.0 * noise_sigma > options.settling_band * LargestExcursion(measured.value);
  if (noise_sigma > 0) out.signal_to_noise = std::sqrt(Psi(md, md)) / noise_sigma;
  out.computed_settling_time_s = SettlingTime(computed, options.settling_band, 2.0 * noise_sigma);

  const PsiValues dynamic = ComputePsi(measured_dynamic, computed_dynamic, where + " (dynamic parts)");
  out.sprague_geers = SpragueGeersFrom(dynamic);
  out.russell = RussellFrom(dynamic);
  const PsiValues raw = ComputePsi(measured, computed, where + " (raw signals)");
  out.sprague_geers_raw = SpragueGeersFrom(raw);
  out.russell_raw = RussellFrom(raw);
  if (!std::isnan(options.period_s)) out.cycles = PerCycleErrors(measured, computed, options.period_s, out.amplitude_reference);
  return out;
}

}  // namespace cablefit
