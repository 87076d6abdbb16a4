// A numeric-difference Jacobian for an ExperimentCost, for cross-checks and the fit
// benchmark only (FitSettings::numeric_jacobian; `cablefit fit --numeric-jacobian`): the
// fit's own Jacobians are exact (Jets through the simulation, fit/experiment_cost.h).
//
// The residual-only evaluation of the ExperimentCost is wrapped in a
// ceres::DynamicNumericDiffCostFunction with central differences: the same residuals and
// parameter blocks (all of size 1: the seven coefficients, then one time shift per history),
// 2 extra simulations per free parameter block and Jacobian evaluation.
#pragma once

#include <ceres/ceres.h>

#include "fit/experiment_cost.h"

namespace cablefit {

// The central-difference step relative to the parameter's magnitude, h = 1e-3 |x| (Ceres
// uses sqrt(machine epsilon) = 1.5e-8 absolute for x = 0, e.g. Ct starting at 0). Ceres's
// default 1e-6 suits residuals exact to machine precision. Ours carry an error that jumps
// with the parameters where the scheme decides something (SDIRK3 stops its Newton
// iterations at a fraction of its tolerance; explicit steps that follow the state, which
// Fit() freezes) and that the undamped axial ringing amplifies; central differences err
// by ~(that error) / h, against a truncation error ~(h k)^2 / 6, k the parameter's
// relative nonlinearity (for EA, which moves the phase of the ringing, k ~ omega t).
// Measured on the seven bundled experiments at their start values, explicit steps frozen
// as Fit() does (max |J_numeric - J_exact| / max |J_exact| per column, relative steps
// 1e-2 .. 1e-7): the SDIRK3 nylon buoys are best at 1e-3 (EA, Cn, CD, CLm <= 2e-3, Cm
// 5e-3; at 1e-6 they err by 1e-2 (EA, CD) to 0.4 (Cm)), the smooth explicit runs at 1e-4
// .. 1e-5, where 1e-3 still gives <= 1e-3 (EA, by truncation). So 1e-3 for all. A column
// the data barely see (the buoys' Ct) errs by several percent at every step.
inline constexpr double kNumericJacobianRelativeStep = 1e-3;

// A cost function with the residuals and parameter blocks of *cost and their Jacobians by
// central differences of cost->Evaluate(parameters, residuals, nullptr). Takes ownership
// of cost, which stays valid (for last_error(), offset(), residual-only Evaluate()) as
// long as the returned cost function exists.
ceres::CostFunction* MakeNumericExperimentCost(ExperimentCost* cost,
                                               double relative_step = kNumericJacobianRelativeStep);

}  // namespace cablefit
