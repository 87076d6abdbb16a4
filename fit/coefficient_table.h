// The seven coefficients a fit may free, in the order of src/cable_system.h's
// Coefficients<T> and of every per-coefficient array in fit/: their names (as on the
// command line, in fit.json and in messages), units, and whether they belong to the cable
// (shared by the experiments on one cable) or to the sphere at the s = 0 end.
#pragma once

#include <string>

#include "src/cable_system.h"

namespace cablefit {

struct CoefficientInfo {
  const char* name;
  const char* unit;  // "1" for a dimensionless coefficient
  bool sphere;       // a sphere coefficient (grouped per sphere), else a cable one
};

// The seabed's friction is the cable's on its floor: grouped with the cable.
inline constexpr CoefficientInfo kCoefficients[kNumCoefficients] = {
    {"EA", "N", false}, {"Cn", "1", false},  {"Ct", "1", false},       {"Cm", "1", false},
    {"CD", "1", true},  {"CLm", "1", true},  {"friction", "1", false},
};

// The seabed's friction: acts only where the case has a [seabed].
inline constexpr int kFrictionIndex = 6;

inline constexpr const char* kCoefficientNames[kNumCoefficients] = {
    kCoefficients[0].name, kCoefficients[1].name, kCoefficients[2].name, kCoefficients[3].name,
    kCoefficients[4].name, kCoefficients[5].name, kCoefficients[6].name};

// "EA, Cn, Ct, Cm, CD, CLm, friction": for messages.
inline std::string CoefficientNameList() {
  std::string list;
  for (const CoefficientInfo& c : kCoefficients) list += (list.empty() ? "" : ", ") + std::string(c.name);
  return list;
}

}  // namespace cablefit
