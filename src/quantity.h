// What a measured history or a model sample is: a scalar channel of the simulation.
// Tensions are effective tensions at a cable end (at the water surface, as in the Ward
// tests, effective and wall tension agree); the "sphere" quantities are those of the
// s = 0 end's node (the anchor's for an anchored line: its tension, a fixed position).
#pragma once

namespace cablefit {

enum class Quantity {
  kTopTension,     // at the prescribed end s = lambda (winch, ship, or anchor pin)
  kSphereTension,  // at the s = 0 end
  kSphereX,        // s = 0 end position, m
  kSphereY,
  kSphereVx,       // s = 0 end velocity, m/s
  kSphereVy,
};

}  // namespace cablefit
