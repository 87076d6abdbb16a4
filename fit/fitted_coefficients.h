// A fit's coefficients applied to a case for a prediction (`cablefit simulate CASE
// --coefficients FIT`, issue 12): each free, identifiable parameter of the fit.json replaces
// the case file's value of its coefficient where its group is the case's:
//   - EA, Cn, Ct, Cm by the cable group: `cable_group` if given, else the group a fit gives a
//     cable by default, its diameter and mass per length ("cable d=2.2 mm, 81.8 g/m");
//   - CD, CLm by the sphere group: `sphere_group` if given, else the default sphere group
//     of an experiment in the fit whose case file is this case file (the same load).
// Fixed and unidentifiable parameters are not applied (they are the fitted case's own
// values, not estimates), nor are time shifts. What was applied and what was left is
// returned for the summary; a fit with nothing for this case is an InputError that lists
// the fit's groups and the case's.
#pragma once

#include <string>
#include <vector>

#include "fit/fit_json.h"
#include "src/case_spec.h"

namespace cablefit {

struct CoefficientGroups {
  std::string cable_group;   // empty: the default (DefaultCableGroup)
  std::string sphere_group;  // empty: by the case file's path (above)
};

// The cable group a fit gives a cable whose experiment file names none.
std::string DefaultCableGroup(const CableSpec& cable);

// Replaces the matched coefficients in *spec and records the fit.json as an input
// ("coefficients", its path and SHA-256). Returns one line per parameter considered, e.g.
// "Cn [cable d=2.2 mm, 81.8 g/m]: 2.5 -> 2.31 (fitted)" or "CD [sphere of x]: not this case's group".
std::vector<std::string> ApplyFittedCoefficients(const FitRecord& fit, const CoefficientGroups& groups,
                                                 CaseSpec* spec);

}  // namespace cablefit
