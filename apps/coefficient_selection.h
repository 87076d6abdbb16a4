// Which coefficients `cablefit fit` frees, from --free and --fix (issue 13):
//   --free A,B  exactly A and B are free (the others are held at the case file's values);
//   --fix A,B   A and B are held, the rest of the default set stays free;
//   neither     the default set: the experiments' own ([fit] free, docs/experiment-format.md;
//               several experiments: the union), else fit/fit.h's (EA, Cn, Ct, Cm, CD free,
//               CLm and friction fixed).
// Names are matched exactly after trimming the spaces around them ("EA, CD" is fine); an
// unknown name is a usage error that suggests the nearest coefficient ("Cd": "did you
// mean CD?").
#pragma once

#include <array>
#include <string>
#include <vector>

#include "fit/coefficient_table.h"
#include "fit/experiment.h"

namespace cablefit::app {

// The index in kCoefficientNames of `name` (trimmed), or UsageError naming `option`.
int CoefficientIndex(const std::string& name, const std::string& option);

// The free set; UsageError for an unknown name, an empty one, or a name in both lists.
std::array<bool, kNumCoefficients> SelectFreeCoefficients(const std::vector<std::string>& free,
                                                          const std::vector<std::string>& fix,
                                                          const std::array<bool, kNumCoefficients>& defaults);

}  // namespace cablefit::app
