// The parameters of a joint fit (fit/fit.h): one per coefficient and cable or sphere
// group, shared by the experiments of that group, then one time shift per history; their
// start values from the case files, their bounds (physical defaults: >= 0, EA > 1e-3 of its
// start), and per experiment the indices of its parameter blocks (the seven coefficients, then
// the shifts). Throws InputError for bounds that exclude the start, lower >= upper, a
// negative lower bound, or no free parameter.
#pragma once

#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/fit.h"

namespace cablefit {

struct Parameter {
  std::string coefficient, group, unit;
  std::vector<std::string> experiments;
  double start = 0.0;
  bool free = false;
  ParameterBounds bounds;
  std::string Name() const { return coefficient + " [" + group + "]"; }
};

struct Layout {
  std::vector<Parameter> parameters;
  std::vector<std::vector<int>> blocks;
  std::vector<std::string> warnings;
  int FreeCount() const {
    int free = 0;
    for (const Parameter& p : parameters) free += p.free;
    return free;
  }
};

// The scale of a parameter: its start value, or for a start of 0 (a drag assumed absent,
// a time shift) the size of a small but real one, 0.01 (drag) or 0.01 s (shift).
double TypicalScale(const std::string& coefficient, double start);

// The default groups: a cable by its diameter and mass per length, a sphere by the
// experiment's name; an experiment file's cable_group / sphere_group replaces them.
std::string CableGroup(const Experiment& e);
std::string SphereGroup(const Experiment& e);

// Coefficient k (kCoefficientNames order) as the case file gives it.
double CoefficientOf(const CaseSpec& spec, int k);

Layout MakeLayout(const std::vector<Experiment>& experiments, const FitSettings& settings);

}  // namespace cablefit
