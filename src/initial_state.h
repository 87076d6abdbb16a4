// The state at t = 0 (case section [initial]): a static equilibrium (free, with the sphere
// pinned at a point, or with its x held by a horizontal force) or a straight line at rest,
// all with velocities zero. A stretched initial length (winch.length_reference =
// "stretched") is met by adjusting the unstretched length lambda0 until the initial shape's
// stretched length lambda0 sum_j w_j e_j equals it.
#pragma once

#include <string>
#include <vector>

#include "src/cable_system.h"
#include "src/spectral_mesh.h"
#include "src/ode.h"

namespace cablefit {

struct InitialState {
  VectorX<double> y;
  double lambda0 = 0.0;  // unstretched length at t = 0
  Vec2 holding_force_N = {0.0, 0.0};  // pinned/held starts: the force released at t = 0
  int newton_iterations = 0;
  std::vector<std::string> warnings;
};

// Throws InputError for an impossible request (naming the key), NumericalError if the
// static solver fails.
InitialState MakeInitialState(const CaseSpec& spec, const CableSystem& system, const SpectralMesh& mesh);

}  // namespace cablefit

namespace cablefit {

// d y0 / d(EA, Cn, Ct, Cm, CD, CLm, friction): how the initial state moves with the
// coefficients, so that derivatives of a simulation include its start. Static starts by
// the implicit function theorem on the static equations A(y0, c) = 0: dy0/dc =
// -(dA/dy)^-1 dA/dc, with both Jacobians exact (forward-mode AutoDiff); a straight line
// pre-stretched to a given tension moves with EA through its stretch. Columns in that
// order; size() x kNumCoefficients (the friction column is 0: at rest the floor holds no
// friction).
// Throws InputError for a stretched initial length (lambda0 itself would depend on EA:
// not supported).
Eigen::MatrixXd InitialStateSensitivity(const CaseSpec& spec, const CableSystem& system,
                                        const SpectralMesh& mesh, const InitialState& state);

}  // namespace cablefit
