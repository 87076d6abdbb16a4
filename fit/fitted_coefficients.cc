// Applies a fit's coefficients to a case (see fitted_coefficients.h).
#include "fit/fitted_coefficients.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "fit/coefficient_table.h"
#include "src/error.h"
#include "src/sha256.h"
#include "src/toml_section.h"

namespace cablefit {
namespace {

int CoefficientIndex(const std::string& name) {
  for (int k = 0; k < kNumCoefficients; ++k)
    if (name == kCoefficientNames[k]) return k;
  return -1;
}

bool SameFile(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code error;
  const bool same = std::filesystem::equivalent(a, b, error);
  return !error && same;
}

}  // namespace

std::string DefaultCableGroup(const CableSpec& cable) {
  return "cable d=" + FormatNumber(cable.diameter_m * 1000, 4) + " mm, " +
         FormatNumber(cable.mass_per_length_kg_m * 1000, 4) + " g/m";
}

std::vector<std::string> ApplyFittedCoefficients(const FitRecord& fit, const CoefficientGroups& groups,
                                                 CaseSpec* spec) {
  const std::string cable_group = groups.cable_group.empty() ? DefaultCableGroup(spec->cable) : groups.cable_group;
  // The sphere groups that are this case's: the one named, or the default group of each
  // fitted experiment whose case file this is.
  std::vector<std::string> sphere_groups;
  if (!groups.sphere_group.empty()) {
    sphere_groups.push_back(groups.sphere_group);
  } else {
    for (const RecordedExperiment& e : fit.experiments)
      if (!e.name.empty() && SameFile(e.case_path, spec->source_path)) sphere_groups.push_back("sphere of " + e.name);
  }
  const bool has_sphere = spec->end0 == EndKind::kSphere;

  std::vector<std::string> lines, groups_seen;
  int applied = 0;
  for (const FittedParameter& p : fit.parameters) {
    const int k = CoefficientIndex(p.coefficient);
    if (k < 0) continue;  // a time shift
    const std::string name = p.coefficient + " [" + p.group + "]";
    if (std::find(groups_seen.begin(), groups_seen.end(), p.group) == groups_seen.end()) groups_seen.push_back(p.group);
    const bool sphere = kCoefficients[k].sphere;
    const bool ours = sphere ? std::find(sphere_groups.begin(), sphere_groups.end(), p.group) != sphere_groups.end()
                             : p.group == cable_group;
    if (!p.free) {
      if (ours) lines.push_back(name + ": fixed in the fit, the case file's value kept");
      continue;
    }
    if (!ours) {
      lines.push_back(name + ": not this case's " + (sphere ? "sphere" : "cable") + " group, not applied");
      continue;
    }
    if (sphere && !has_sphere) {
      lines.push_back(name + ": this case has no sphere, not applied");
      continue;
    }
    if (k == kFrictionIndex && !spec->seabed.present) {
      lines.push_back(name + ": this case has no seabed, not applied");
      continue;
    }
    if (!p.identifiable || !std::isfinite(p.value)) {
      lines.push_back(name + ": not identifiable in the fit, the case file's value kept");
      continue;
    }
    double* field = CaseCoefficientField(spec, k);
    const std::string unit = p.unit.empty() || p.unit == "1" ? "" : " " + p.unit;  // no "1" after a drag coefficient
    lines.push_back(name + ": " + FormatNumber(*field) + " -> " + FormatNumber(p.value) + unit + " (fitted)");
    *field = p.value;
    ++applied;
  }
  if (applied == 0) {
    std::string seen;
    for (const std::string& g : groups_seen) seen += (seen.empty() ? "'" : ", '") + g + "'";
    throw InputError(fit.path + ": no fitted coefficient for " + spec->source_path + ": the fit's groups are " +
                     (seen.empty() ? "none" : seen) + "; this case's cable group is '" + cable_group + "'" +
                     (has_sphere ? std::string(" and its sphere is in none of them") : std::string("")) +
                     " (name the group with --cable-group or --sphere-group)");
  }
  spec->inputs.push_back({"coefficients", fit.path, Sha256Hex(ReadInputFile(fit.path, "fit.json"))});
  return lines;
}

}  // namespace cablefit
