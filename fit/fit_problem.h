// The Ceres problem of a joint fit (fit/fit.h): the solver's variables u = p / scale
// (scale from TypicalScale, fit/parameter_layout.h: the start value, or 0.01 for a start
// of 0), so that all are of order 1 and the solver's step and parameter tolerances mean
// the same for EA (1000 N) as for Ct (0.01); one residual block per experiment
// (fit/experiment_cost.h, or its numeric-difference wrapper), the fixed parameters
// constant, the free ones in their bounds (scaled like the values).
#pragma once

#include <ceres/ceres.h>

#include <cstddef>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/experiment_cost.h"
#include "fit/fit.h"
#include "fit/parameter_layout.h"

namespace cablefit {

class FitProblem {
 public:
  // The values start at the layout's start values. experiments and layout must outlive it.
  FitProblem(const std::vector<Experiment>& experiments, const Layout& layout, const FitSettings& settings);

  // A new problem with the histories' sigmas (sigma[e][h], SI) at the current values.
  void Build(const std::vector<std::vector<double>>& sigma);
  // The built problem's sigmas replaced, its costs' caches kept (the model at the optimum
  // is the same whatever the noise is taken to be).
  void SetSigmas(const std::vector<std::vector<double>>& sigma) {
    for (std::size_t e = 0; e < costs_.size(); ++e) costs_[e]->set_sigma(sigma[e]);
  }

  const std::vector<Experiment>& experiments() const { return experiments_; }
  const Layout& layout() const { return layout_; }
  ceres::Problem* problem() { return problem_.get(); }
  // The scaled variable of parameter i and its scale: p_i = scale(i) * *value(i).
  double* value(std::size_t i) { return &values_[i]; }
  double scale(std::size_t i) const { return scale_[i]; }
  double Physical(std::size_t i) const { return scale_[i] * values_[i]; }
  // A physical bound in scaled units (kNotGiven stays so).
  double ScaledBound(std::size_t i, double bound) const { return IsGiven(bound) ? bound / scale_[i] : bound; }
  // The parameters the solver varies: free, and in some residual block.
  std::vector<int> FreeIndices();
  // Experiment e's parameter blocks, in its cost's order.
  std::vector<double*> Blocks(std::size_t e);
  // Experiment e's cost, and what the problem evaluates for it (the same, or with
  // numeric Jacobians its central-difference wrapper).
  ExperimentCost* cost(std::size_t e) { return costs_[e]; }
  ceres::CostFunction* problem_cost(std::size_t e) { return problem_costs_[e]; }
  // The costs' last failed evaluations' messages, those that have one.
  std::vector<std::string> CostErrors() const;

 private:
  const std::vector<Experiment>& experiments_;
  const Layout& layout_;
  bool numeric_jacobian_ = false;
  bool parallel_directions_ = false;
  SpareThreads* spare_threads_ = nullptr;
  std::vector<double> scale_;
  std::deque<double> values_;  // stable addresses for Ceres
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<ExperimentCost*> costs_;  // owned by the problem (or by their wrappers)
  std::vector<ceres::CostFunction*> problem_costs_;
};

}  // namespace cablefit
