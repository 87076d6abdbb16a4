// Text helpers shared by the report's renderings (report.cc, report_overview.cc): HTML
// escaping and the numbers as the tables print them.
#pragma once

#include <cmath>
#include <string>

#include "src/error.h"

namespace cablefit::report_text {

inline std::string Escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// `digits` significant digits; "-" for a value not given (NaN, infinite).
inline std::string Num(double x, int digits = 4) { return std::isfinite(x) ? FormatNumber(x, digits) : "-"; }

// " (N)" after a name, nothing for a dimensionless quantity (unit "1" or none).
inline std::string UnitSuffix(const std::string& unit) { return unit.empty() || unit == "1" ? "" : " (" + unit + ")"; }

}  // namespace cablefit::report_text
