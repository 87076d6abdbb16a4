// See reports/handbook_comparison.h.
#include "reports/handbook_comparison.h"

#include <cmath>
#include <numbers>
#include <string>

#include "src/enum_names.h"
#include "src/error.h"

namespace cablefit {
namespace {

HandbookCoefficient HandbookKind(const std::string& coefficient, bool* known) {
  *known = true;
  if (coefficient == "Cn") return HandbookCoefficient::kCn;
  if (coefficient == "Ct") return HandbookCoefficient::kCt;
  if (coefficient == "Cm") return HandbookCoefficient::kCm;
  if (coefficient == "CD") return HandbookCoefficient::kCD;
  if (coefficient == "CLm") return HandbookCoefficient::kCLm;
  *known = false;
  return HandbookCoefficient::kCn;
}

}  // namespace

std::vector<HandbookComparison> CompareWithHandbook(const Handbook& handbook, const std::string& coefficient,
                                                    const std::vector<ReynoldsRange>& reynolds,
                                                    const CableConventions& cable) {
  bool known = false;
  const HandbookCoefficient kind = HandbookKind(coefficient, &known);
  std::vector<HandbookComparison> out;
  if (!known) return out;
  double re = std::nan("");
  for (const ReynoldsRange& r : reynolds)
    if ((kind == HandbookCoefficient::kCD && r.what == "sphere") || (kind == HandbookCoefficient::kCn && r.what == "cable normal"))
      re = r.typical;
  for (const HandbookEntry* entry : EntriesFor(handbook, kind)) {
    // Entries made in code may leave the defaults empty.
    const std::string construction = entry->construction.empty() ? "round" : entry->construction;
    const std::string added_mass_area = entry->added_mass_area.empty() ? "displaced" : entry->added_mass_area;
    if (entry->body == "cable" && construction != cable.construction) continue;
    if (entry->body == "cable" && std::isfinite(entry->cable_diameter_m) &&
        !(std::fabs(cable.diameter_m - entry->cable_diameter_m) <= 0.01 * entry->cable_diameter_m))
      continue;  // found for another test cable
    HandbookComparison c;
    c.source = entry->name;
    c.citation = entry->citation;
    c.note = entry->note;
    if (entry->kind == "correlation") {
      if (!std::isfinite(re) || !(re > 0)) {
        // Say so rather than drop it: e.g. a vertical line has no normal flow.
        c.reynolds = c.value = c.low = c.high = std::nan("");
        c.note = "not evaluated: the fitted run has no Reynolds number for it (no such flow)";
        out.push_back(c);
        continue;
      }
      const HandbookValue v = EvaluateEntry(*entry, re);
      c.reynolds = re;
      c.value = c.low = c.high = v.value;
      c.outside_range = v.outside_range;
    } else {
      const HandbookValue v = EvaluateEntry(*entry, std::isfinite(re) && re > 0 ? re : 1.0);
      c.reynolds = std::nan("");  // constants and ranges hold at any Re
      c.value = v.value;
      c.low = entry->kind == "range" ? entry->low : v.value;
      c.high = entry->kind == "range" ? entry->high : v.value;
    }
    // cablefit's Ct is per pi d (surface area): a value per d is divided by pi.
    if (kind == HandbookCoefficient::kCt &&
        ParseName(kCtConventionNames, entry->convention) == CtConvention::kDiameter) {
      c.value /= std::numbers::pi;
      c.low /= std::numbers::pi;
      c.high /= std::numbers::pi;
      c.source += " (per d, divided by pi)";
    }
    if (kind == HandbookCoefficient::kCm && added_mass_area != cable.added_mass_area) {
      const auto area = [&](const std::string& on) {
        return on == "diameter" ? cable.disc_area_m2 : cable.displaced_area_m2;
      };
      const double factor = area(added_mass_area) / area(cable.added_mass_area);
      if (std::isfinite(factor) && factor > 0) {
        c.value *= factor;
        c.low *= factor;
        c.high *= factor;
        // The same area (a round cable's displaced area is its disc) needs no word.
        if (std::fabs(factor - 1.0) > 1e-12)
          c.source += std::string(" (on the ") + (added_mass_area == "diameter" ? "disc of d" : "displaced area") +
                      ", times " + FormatNumber(factor, 3) + " for this case's " +
                      (cable.added_mass_area == "diameter" ? "disc of d" : "displaced area") + ")";
      } else {
        c.value = c.low = c.high = std::nan("");
        c.note = "not converted: the case's added-mass areas are not known";
      }
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace cablefit
