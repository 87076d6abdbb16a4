// The scaled Ceres problem of a joint fit (see fit_problem.h).
#include "fit/fit_problem.h"

#include "fit/numeric_experiment_cost.h"

namespace cablefit {

FitProblem::FitProblem(const std::vector<Experiment>& experiments, const Layout& layout,
                       const FitSettings& settings)
    : experiments_(experiments),
      layout_(layout),
      numeric_jacobian_(settings.numeric_jacobian),
      // Threads beyond one per experiment go to splitting each Jacobian's directions in
      // two (the Jacobian is the same either way, so results do not depend on the thread
      // count).
      parallel_directions_(settings.threads >= 2 * static_cast<int>(experiments.size())),
      spare_threads_(settings.spare_threads) {
  for (const Parameter& p : layout_.parameters) {
    scale_.push_back(TypicalScale(p.coefficient, p.start));
    values_.push_back(p.start / scale_.back());
  }
}

void FitProblem::Build(const std::vector<std::vector<double>>& sigma) {
  problem_ = std::make_unique<ceres::Problem>();
  costs_.clear();
  problem_costs_.clear();
  for (std::size_t e = 0; e < experiments_.size(); ++e) {
    std::vector<double> block_scales;
    for (int b : layout_.blocks[e]) block_scales.push_back(scale_[b]);
    auto* cost = new ExperimentCost(experiments_[e], sigma[e], block_scales, parallel_directions_, spare_threads_);
    costs_.push_back(cost);  // with numeric Jacobians, owned by the wrapper (as long as the problem)
    problem_costs_.push_back(numeric_jacobian_ ? MakeNumericExperimentCost(cost) : cost);
    problem_->AddResidualBlock(problem_costs_.back(), nullptr, Blocks(e));
  }
  for (std::size_t i = 0; i < layout_.parameters.size(); ++i) {
    const Parameter& p = layout_.parameters[i];
    if (!problem_->HasParameterBlock(&values_[i])) continue;
    if (!p.free) {
      problem_->SetParameterBlockConstant(&values_[i]);
      continue;
    }
    problem_->SetParameterLowerBound(&values_[i], 0, ScaledBound(i, p.bounds.lower));
    if (IsGiven(p.bounds.upper))
      problem_->SetParameterUpperBound(&values_[i], 0, ScaledBound(i, p.bounds.upper));
  }
}

std::vector<int> FitProblem::FreeIndices() {
  std::vector<int> free;
  for (std::size_t i = 0; i < layout_.parameters.size(); ++i)
    if (layout_.parameters[i].free && problem_->HasParameterBlock(&values_[i]))
      free.push_back(static_cast<int>(i));
  return free;
}

std::vector<double*> FitProblem::Blocks(std::size_t e) {
  std::vector<double*> blocks;
  for (int b : layout_.blocks[e]) blocks.push_back(&values_[b]);
  return blocks;
}

std::vector<std::string> FitProblem::CostErrors() const {
  std::vector<std::string> errors;
  for (const ExperimentCost* cost : costs_)
    if (!cost->last_error().empty()) errors.push_back(cost->last_error());
  return errors;
}

}  // namespace cablefit
