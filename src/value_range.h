// The ranges a number read from an input file may be required to lie in, and the words that
// say a value is outside one ("must be a positive number of metres", the unit from the key's
// SI suffix). Shared by the TOML readers (src/toml_section.h) and the case spec's checks
// (src/case_checks.h), so that one rule reads the same wherever it fires.
#pragma once

#include <string>
#include <string_view>

namespace cablefit {

enum class ValueRange {
  kFinite,       // any finite number
  kPositive,     // > 0
  kNonNegative,  // >= 0
  kFraction,     // (0, 1]
  kOpenUnit,     // (0, 1)
};

// The unit a key's suffix names, in words ("metres" for "_m"); "" for a dimensionless key.
std::string UnitWords(std::string_view key);

// What is wrong with x as the value of `key` in `range` ("must be a finite number", "must
// be a positive number of metres", ...); "" if nothing is.
std::string RangeProblem(std::string_view key, double x, ValueRange range);

}  // namespace cablefit
