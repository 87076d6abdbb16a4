// Case files: the TOML description of one cable system and one simulation
// (docs/case-format.md), read into a validated cablefit::CaseSpec.
//
// Every user mistake (syntax, wrong type, out-of-range value, unknown or missing key,
// inconsistent table) becomes an InputError whose message names the file, the line and
// column, the key and the offending value:
//   data/cases/x.toml:12:1: cable.EA_N = -9: must be a positive number of newtons
// Checks that need the simulation itself (e.g. reeling in more cable than exists) are
// made where the simulation runs, not here.
#pragma once

#include <initializer_list>
#include <string>

#include "src/case_spec.h"

namespace cablefit {

// Reads and validates the case file at `path`. Tabulated schedules may live in CSV files
// named relative to the case file. Throws InputError.
CaseSpec ReadCaseFile(const std::string& path);

// Same, from the text of a case file; `source_name` stands for the path in messages and
// CaseSpec::source_path, and its directory anchors relative CSV paths. Throws InputError.
CaseSpec ParseCaseText(const std::string& text, const std::string& source_name);

class TomlSection;
struct SpecProblem;

// Throws `problem` (src/case_checks.h) as an InputError at the first of its keys that one of
// `sections` holds, `note` after its message; returns if none holds any of them. A
// section's keys are "<its name>.<key>".
void FailAtKey(const SpecProblem& problem, std::initializer_list<const TomlSection*> sections,
               const std::string& note = "");

// The mesh keys of a [numerics] table (case or experiment file): nodes = N (one element of
// degree N - 1), or elements = K and degree = p; not both. Throws InputError at the key for
// a value that is not an integer in its range; the mesh's total size is
// FindNumericsProblem's (src/case_checks.h), which the callers run once the numerics are read.
void ReadMesh(const TomlSection& numerics_section, NumericsSpec* numerics);

}  // namespace cablefit
