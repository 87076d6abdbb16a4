// Value ranges and their words (see value_range.h).
#include "src/value_range.h"

#include <cmath>
#include <utility>

namespace cablefit {

std::string UnitWords(std::string_view key) {
  // Longest first where one suffix ends another ("_N_m" before "_m").
  static const std::pair<std::string_view, std::string_view> kSuffixes[] = {
      {"_Pa_per_m", "pascals per metre"},      {"_N_m", "newtons per metre"},
      {"_m2", "square metres"},
      {"_kg_m3", "kilograms per cubic metre"}, {"_kg_m", "kilograms per metre"},
      {"_m_s2", "metres per second squared"},  {"_m_s", "metres per second"},
      {"_Ns", "newton-seconds"},                {"_kg", "kilograms"},
      {"_N", "newtons"},                        {"_deg", "degrees"},
      {"_s", "seconds"},                        {"_m", "metres"}};
  for (const auto& [suffix, unit] : kSuffixes) {
    if (key.size() > suffix.size() && key.ends_with(suffix)) return std::string(unit);
  }
  return "";
}

std::string RangeProblem(std::string_view key, double x, ValueRange range) {
  if (!std::isfinite(x)) return "must be a finite number";
  switch (range) {
    case ValueRange::kFinite: return "";
    case ValueRange::kPositive: {
      if (x > 0) return "";  // the common case allocates nothing: the model checks every spec
      const std::string unit = UnitWords(key);
      return unit.empty() ? "must be positive" : "must be a positive number of " + unit;
    }
    case ValueRange::kNonNegative: return x >= 0 ? "" : "must not be negative";
    case ValueRange::kFraction: return (x > 0 && x <= 1) ? "" : "must be in (0, 1]";
    case ValueRange::kOpenUnit: return (x > 0 && x < 1) ? "" : "must be in (0, 1)";
  }
  return "";
}

}  // namespace cablefit
