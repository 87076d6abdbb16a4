// The checks of a CaseSpec's values (see case_checks.h): one table of every number's range,
// and the numerics' limits.
#include "src/case_checks.h"

#include <cmath>
#include <stdexcept>

#include "src/collocation.h"
#include "src/error.h"
#include "src/spectral_mesh.h"
#include "src/toml_section.h"  // FormatDouble

namespace cablefit {
namespace {

// How a rule treats a value (NumberRule::flags).
enum : unsigned {
  kOptional = 1,      // kNotGiven (NaN) means "not given", which is valid
  kZeroIsAbsent = 2,  // 0 means "none" (top.ramp_s = 0: no ramp)
  // A rule on what a file may say that a spec built in code may go beyond: a schedule that
  // starts before t = 0 or rises at once (the exact pay-out tests), a drag or inertia
  // coefficient that a fit's central differences step across its lower bound of 0 (the
  // fit's bounds, fit/parameter_layout.cc, keep its value).
  kFileOnly = 4,
};

// One number of a case file. `get` reads it from a spec (null: the reader's only, a value
// from which the spec keeps a derived one); `applies` says whether the spec has it (null:
// always).
struct NumberRule {
  std::string_view key;
  ValueRange range;
  double (*get)(const CaseSpec&);
  bool (*applies)(const CaseSpec&) = nullptr;
  unsigned flags = 0;
};

bool HasSeabed(const CaseSpec& s) { return s.seabed.present; }
bool HasSphere(const CaseSpec& s) { return s.end0 == EndKind::kSphere; }
bool RampWinch(const CaseSpec& s) { return s.winch.kind == WinchKind::kRamp; }
bool HarmonicTop(const CaseSpec& s) { return s.top.kind == TopMotionKind::kHarmonic; }
bool RampTop(const CaseSpec& s) { return s.top.kind == TopMotionKind::kRamp; }
bool MovingTop(const CaseSpec& s) { return HarmonicTop(s) || RampTop(s); }
bool HeldStatic(const CaseSpec& s) { return HasSphere(s) && s.initial.kind == InitialKind::kHeldStatic; }
bool Straight(const CaseSpec& s) { return HasSphere(s) && s.initial.kind == InitialKind::kStraight; }
bool SmoothCompression(const CaseSpec& s) { return s.model.compression == Compression::kSmooth; }

using R = ValueRange;

// In the order of a case file's tables, as the reader reads them. A rule names its value
// by a function of the spec (captureless lambdas).
#define CABLEFIT_VALUE(expr) [](const CaseSpec& s) { return s.expr; }
const NumberRule kNumberRules[] = {
    {"water.density_kg_m3", R::kPositive, CABLEFIT_VALUE(water.density_kg_m3)},
    {"water.gravity_m_s2", R::kPositive, CABLEFIT_VALUE(water.gravity_m_s2)},
    {"water.surface_y_m", R::kFinite, CABLEFIT_VALUE(water.surface_y_m), nullptr, kOptional},
    {"cable.diameter_m", R::kPositive, CABLEFIT_VALUE(cable.diameter_m)},
    {"cable.mass_per_length_kg_m", R::kPositive, CABLEFIT_VALUE(cable.mass_per_length_kg_m)},
    {"cable.saturated_fibre_density_kg_m3", R::kPositive, CABLEFIT_VALUE(cable.saturated_fibre_density_kg_m3),
     nullptr, kOptional},
    {"cable.EA_N", R::kPositive, CABLEFIT_VALUE(cable.EA_N)},
    {"cable.Cn", R::kNonNegative, CABLEFIT_VALUE(cable.Cn), nullptr, kFileOnly},
    {"cable.Ct", R::kNonNegative, CABLEFIT_VALUE(cable.Ct), nullptr, kFileOnly},
    {"cable.Cm", R::kNonNegative, CABLEFIT_VALUE(cable.Cm), nullptr, kFileOnly},
    {"cable.displaced_area_m2", R::kPositive, CABLEFIT_VALUE(cable.displaced_area_m2), nullptr, kOptional},
    {"cable.weight_in_water_N_m", R::kFinite, nullptr},  // the spec keeps the displaced area
    {"seabed.y_m", R::kFinite, CABLEFIT_VALUE(seabed.y_m), HasSeabed},
    {"seabed.stiffness_Pa_per_m", R::kPositive, CABLEFIT_VALUE(seabed.stiffness_Pa_per_m), HasSeabed},
    {"seabed.damping_ratio", R::kNonNegative, CABLEFIT_VALUE(seabed.damping_ratio), HasSeabed},
    {"seabed.friction", R::kNonNegative, CABLEFIT_VALUE(seabed.friction), HasSeabed, kFileOnly},
    {"seabed.friction_velocity_m_s", R::kPositive, CABLEFIT_VALUE(seabed.friction_velocity_m_s), HasSeabed},
    {"seabed.smoothing_m", R::kPositive, CABLEFIT_VALUE(seabed.smoothing_m), HasSeabed, kOptional},
    {"sphere.diameter_m", R::kPositive, CABLEFIT_VALUE(sphere.diameter_m), HasSphere},
    {"sphere.mass_kg", R::kPositive, CABLEFIT_VALUE(sphere.mass_kg), HasSphere},
    {"sphere.weight_in_water_N", R::kFinite, nullptr},  // the spec's is derived from mass_kg
    {"sphere.CD", R::kNonNegative, CABLEFIT_VALUE(sphere.CD), HasSphere, kFileOnly},
    {"sphere.CLm", R::kNonNegative, CABLEFIT_VALUE(sphere.CLm), HasSphere, kFileOnly},
    {"winch.initial_length_m", R::kPositive, CABLEFIT_VALUE(winch.initial_length_m)},
    {"winch.speed_m_s", R::kFinite, CABLEFIT_VALUE(winch.speed_m_s), RampWinch},
    {"winch.start_s", R::kNonNegative, CABLEFIT_VALUE(winch.start_s), RampWinch, kFileOnly},
    {"winch.rise_time_s", R::kPositive, CABLEFIT_VALUE(winch.rise_time_s), RampWinch, kFileOnly},
    {"top.period_s", R::kPositive, CABLEFIT_VALUE(top.period_s), HarmonicTop},
    {"top.ramp_s", R::kPositive, CABLEFIT_VALUE(top.ramp_s), HarmonicTop, kZeroIsAbsent},
    {"top.phase_deg", R::kFinite, nullptr},  // the spec keeps radians
    {"top.start_s", R::kNonNegative, CABLEFIT_VALUE(top.start_s), MovingTop, kFileOnly},
    {"top.rise_time_s", R::kPositive, CABLEFIT_VALUE(top.rise_time_s), RampTop, kFileOnly},
    {"initial.sphere_x_m", R::kFinite, CABLEFIT_VALUE(initial.sphere_x_m), HeldStatic},
    {"initial.tension_N", R::kPositive, CABLEFIT_VALUE(initial.tension_N), Straight, kOptional},
    {"model.smooth_strain_scale", R::kPositive, CABLEFIT_VALUE(model.smooth_strain_scale), SmoothCompression,
     kOptional},
    {"model.axial_damping_Ns", R::kNonNegative, CABLEFIT_VALUE(model.axial_damping_Ns)},
    {"numerics.duration_s", R::kPositive, CABLEFIT_VALUE(numerics.duration_s)},
    {"numerics.step_s", R::kPositive, CABLEFIT_VALUE(numerics.step_s), nullptr, kOptional},
    {"numerics.safety", R::kFraction, CABLEFIT_VALUE(numerics.safety)},
    {"numerics.rtol", R::kOpenUnit, CABLEFIT_VALUE(numerics.rtol)},
    {"numerics.atol", R::kPositive, CABLEFIT_VALUE(numerics.atol)},
    {"output.sample_interval_s", R::kPositive, CABLEFIT_VALUE(output.sample_interval_s)},
};
#undef CABLEFIT_VALUE

// The points and vectors of a spec, each two finite numbers where its kind uses it.
struct PairRule {
  std::string_view key;
  Vec2 (*get)(const CaseSpec&);
  bool (*applies)(const CaseSpec&) = nullptr;
};

bool Anchored(const CaseSpec& s) { return s.end0 == EndKind::kAnchor; }
bool SpherePositionGiven(const CaseSpec& s) {
  return HasSphere(s) && (s.initial.kind == InitialKind::kPinnedStatic || s.initial.kind == InitialKind::kStraight);
}

const PairRule kPairRules[] = {
    {"water.current_m_s", [](const CaseSpec& s) { return s.water.current_m_s; }},
    {"anchor.position_m", [](const CaseSpec& s) { return s.anchor.position_m; }, Anchored},
    {"top.position_m", [](const CaseSpec& s) { return s.top.position_m; }},
    {"top.amplitude_m", [](const CaseSpec& s) { return s.top.amplitude_m; }, HarmonicTop},
    {"top.velocity_m_s", [](const CaseSpec& s) { return s.top.velocity_m_s; }, RampTop},
    {"initial.sphere_position_m", [](const CaseSpec& s) { return s.initial.sphere_position_m; },
     SpherePositionGiven},
};

std::string Interval(int low, int high) {
  std::string words = "must be an integer in [";
  words += std::to_string(low);
  words += ", ";
  words += std::to_string(high);
  words += ']';
  return words;
}

SpecProblem Problem(std::vector<std::string> keys, double value, std::string message) {
  return {std::move(keys), FormatDouble(value), std::move(message)};
}

}  // namespace

ValueRange CaseNumberRange(std::string_view key) {
  for (const NumberRule& rule : kNumberRules)
    if (rule.key == key) return rule.range;
  throw std::logic_error("case_checks: no rule for the number " + std::string(key));
}

std::optional<SpecProblem> FindValueProblem(const CaseSpec& spec) {
  for (const NumberRule& rule : kNumberRules) {
    if (rule.get == nullptr || (rule.applies != nullptr && !rule.applies(spec))) continue;
    const double x = rule.get(spec);
    if (((rule.flags & kOptional) && !IsGiven(x)) || ((rule.flags & kZeroIsAbsent) && x == 0.0)) continue;
    // Code may go beyond a file's range, never beyond the finite numbers.
    const ValueRange range = (rule.flags & kFileOnly) ? ValueRange::kFinite : rule.range;
    if (std::string problem = RangeProblem(rule.key, x, range); !problem.empty())
      return Problem({std::string(rule.key)}, x, std::move(problem));
  }
  for (const PairRule& rule : kPairRules) {
    if (rule.applies != nullptr && !rule.applies(spec)) continue;
    const Vec2 v = rule.get(spec);
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]))
      return SpecProblem{{std::string(rule.key)}, "[" + FormatDouble(v[0]) + ", " + FormatDouble(v[1]) + "]",
                         "must be two finite numbers"};
  }
  return std::nullopt;
}

std::optional<SpecProblem> FindNumericsProblem(const CaseSpec& spec) {
  const NumericsSpec& n = spec.numerics;
  if (n.elements == 1 && n.degree == 0) {
    if (n.nodes < kMinNodes || n.nodes > kMaxNodes)
      return Problem({"numerics.nodes"}, n.nodes, Interval(kMinNodes, kMaxNodes));
  } else {
    if (n.elements < 1 || n.elements > kMaxMeshNodes - 1)
      return Problem({"numerics.elements"}, n.elements, Interval(1, kMaxMeshNodes - 1));
    if (n.Degree() < kMinNodes - 1 || n.Degree() > kMaxNodes - 1)
      return Problem({"numerics.degree"}, n.Degree(), Interval(kMinNodes - 1, kMaxNodes - 1));
    const long total = static_cast<long>(n.elements) * n.Degree() + 1;
    if (total > kMaxMeshNodes)
      return Problem({"numerics.elements", "numerics.degree"}, n.elements,
                     "gives " + std::to_string(total) + " nodes (elements x degree + 1): at most " +
                         std::to_string(kMaxMeshNodes) + " are supported");
  }
  // A step or a sampling interval longer than the run is a mistake, not a choice.
  if (IsGiven(n.step_s) && n.step_s > n.duration_s)
    return Problem({"numerics.step_s", "numerics.duration_s"}, n.step_s,
                   "must not exceed numerics.duration_s = " + FormatDouble(n.duration_s) + " s");
  if (spec.output.sample_interval_s > n.duration_s)
    return Problem({"output.sample_interval_s", "numerics.duration_s"}, spec.output.sample_interval_s,
                   "must not exceed numerics.duration_s = " + FormatDouble(n.duration_s) + " s");
  return std::nullopt;
}

std::string Describe(const SpecProblem& problem) {
  return problem.keys.front() + " = " + problem.value + ": " + problem.message;
}

}  // namespace cablefit
