// A double as a JSON value, null where it is not finite: JSON has no NaN or infinity, and
// fit.json, the campaign's task results and its merge all say "not given" that way.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace cablefit {

inline nlohmann::json JsonNumber(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace cablefit
