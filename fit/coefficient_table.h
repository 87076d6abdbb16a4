// The six coefficients a fit may free, in the order of src/cable_system.h's
// Coefficients<T> and of every per-coefficient array in fit/: their names (as on the
// command line, in fit.json and in messages), units, and whether they belong to the cable
// (shared by the experiments on one cable) or to the sphere at the s = 0 end.
#pragma once

namespace cablefit {

inline constexpr int kNumCoefficients = 6;

struct CoefficientInfo {
  const char* name;
  const char* unit;  // "1" for a dimensionless coefficient
  bool sphere;       // a sphere coefficient (grouped per sphere), else a cable one
};

inline constexpr CoefficientInfo kCoefficients[kNumCoefficients] = {
    {"EA", "N", false}, {"Cn", "1", false}, {"Ct", "1", false},
    {"Cm", "1", false}, {"CD", "1", true},  {"CLm", "1", true},
};

inline constexpr const char* kCoefficientNames[kNumCoefficients] = {
    kCoefficients[0].name, kCoefficients[1].name, kCoefficients[2].name,
    kCoefficients[3].name, kCoefficients[4].name, kCoefficients[5].name};

}  // namespace cablefit
