// A short plain-text summary of a simulation for the terminal: tensions with their times,
// slack, the highest node, integrator work and warnings, one aligned line per quantity,
// every number with its SI unit.
#pragma once

#include <string>

#include "src/simulation.h"

namespace cablefit {

// Several lines, each ending in '\n'. Never throws on an empty result (no samples).
std::string FormatSummary(const SimulationResult& result);

}  // namespace cablefit
