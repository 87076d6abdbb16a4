// Derived physical parameters and physical consistency checks (see cable_system.h).
#include "src/cable_system.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

#include "src/case_checks.h"
#include "src/error.h"

namespace cablefit {

CableSystem MakeCableSystem(const CaseSpec& spec) {
  const std::string where = spec.source_path.empty() ? "" : spec.source_path + ": ";
  // Every number in its range (src/case_checks.h): a spec may have been edited or built in
  // code since it was read. What follows checks what is derived from the numbers.
  if (const std::optional<SpecProblem> problem = FindValueProblem(spec)) throw InputError(where + Describe(*problem));
  CableSystem s;
  s.rho = spec.water.density_kg_m3;
  s.g = spec.water.gravity_m_s2;
  s.current = spec.water.current_m_s;
  s.d0 = spec.cable.diameter_m;
  s.a = std::numbers::pi * s.d0 * s.d0 / 4;
  s.m = spec.cable.mass_per_length_kg_m;
  if (IsGiven(spec.cable.saturated_fibre_density_kg_m3)) {
    const double fibre_area = s.m / spec.cable.saturated_fibre_density_kg_m3;
    if (fibre_area > s.a)
      throw InputError(where + "cable.saturated_fibre_density_kg_m3 = " +
                       FormatNumber(spec.cable.saturated_fibre_density_kg_m3) +
                       ": the fibres would need more than the cable's cross-section");
    s.m += s.rho * (s.a - fibre_area);
  }
  // The cross-section's areas (mooring.md §3): both the disc's unless the case says otherwise.
  s.a_displaced = IsGiven(spec.cable.displaced_area_m2) ? spec.cable.displaced_area_m2 : s.a;
  s.a_added_mass = spec.cable.added_mass_area == AddedMassArea::kDiameterDisc ? s.a : s.a_displaced;
  s.thinning = spec.cable.thinning;
  s.has_surface = IsGiven(spec.water.surface_y_m);
  if (s.has_surface) s.surface_y = spec.water.surface_y_m;
  if (spec.seabed.present) {
    const SeabedSpec& bed = spec.seabed;
    if (s.has_surface && !(s.surface_y > bed.y_m))
      throw InputError(where + "water.surface_y_m = " + FormatNumber(s.surface_y) +
                       " is not above seabed.y_m = " + FormatNumber(bed.y_m));
    CableSystem::Seabed& b = s.seabed;
    b.present = true;
    b.y = bed.y_m;
    b.stiffness = bed.stiffness_Pa_per_m * s.d0;
    // Damping ratio on the line's mass and the added mass at the case file's Cm (the
    // line on the floor moves normal to itself): a property of the floor, fixed in a fit.
    b.damping = 2.0 * bed.damping_ratio *
                std::sqrt(b.stiffness * (s.m + spec.cable.Cm * s.rho * s.a_added_mass));
    b.friction_velocity = bed.friction_velocity_m_s;
    // Far below the static penetration w / (k d0) (0.1 um for Lindahl's chain), so that
    // the smoothing moves no static tension measurably (tests/seabed_test.cc).
    const double weight = std::max(std::fabs((s.m - s.rho * s.a_displaced) * s.g), 1e-3 * s.m * s.g);
    b.smoothing = IsGiven(bed.smoothing_m) ? bed.smoothing_m : 0.1 * weight / b.stiffness;
    // The line starts above the floor: an end held inside it would be pushed on for ever.
    if (spec.end0 == EndKind::kAnchor && spec.anchor.position_m[1] < bed.y_m - s.d0)
      throw InputError(where + "anchor.position_m = [" + FormatNumber(spec.anchor.position_m[0]) + ", " +
                       FormatNumber(spec.anchor.position_m[1]) + "] is below seabed.y_m = " + FormatNumber(bed.y_m));
    const Vec2 top = TopMotion(spec.top).Position(0.0);
    if (top[1] < bed.y_m)
      throw InputError(where + "the top starts at y = " + FormatNumber(top[1]) + " m, below seabed.y_m = " +
                       FormatNumber(bed.y_m));
  }
  s.end0 = spec.end0;
  if (spec.end0 == EndKind::kSphere) {
    s.radius = spec.sphere.diameter_m / 2;
    s.volume = 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
    s.mass = spec.sphere.mass_kg;
  } else {
    s.anchor = spec.anchor.position_m;
  }
  s.options = spec.model;
  s.speed_reference = spec.winch.speed_reference;
  s.coefficients = CaseCoefficients(spec);
  const double lambda0 = spec.winch.initial_length_m;

  if (IsGiven(spec.model.smooth_strain_scale)) {
    s.smooth_delta = spec.model.smooth_strain_scale;
  } else {
    const double strain = (std::fabs(s.SphereWetWeight()) + std::fabs(s.CableWetWeight()) * lambda0) /
                          s.coefficients.EA;
    s.smooth_delta = 1e-3 * std::max(strain, 1e-6);
  }

  // Law P saturates: Te < EA. A static load at or above EA has no equilibrium.
  const double static_load = std::fabs(s.SphereWetWeight()) + std::max(0.0, s.CableWetWeight()) * lambda0;
  if (spec.model.law == ConstitutiveLaw::kPaper && static_load >= s.coefficients.EA)
    throw InputError(where + "cable.EA_N = " + FormatNumber(s.coefficients.EA) +
                     ": law P carries at most EA, but the static load is " + FormatNumber(static_load) + " N");

  s.winch = WinchSchedule(spec.winch);
  s.top = TopMotion(spec.top);

  // The schedule must leave some cable: check lambda(t) > 0 on a fine grid (and at the
  // breakpoints), for unstretched speeds (stretched ones are checked during the run).
  const double duration = spec.numerics.duration_s;
  if (spec.winch.speed_reference == LengthReference::kUnstretched) {
    const int samples = 2000;
    for (int k = 0; k <= samples; ++k) {
      const double t = duration * k / samples;
      const double lambda = lambda0 + s.winch.Displacement(t);
      if (lambda < 0.02 * lambda0)
        throw InputError(where + "winch: the schedule reels in " + FormatNumber(-s.winch.Displacement(t)) +
                         " m of cable by t = " + FormatNumber(t) + " s, but winch.initial_length_m = " +
                         FormatNumber(lambda0) + " (less than 2% would remain)");
    }
  }
  return s;
}

Coefficients<double> CaseCoefficients(const CaseSpec& spec) {
  // An anchored end has no sphere, and a line without a floor no friction: their
  // coefficients are 0 and act on nothing.
  const bool sphere = spec.end0 == EndKind::kSphere;
  return {spec.cable.EA_N, spec.cable.Cn, spec.cable.Ct, spec.cable.Cm, sphere ? spec.sphere.CD : 0.0,
          sphere ? spec.sphere.CLm : 0.0, spec.seabed.present ? spec.seabed.friction : 0.0};
}

double* CaseCoefficientField(CaseSpec* spec, int k) {
  double* fields[kNumCoefficients] = {&spec->cable.EA_N, &spec->cable.Cn, &spec->cable.Ct,   &spec->cable.Cm,
                                      &spec->sphere.CD,  &spec->sphere.CLm, &spec->seabed.friction};
  return fields[k];
}

}  // namespace cablefit
