// CableModel<double> (src/cable_model.h), compiled once: the simulator, statics, initial
// states, outputs and tests all link to this instantiation instead of each compiling the
// kernel, its AutoDiff Jacobian and the energy again.
#include "src/cable_model_impl.h"

namespace cablefit {

template class CableModel<double>;

}  // namespace cablefit
