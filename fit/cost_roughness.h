// The roughness of a fit's cost: how far it moves under changes of the parameters much too
// small to matter. A model that amplifies round-off (a mooring chain's slack phase,
// docs/mooring.md) has a cost that is smooth on the scale of the parameters' uncertainty
// but rough below it; no step whose predicted gain is below that roughness can be told
// from noise, and a solver that keeps trying rejects step after step. The roughness
// watcher (fit/solver_callbacks.h) stops a solve there.
//
//   epsilon = max over free parameters i of |C(u + d e_i) + C(u - d e_i) - 2 C(u)| / 2,
//
// u the solver's scaled variables (of order 1, fit/fit_problem.h), d = kRoughnessProbe;
// at a bound, the same second difference through u, u + d, u + 2d on the inside. The
// second difference cancels the cost's slope: a smooth cost gives C'' d^2 ~ 1e-12 C'',
// a rough one the size of its roughness.
#pragma once

#include <vector>

#include "fit/experiment.h"
#include "fit/fit_problem.h"

namespace cablefit {

inline constexpr double kRoughnessProbe = 1e-6;

// Whether any experiment's Jacobian is by central differences: the experiments whose
// author says the model is rough below some scale, for which a fit measures epsilon.
bool UsesCentralDifferences(const std::vector<Experiment>& experiments);

// epsilon at fit's current values (built), 2 residual evaluations per free parameter; NaN
// if the cost cannot be evaluated at the current values. The values are restored.
double MeasureCostRoughness(FitProblem& fit, int num_threads);

}  // namespace cablefit
