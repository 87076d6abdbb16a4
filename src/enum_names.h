// The spellings of the enums that are named in more than one place (the integrators, the
// measured quantities, the Ct and added-mass conventions, a cable's construction), one
// table each: readers parse with it (TomlSection::Enum, the command line, fit.json),
// writers and messages name values with it, and messages list the spellings in its order.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "src/case_spec.h"
#include "src/quantity.h"

namespace cablefit {

// Every spelling is a string literal, so that NameOf can hand out a C string.
template <typename E, std::size_t N>
using EnumNames = std::array<std::pair<std::string_view, E>, N>;

inline constexpr EnumNames<IntegratorKind, 4> kIntegratorNames = {{
    {"rk4", IntegratorKind::kRk4},
    {"bs3", IntegratorKind::kBs3},
    {"abm4", IntegratorKind::kAbm4},
    {"sdirk3", IntegratorKind::kSdirk3},
}};

inline constexpr EnumNames<Quantity, 6> kQuantityNames = {{
    {"top_tension", Quantity::kTopTension},
    {"sphere_tension", Quantity::kSphereTension},
    {"sphere_x", Quantity::kSphereX},
    {"sphere_y", Quantity::kSphereY},
    {"sphere_vx", Quantity::kSphereVx},
    {"sphere_vy", Quantity::kSphereVy},
}};

// Ct per pi d (cablefit's own) or per d: case files and handbook entries say which.
inline constexpr EnumNames<CtConvention, 2> kCtConventionNames = {{
    {"surface_area", CtConvention::kSurfaceArea},
    {"diameter", CtConvention::kDiameter},
}};

// The area a cable's Cm refers to: case files and handbook entries say which.
inline constexpr EnumNames<AddedMassArea, 2> kAddedMassAreaNames = {{
    {"displaced", AddedMassArea::kDisplaced},
    {"diameter", AddedMassArea::kDiameterDisc},
}};

// What a cable is made as: case files say, handbook entries say which they apply to.
// How a run starts (docs/case-format.md [initial]).
inline constexpr EnumNames<InitialKind, 4> kInitialKindNames = {{
    {"static", InitialKind::kStatic},
    {"pinned_static", InitialKind::kPinnedStatic},
    {"held_static", InitialKind::kHeldStatic},
    {"straight", InitialKind::kStraight},
}};

// The ramp shapes of the winch and of a towed top (src/schedules.h).
inline constexpr EnumNames<RampShape, 3> kRampShapeNames = {{
    {"cosine", RampShape::kCosine},
    {"smoothstep", RampShape::kSmoothStep},
    {"linear", RampShape::kLinear},
}};

inline constexpr EnumNames<CableConstruction, 3> kCableConstructionNames = {{
    {"round", CableConstruction::kRound},
    {"studless_chain", CableConstruction::kStudlessChain},
    {"studlink_chain", CableConstruction::kStudlinkChain},
}};

// The spelling of `value`, or `unknown` for a value outside the table (cast from an int).
template <typename E, std::size_t N>
constexpr const char* NameOf(const EnumNames<E, N>& names, E value, const char* unknown = "?") {
  for (const auto& [name, kind] : names)
    if (kind == value) return name.data();
  return unknown;
}

// The value spelt `text`, or none.
template <typename E, std::size_t N>
constexpr std::optional<E> ParseName(const EnumNames<E, N>& names, std::string_view text) {
  for (const auto& [name, kind] : names)
    if (name == text) return kind;
  return std::nullopt;
}

// The spellings in table order (for CLI11's IsMember).
template <typename E, std::size_t N>
std::vector<std::string> Spellings(const EnumNames<E, N>& names) {
  std::vector<std::string> out;
  for (const auto& entry : names) out.emplace_back(entry.first);
  return out;
}

}  // namespace cablefit
