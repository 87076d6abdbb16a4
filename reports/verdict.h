// A history's verdict against a tolerance: does the model reproduce these data to within
// tol of their amplitude reference A (the steady tension of a tension record, else the
// data's range: ComparisonMetrics::amplitude_reference)? With the RMS error at the data's
// own samples (not on the comparison grid, where linear interpolation between noisy
// samples hides a third of their noise variance):
//   e = RMS(model - data) / A.
// Where the experiment file gives the data's sigma, n = sigma / A, and the model's error
// beyond the noise is b^2 = e^2 - n^2 (noise independent of the model adds its variance to
// the mean square; n^2 nu_h / N for the fitted model, whose nu_h = N - (its share of the
// free parameters) degrees of freedom are what the noise has left). That difference is itself uncertain: over N_eff independent samples
// the mean square's variance about b^2 + n^2 is (2 n^4 + 4 b^2 n^2) / N_eff (the noise's
// own, and the cross term 2 <b(t) noise>), so with s = 1.96 sqrt((2 n^4 + 4 max(0, e^2 -
// n^2) n^2) / N_eff)
//   b_hi^2 = e^2 - n^2 + s,  b_lo^2 = e^2 - n^2 - s  (each clipped at 0),
// with N_eff = N (1 - rho) / (1 + rho) for lag-1 autocorrelation rho > 0 (AR(1) noise).
//   within        e <= tol, or b_hi <= tol;
//   outside       b_lo > tol, or e > tol where no sigma is given (the error then includes
//                 the noise, and the reason says so);
//   undetermined  b_lo <= tol < b_hi: the data's noise is too large, for their number of
//                 samples, to tell the model's error from tol;
//   none          no RMS error or no amplitude reference (the metrics could not judge).
// A sigma the fit estimated came from these same residuals, so it cannot be taken off them:
// e is judged as it is, and the reason says so. docs/report-format.md ("Verdict").
#pragma once

#include <limits>
#include <string>

namespace cablefit {

inline constexpr double kDefaultTolerance = 0.05;  // 5% of the amplitude reference

enum class VerdictKind { kWithin, kOutside, kUndetermined, kNone };
const char* VerdictName(VerdictKind kind);  // "within", "outside", "undetermined", "none"

struct Verdict {
  VerdictKind kind = VerdictKind::kNone;
  double tolerance = kDefaultTolerance;
  double error = std::numeric_limits<double>::quiet_NaN();         // e
  double noise = std::numeric_limits<double>::quiet_NaN();         // n (a given sigma only)
  double beyond_noise = std::numeric_limits<double>::quiet_NaN();  // b (a given sigma only)
  double beyond_noise_low = std::numeric_limits<double>::quiet_NaN();   // b_lo
  double beyond_noise_high = std::numeric_limits<double>::quiet_NaN();  // b_hi
  std::string reason;  // one sentence, for people
};

struct VerdictInputs {
  double rms_at_samples = std::numeric_limits<double>::quiet_NaN();  // signal units
  double amplitude_reference = std::numeric_limits<double>::quiet_NaN();
  std::string reference_name;  // "steady tension 3.83 N" or "range 0.52 m"
  double sigma = std::numeric_limits<double>::quiet_NaN();  // NaN or <= 0: not known
  bool sigma_estimated = false;  // the fit estimated it from these residuals
  size_t samples = 0;            // N
  // The share of the noise's variance left in these residuals: nu_h / N for a fitted model
  // (its free parameters absorbed the rest: fit.json goodness_of_fit dof), 1 for a model
  // not fitted to these data (the case file's, a prediction).
  double noise_share = 1.0;
  double noise_autocorrelation = std::numeric_limits<double>::quiet_NaN();  // rho (NaN: 0)
};

// Throws InputError if tolerance is not in (0, 1).
Verdict JudgeHistory(const VerdictInputs& in, double tolerance);

}  // namespace cablefit
