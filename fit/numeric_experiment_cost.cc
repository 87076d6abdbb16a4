// The central-difference wrapper of an ExperimentCost (see numeric_experiment_cost.h).
#include "fit/numeric_experiment_cost.h"

#include <memory>

namespace cablefit {
namespace {

// The residuals of an ExperimentCost as the functor DynamicNumericDiffCostFunction
// differentiates; owns the cost.
class ExperimentResiduals {
 public:
  explicit ExperimentResiduals(ExperimentCost* cost) : cost_(cost) {}
  bool operator()(double const* const* parameters, double* residuals) const {
    return cost_->Evaluate(parameters, residuals, nullptr);
  }

 private:
  std::unique_ptr<ExperimentCost> cost_;
};

}  // namespace

ceres::CostFunction* MakeNumericExperimentCost(ExperimentCost* cost, double relative_step) {
  ceres::NumericDiffOptions options;
  options.relative_step_size = relative_step;
  const int num_residuals = cost->num_residuals();
  const std::vector<int32_t> block_sizes = cost->parameter_block_sizes();
  auto* function = new ceres::DynamicNumericDiffCostFunction<ExperimentResiduals, ceres::CENTRAL>(
      new ExperimentResiduals(cost), ceres::TAKE_OWNERSHIP, options);
  for (int32_t size : block_sizes) function->AddParameterBlock(size);
  function->SetNumResiduals(num_residuals);
  return function;
}

}  // namespace cablefit
