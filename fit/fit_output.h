// The outputs of a fit (issue 3): DIR/fit.json — every parameter's value, standard error,
// 95% interval, start and bounds, the correlation matrix, the solver's summary, the
// per-history residuals and the warnings — and DIR/fit.h5, the fitted simulation of every
// experiment in the simulator's HDF5 layout (src/result_writer.h), one group per
// experiment. Both written atomically. JSON numbers that are not given (NaN) are null.
#pragma once

#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/fit.h"

namespace cablefit {

// Creates dir if needed and writes dir/fit.json and dir/fit.h5 (the latter by simulating
// each experiment with its fitted coefficients). Throws IoError or NumericalError.
void WriteFitOutputs(const std::string& dir, const FitResult& result, const std::vector<Experiment>& experiments,
                     const std::string& command_line);

// A short human-readable table of the parameters and warnings.
std::string FormatFitSummary(const FitResult& result);

}  // namespace cablefit
