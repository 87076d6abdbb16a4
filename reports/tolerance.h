// The verdicts' tolerance as a user writes it (report and validate --tolerance): "5%",
// "5 %" or "0.05", a fraction of each history's amplitude reference (reports/verdict.h).
// Header-only: the light cablefit executable checks its options without the reports
// library.
#pragma once

#include <cstdlib>
#include <string>

#include "src/error.h"

namespace cablefit {

// Throws InputError quoting the text for anything else, or for a value outside (0, 1)
// (the command line puts the option's name before it).
inline double ParseTolerance(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  double value = std::strtod(begin, &end);
  if (end == begin) throw InputError("'" + text + "' is not a number (give e.g. 5% or 0.05)");
  while (*end == ' ') ++end;
  if (*end == '%') {
    value /= 100.0;
    ++end;
  }
  if (*end != '\0') throw InputError("'" + text + "' has '" + std::string(end) + "' after its number (give e.g. 5% or 0.05)");
  if (!(value > 0 && value < 1))
    throw InputError("'" + text + "' is not between 0 and 100% (a share of the amplitude reference)");
  return value;
}

}  // namespace cablefit
