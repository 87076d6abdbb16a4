// The uniform signal's check (see uniform_signal.h).
#include "reports/uniform_signal.h"

#include <cmath>

#include "src/error.h"

namespace cablefit {
namespace {

std::string Number(double x) { return FormatNumber(x, 10); }

}  // namespace

void CheckUniformSignal(const UniformSignal& s, const std::string& what) {
  if (s.value.empty()) throw InputError(what + ": the signal is empty");
  if (!std::isfinite(s.t0)) throw InputError(what + ": start time t0 = " + Number(s.t0) + " is not finite");
  if (!(s.dt > 0) || !std::isfinite(s.dt))
    throw InputError(what + ": sample interval dt = " + Number(s.dt) + " must be positive and finite");
  for (size_t i = 0; i < s.value.size(); ++i)
    if (!std::isfinite(s.value[i]))
      throw InputError(what + ": value[" + std::to_string(i) + "] at t = " + Number(s.Time(i)) + " is " +
                       Number(s.value[i]) + " (not finite)");
}

}  // namespace cablefit
