// The checks of a CaseSpec's values, in one place for every producer of a spec (issue 11):
//   - each number's range (the table in case_checks.cc: key, range, when it applies);
//   - the numerics' limits: the mesh's size, numerics.step_s and output.sample_interval_s
//     within numerics.duration_s.
// The case reader reads each number in the range CaseNumberRange gives its key, so the
// message points at its line before anything is derived from it, and it runs
// FindNumericsProblem once the numerics are read. An experiment file's [numerics] and the
// command line's overrides run FindNumericsProblem on the spec they changed, and each names
// the problem's key where its own value came from. MakeCableSystem runs
// FindValueProblem on every spec it is given, whether it was read, edited or built in code.
// Checks that need a derived quantity stay where it is derived: the sphere's mass from its
// weight in water and the fibres' area in the reader, law P's static load and the winch's
// reel-in in MakeCableSystem, the initial shape's geometry in MakeInitialState.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/case_spec.h"
#include "src/value_range.h"

namespace cablefit {

struct SpecProblem {
  // The keys the problem involves, as in a case file ("numerics.step_s"), the one at fault
  // first; a reader points at the first of them that its file gave.
  std::vector<std::string> keys;
  std::string value;    // the first key's value, as FormatDouble writes it (exactly)
  std::string message;  // what is wrong: "must be a positive number of metres"
};

// The range of a case file's number `key` ("cable.diameter_m"). A key without a rule is a
// programming error (std::logic_error): every number the reader reads has one.
ValueRange CaseNumberRange(std::string_view key);

// The first number, in file order, outside its range, of the keys that apply to the
// spec's kinds (a [sphere], a ramp winch, ...) and that bind every spec: not the rules on
// what a file may say that code may go beyond (a schedule starting before t = 0, a drag
// coefficient a fit's differences step just below 0; the table in case_checks.cc).
std::optional<SpecProblem> FindValueProblem(const CaseSpec& spec);

// The numerics' limits: nodes, elements and degree each in range and the mesh at most
// kMaxMeshNodes nodes; step_s (if given) and output.sample_interval_s at most duration_s.
std::optional<SpecProblem> FindNumericsProblem(const CaseSpec& spec);

// "<key> = <value>: <message>", the problem as a message without a place.
std::string Describe(const SpecProblem& problem);

}  // namespace cablefit
