// What the readers promise about what they return (src/case_spec.h, src/case_file.h,
// fit/experiment.h, fit/history_csv.h), checked by the fuzz targets on every input the
// readers accept: a reader that returns a value breaking one of these has let a bad input
// through instead of throwing InputError, and the target aborts with the broken promise.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "src/case_spec.h"

namespace cablefit::fuzz {

// Aborts (a libFuzzer finding) with `what` if `ok` is false.
inline void Require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
  std::abort();
}

// With CABLEFIT_FUZZ_VERBOSE set, the targets print each InputError, so that running a
// target on a few files (./fuzz_case_file FILE...) shows how each was judged.
inline void ReportRejection(const std::exception& error) {
  static const bool verbose = std::getenv("CABLEFIT_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "InputError: %s\n", error.what());
}

inline bool Finite(double x) { return std::isfinite(x); }
inline bool Positive(double x) { return std::isfinite(x) && x > 0; }
inline bool NonNegative(double x) { return std::isfinite(x) && x >= 0; }
inline bool PositiveOrNotGiven(double x) { return !IsGiven(x) || Positive(x); }
inline bool Finite(const Vec2& v) { return Finite(v[0]) && Finite(v[1]); }

// Samples of a table or history: at least `min_size`, finite, times strictly increasing.
inline bool Samples(const std::vector<double>& time_s, const std::vector<double>& value,
                    std::size_t min_size) {
  if (time_s.size() < min_size || value.size() != time_s.size()) return false;
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (!Finite(time_s[i]) || !Finite(value[i])) return false;
    if (i > 0 && !(time_s[i] > time_s[i - 1])) return false;
  }
  return true;
}

// The ranges docs/case-format.md gives, and the derived values being finite.
inline void CheckCaseSpec(const CaseSpec& s) {
  Require(!s.name.empty(), "case name empty");
  const CableSpec& c = s.cable;
  Require(Positive(c.diameter_m) && Positive(c.mass_per_length_kg_m) && Positive(c.EA_N),
          "cable diameter, mass or EA not a positive finite number");
  Require(PositiveOrNotGiven(c.saturated_fibre_density_kg_m3), "cable fibre density");
  Require(NonNegative(c.Cn) && NonNegative(c.Ct) && NonNegative(c.Cm), "cable Cn, Ct or Cm");
  if (s.end0 == EndKind::kSphere) {
    const SphereSpec& p = s.sphere;
    Require(Positive(p.diameter_m) && Positive(p.mass_kg), "sphere diameter or mass");
    Require(Finite(p.weight_in_water_N), "sphere weight in water not finite");
    Require(NonNegative(p.CD) && NonNegative(p.CLm), "sphere CD or CLm");
  } else {
    Require(Finite(s.anchor.position_m), "anchor position");
    Require(s.anchor.position_m != s.top.position_m, "anchor at the top's position");
    Require(s.initial.kind == InitialKind::kStatic || s.initial.kind == InitialKind::kStraight,
            "an anchored case with a sphere's initial kind");
  }
  Require(Positive(s.water.density_kg_m3) && Positive(s.water.gravity_m_s2) &&
              Finite(s.water.current_m_s),
          "water density, gravity or current");
  const WinchSpec& w = s.winch;
  Require(Positive(w.initial_length_m), "winch initial length");
  if (w.kind == WinchKind::kRamp) {
    Require(Finite(w.speed_m_s) && NonNegative(w.start_s) && Positive(w.rise_time_s),
            "winch ramp speed, start or rise time");
  }
  if (w.kind == WinchKind::kTable) {
    Require(Samples(w.table_time_s, w.table_speed_m_s, 2), "winch table");
  }
  const TopMotionSpec& t = s.top;
  Require(Finite(t.position_m), "top position");
  if (t.kind == TopMotionKind::kHarmonic) {
    Require(Finite(t.amplitude_m) && Positive(t.period_s) && Finite(t.phase_rad) &&
                NonNegative(t.start_s),
            "top harmonic motion");
  }
  if (t.kind == TopMotionKind::kTable) {
    Require(Samples(t.table_time_s, t.table_x_m, 2) && Samples(t.table_time_s, t.table_y_m, 2),
            "top table");
  }
  const InitialSpec& i = s.initial;
  if (s.end0 == EndKind::kSphere && (i.kind == InitialKind::kPinnedStatic || i.kind == InitialKind::kStraight)) {
    Require(Finite(i.sphere_position_m), "initial sphere position");
  }
  if (i.kind == InitialKind::kHeldStatic) Require(Finite(i.sphere_x_m), "initial sphere x");
  Require(PositiveOrNotGiven(i.tension_N), "initial tension");
  Require(PositiveOrNotGiven(s.model.smooth_strain_scale) &&
              NonNegative(s.model.axial_damping_Ns),
          "model smooth strain scale or damping");
  const NumericsSpec& n = s.numerics;
  // One element of 3..64 nodes, or K >= 1 elements of degree 2..63, at most 321 nodes.
  Require(n.elements >= 1 && n.Degree() >= 2 && n.Degree() <= 63 &&
              n.nodes == n.elements * n.Degree() + 1 && n.nodes <= 321 && (n.elements > 1 || n.nodes <= 64),
          "numerics mesh (nodes, elements, degree)");
  Require(Positive(n.duration_s), "numerics duration");
  Require(!IsGiven(n.step_s) || (Positive(n.step_s) && n.step_s <= n.duration_s),
          "numerics step_s not in (0, duration_s]");
  Require(n.safety > 0 && n.safety <= 1 && n.rtol > 0 && n.rtol < 1 && Positive(n.atol),
          "numerics safety, rtol or atol");
  Require(Positive(s.output.sample_interval_s) && s.output.sample_interval_s <= n.duration_s,
          "output sample interval");
}

}  // namespace cablefit::fuzz
