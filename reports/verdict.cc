// A history's verdict against a tolerance (reports/verdict.h).
#include "reports/verdict.h"

#include <algorithm>
#include <cmath>

#include "src/error.h"

namespace cablefit {

namespace {

std::string FormatPercent(double fraction) { return FormatNumber(100.0 * fraction, 3) + "%"; }

}  // namespace

const char* VerdictName(VerdictKind kind) {
  switch (kind) {
    case VerdictKind::kWithin: return "within";
    case VerdictKind::kOutside: return "outside";
    case VerdictKind::kUndetermined: return "undetermined";
    case VerdictKind::kNone: return "none";
  }
  return "none";
}

Verdict JudgeHistory(const VerdictInputs& in, double tolerance) {
  if (!(tolerance > 0 && tolerance < 1))
    throw InputError("tolerance " + FormatNumber(tolerance) + " is not a fraction between 0 and 1");
  Verdict v;
  v.tolerance = tolerance;
  if (!std::isfinite(in.rms_at_samples) || !(in.amplitude_reference > 0) || !std::isfinite(in.amplitude_reference)) {
    v.reason = "no verdict: the metrics could not judge this history";
    return v;
  }
  const std::string of = " of the " + in.reference_name;
  v.error = in.rms_at_samples / in.amplitude_reference;
  const bool sigma_known = std::isfinite(in.sigma) && in.sigma > 0;
  const std::string rms = "RMS error " + FormatPercent(v.error) + of;
  if (sigma_known && !in.sigma_estimated) {
    v.noise = in.sigma / in.amplitude_reference;
    const double rho = std::isfinite(in.noise_autocorrelation) ? std::clamp(in.noise_autocorrelation, 0.0, 0.999) : 0.0;
    const double effective = std::max(1.0, static_cast<double>(in.samples) * (1.0 - rho) / (1.0 + rho));
    const double share = in.noise_share > 0 && in.noise_share <= 1 ? in.noise_share : 1.0;
    const double n2 = v.noise * v.noise * share;  // the noise's mean square in these residuals
    const double excess = v.error * v.error - n2;
    // The mean square's spread about b^2 + n^2: the noise's own, 2 n^4 / N_eff, and the
    // cross term 2 <b(t) noise>, 4 b^2 n^2 / N_eff (with b^2 estimated by the excess).
    const double spread = 1.96 * std::sqrt((2.0 * n2 * n2 + 4.0 * std::fmax(0.0, excess) * n2) / effective);
    v.beyond_noise = std::sqrt(std::fmax(0.0, excess));
    v.beyond_noise_low = std::sqrt(std::fmax(0.0, excess - spread));
    v.beyond_noise_high = std::sqrt(std::fmax(0.0, excess + spread));
    const std::string beyond = "; beyond the data's noise (sigma " + FormatPercent(v.noise) + ") " + FormatPercent(v.beyond_noise) +
                               ", 95% range " + FormatPercent(v.beyond_noise_low) + " to " + FormatPercent(v.beyond_noise_high);
    if (v.error <= tolerance) {
      v.kind = VerdictKind::kWithin;
      v.reason = rms + ", within " + FormatPercent(tolerance);
    } else if (v.beyond_noise_high <= tolerance) {
      v.kind = VerdictKind::kWithin;
      v.reason = rms + beyond + ": within " + FormatPercent(tolerance);
    } else if (v.beyond_noise_low > tolerance) {
      v.kind = VerdictKind::kOutside;
      v.reason = rms + beyond + ": outside " + FormatPercent(tolerance);
    } else {
      v.kind = VerdictKind::kUndetermined;
      const std::string independent =
          rho > 0 ? " (about " + FormatNumber(effective, 3) + " independent, the residuals' lag-1 autocorrelation being " +
                        FormatNumber(rho, 2) + ")"
                  : "";
      v.reason = rms + beyond + ": the data's noise, over " + std::to_string(in.samples) + " samples" + independent +
                 ", cannot tell the model's error from the tolerance of " + FormatPercent(tolerance) +
                 " (more samples, less noise or a larger tolerance can)";
    }
    return v;
  }
  if (v.error <= tolerance) {
    v.kind = VerdictKind::kWithin;
    v.reason = rms + ", within " + FormatPercent(tolerance);
    return v;
  }
  v.kind = VerdictKind::kOutside;
  v.reason = rms + ", outside " + FormatPercent(tolerance) +
             (sigma_known ? ". sigma was estimated from these residuals, so the error includes the data's noise: give "
                            "the history's sigma in the experiment file to judge the model beyond it"
                          : ". No sigma is given, so the error includes the data's noise");
  return v;
}

}  // namespace cablefit
