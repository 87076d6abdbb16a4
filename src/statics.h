// Static equilibrium of the discrete cable (model.md §2, "Static solver"): Newton on the
// node accelerations A_j(P) = 0 with V = 0 and the winch at rest, the Jacobian exact by
// forward-mode differentiation of the same RHS that the dynamics use, so the static state
// is an exact equilibrium of the semi-discrete system (no start-up transient).
// Variants: free (the sphere finds its place; vertical, or a catenary in current),
// pinned (the sphere held at a point: the anchor-last start), held (the sphere's x held by
// a horizontal force, y free: the buoy-relaxation start).
#pragma once

#include <vector>

#include "src/cable_model.h"
#include "src/ode.h"
#include "src/state_layout.h"

namespace cablefit {

enum class StaticConstraint { kFree, kPinned, kHeldX };

struct StaticSolution {
  VectorX<double> y;       // the full state, velocities zero
  int iterations = 0;
  double residual = 0.0;   // max |A_j| over the free coordinates, m/s^2
  Vec2 holding_force_N = {0.0, 0.0};  // force on the sphere that keeps it pinned/held
};

// The position components of y that are unknown under the constraint (pinned and held
// constrain the sphere, node 0), as indices into y.
std::vector<int> FreeCoordinates(const StateLayout& layout, StaticConstraint constraint);

// Solves from the initial guess `guess` (a full state; the fixed sphere coordinates are
// taken from it). Throws NumericalError if Newton does not converge, naming the residual.
StaticSolution SolveStatics(const CableModel<double>& model, double t, const VectorX<double>& guess,
                            StaticConstraint constraint);

// Initial guesses. Straight line from the top towards `direction` (unit) of stretch e.
VectorX<double> StraightLineState(const CableModel<double>& model, double t, Vec2 direction,
                                  double stretch);
// A parabola from the top to the point `sphere` whose arc length is the cable's at stretch
// e, sagging in the direction of the cable's wet weight.
VectorX<double> SaggedLineState(const CableModel<double>& model, double t, Vec2 sphere, double stretch);

// A line anchored at `anchor` on the floor y = floor_y, lying along it towards the top and
// rising to the top as the inextensible catenary whose vertex is the touch-down point
// (the grounded part frictionless, tension constant). False where no such shape exists (the
// line too short to touch the floor, a top not above it, or a buoyant line).
bool GroundedLineState(const CableModel<double>& model, double t, Vec2 anchor, double floor_y, VectorX<double>* y);

}  // namespace cablefit
