// Parameters, groups, start values and bounds of a joint fit (see parameter_layout.h).
#include "fit/parameter_layout.h"

#include "fit/fitted_coefficients.h"

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "fit/coefficient_table.h"
#include "src/error.h"

namespace cablefit {

double TypicalScale(const std::string& /*coefficient*/, double start) {
  return std::fabs(start) > 0 ? std::fabs(start) : 0.01;
}

std::string CableGroup(const Experiment& e) {
  return e.cable_group.empty() ? DefaultCableGroup(e.spec.cable) : e.cable_group;
}

std::string SphereGroup(const Experiment& e) {
  return e.sphere_group.empty() ? "sphere of " + e.name : e.sphere_group;
}

double CoefficientOf(const CaseSpec& spec, int k) { return CaseCoefficients(spec)[k]; }


Layout MakeLayout(const std::vector<Experiment>& experiments, const FitSettings& settings) {
  Layout layout;
  std::map<std::pair<int, std::string>, int> index;
  // Friction parameters laid out by an experiment without a floor, and the warning that
  // said so: the first experiment of the cable group with a floor takes them over.
  std::map<int, std::string> floorless;
  for (const Experiment& e : experiments) {
    std::vector<int> blocks;
    for (int k = 0; k < kNumCoefficients; ++k) {
      const std::string group = kCoefficients[k].sphere ? SphereGroup(e) : CableGroup(e);
      const auto key = std::make_pair(k, group);
      const double start = CoefficientOf(e.spec, k);
      auto it = index.find(key);
      if (it == index.end()) {
        Parameter p;
        p.coefficient = kCoefficientNames[k];
        p.group = group;
        p.unit = kCoefficients[k].unit;
        p.start = start;
        // A sphere coefficient of an experiment without a sphere, and friction without a
        // floor, have nothing to act on.
        const bool no_sphere = kCoefficients[k].sphere && e.spec.end0 != EndKind::kSphere;
        const bool no_floor = k == kFrictionIndex && !e.spec.seabed.present;
        p.free = settings.free[k] && !no_sphere && !no_floor;
        std::string held;
        if (settings.free[k] && (no_sphere || no_floor)) {
          held = std::string(kCoefficientNames[k]) + " [" + group + "]: " + e.name +
                 (no_sphere ? " has an anchored end and no sphere" : " has no seabed") + ": held at 0, not fitted";
          layout.warnings.push_back(held);
        }
        p.bounds = settings.bounds[k];
        it = index.emplace(key, static_cast<int>(layout.parameters.size())).first;
        if (no_floor) floorless[it->second] = held;
        layout.parameters.push_back(p);
      } else if (k == kFrictionIndex && !e.spec.seabed.present) {
        // No floor here: its friction acts on nothing, whatever the others start it at.
      } else if (k == kFrictionIndex && floorless.count(it->second)) {
        // The first experiment of the group with a floor: its friction, free if asked.
        Parameter& p = layout.parameters[it->second];
        p.start = start;
        p.free = settings.free[k];
        const std::string held = floorless[it->second];
        if (!held.empty()) std::erase(layout.warnings, held);
        floorless.erase(it->second);
      } else if (layout.parameters[it->second].start != start) {
        layout.warnings.push_back(std::string(kCoefficientNames[k]) + " [" + group + "]: the experiments' case files start it at " +
                                  FormatNumber(layout.parameters[it->second].start) + " and " + FormatNumber(start) + "; using " +
                                  FormatNumber(layout.parameters[it->second].start));
      }
      layout.parameters[it->second].experiments.push_back(e.name);
      blocks.push_back(it->second);
    }
    // One shift per clock (HistoryClocks): "time_shift [experiment]" for the experiment's,
    // "time_shift [experiment/label]" for a history's own.
    const std::vector<int> clocks = HistoryClocks(e.histories);
    for (size_t k = 0; k < e.histories.size(); ++k) {
      if (clocks[k] != static_cast<int>(blocks.size()) - kNumCoefficients) continue;  // a clock already laid out
      const MeasuredHistory& h = e.histories[k];
      Parameter p;
      p.coefficient = "time_shift";
      p.group = h.shared_clock ? e.name : e.name + "/" + h.label;
      p.unit = "s";
      p.start = h.time_shift_s;
      p.free = h.fit_time_shift;
      p.bounds = {h.ShiftLower(), h.ShiftUpper()};
      p.experiments = {e.name};
      blocks.push_back(static_cast<int>(layout.parameters.size()));
      layout.parameters.push_back(p);
    }
    layout.blocks.push_back(blocks);
  }
  // Bounds: physical defaults, then validation of what the user gave.
  for (Parameter& p : layout.parameters) {
    if (p.coefficient != "time_shift") {
      if (!IsGiven(p.bounds.lower)) p.bounds.lower = p.coefficient == "EA" ? 1e-3 * p.start : 0.0;
      if (!(p.bounds.lower >= 0.0))
        throw InputError("bounds of " + p.Name() + ": lower bound " + FormatNumber(p.bounds.lower) + " is negative (unphysical)");
    }
    if (IsGiven(p.bounds.upper) && !(p.bounds.lower < p.bounds.upper))
      throw InputError("bounds of " + p.Name() + ": lower " + FormatNumber(p.bounds.lower) + " is not below upper " + FormatNumber(p.bounds.upper));
    if (p.free && (p.start < p.bounds.lower || (IsGiven(p.bounds.upper) && p.start > p.bounds.upper)))
      throw InputError(p.Name() + ": start value " + FormatNumber(p.start) + " is outside its bounds [" + FormatNumber(p.bounds.lower) + ", " +
                       (IsGiven(p.bounds.upper) ? FormatNumber(p.bounds.upper) : std::string("inf")) + "]");
  }
  if (layout.FreeCount() == 0) {
    // Say why where a named one could not be freed (no sphere, no floor).
    std::string why;
    for (const std::string& w : layout.warnings) why += "; " + w;
    throw InputError("fit: no free parameter (free them with --free, e.g. --free Cn,CD)" + why);
  }
  return layout;
}

}  // namespace cablefit
