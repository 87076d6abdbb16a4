// The identifiability pre-check (see identifiability_check.h).
#include "fit/identifiability_check.h"

#include <cmath>
#include <cstdio>

#include "fit/fit_problem.h"
#include "fit/parameter_layout.h"
#include "fit/sigma_estimate.h"
#include "fit/uncertainty.h"
#include "src/error.h"

namespace cablefit {

std::string DeterminationVerdict(const PlannedParameter& p) {
  if (p.at_bound) return "starts on its bound: not judged (start it inside its bounds)";
  if (!p.identifiable || !IsGiven(p.std_error)) return "not determined by these data";
  if (!IsGiven(p.relative)) return "determined to +- " + FormatNumber(p.std_error, 3) + " " + p.unit;
  const double percent = 100 * p.relative;
  char whole[32];
  std::snprintf(whole, sizeof whole, "%.0f", percent);  // 1709%, not 1.71e+03%
  const std::string pm = " (+- " + (percent >= 100 ? std::string(whole) : FormatNumber(percent, 2)) + "%)";
  if (p.relative <= 0.10) return "well determined" + pm;
  if (p.relative <= 0.50) return "roughly determined" + pm;
  return "poorly determined" + pm;
}

IdentifiabilityCheck CheckIdentifiability(const std::vector<Experiment>& experiments_in, const FitSettings& settings) {
  if (experiments_in.empty()) throw InputError("check: no experiment given");
  const std::vector<Experiment> experiments = ExperimentsAsFitted(experiments_in, settings);
  const Layout layout = MakeLayout(experiments, settings);
  IdentifiabilityCheck check;
  check.warnings = layout.warnings;
  const HistorySigmas sigmas = StartingSigmas(experiments, layout);
  // A sigma taken as 1% of a range sets the errors' scale: a verdict then holds only at it.
  bool assumed = false;
  for (const std::vector<bool>& estimated : sigmas.estimated)
    for (bool e : estimated) assumed = assumed || e;
  for (size_t e = 0; e < experiments.size(); ++e)
    for (size_t h = 0; h < experiments[e].histories.size(); ++h)
      if (sigmas.estimated[e][h])
        check.notes.push_back(experiments[e].name + "/" + experiments[e].histories[h].label +
                              ": no sigma given; taken as 1% of its range, " + FormatNumber(sigmas.sigma[e][h], 3) + " " +
                              SiUnit(experiments[e].histories[h].quantity) +
                              " (give the record's noise for figures that mean something)");
  FitProblem fit(experiments, layout, settings);
  fit.Build(sigmas.sigma);
  const Uncertainty u =
      EstimateUncertainty(fit, std::vector<bool>(layout.parameters.size(), false), std::max(1, settings.threads), sigmas,
                          &check.warnings);
  for (size_t i = 0; i < layout.parameters.size(); ++i) {
    const Parameter& p = layout.parameters[i];
    if (!p.free) continue;
    PlannedParameter planned;
    planned.name = p.Name();
    planned.coefficient = p.coefficient;
    planned.unit = p.unit;
    planned.start = fit.Physical(i);
    planned.identifiable = u.identifiable[i];
    planned.at_bound = u.at_bound[i];
    planned.std_error = u.std_error[i];
    if (IsGiven(planned.std_error) && p.coefficient != "time_shift" && planned.start != 0.0)
      planned.relative = planned.std_error / std::fabs(planned.start);
    planned.verdict = DeterminationVerdict(planned);
    if (assumed && planned.identifiable && !planned.at_bound && IsGiven(planned.std_error))
      planned.verdict += ", at the assumed sigma";
    check.parameters.push_back(planned);
  }
  return check;
}

std::string FormatIdentifiabilityCheck(const IdentifiabilityCheck& check) {
  std::string out = "what the data can determine, from the sensitivities at the start values:\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-50s %5s %12s %12s  %s\n", "parameter", "unit", "start", "std error", "verdict");
  out += line;
  for (const PlannedParameter& p : check.parameters) {
    std::snprintf(line, sizeof line, "%-50s %5s %12s %12s  %s\n", p.name.c_str(), p.unit.c_str(),
                  FormatNumber(p.start).c_str(), IsGiven(p.std_error) ? FormatNumber(p.std_error, 4).c_str() : "-",
                  p.verdict.c_str());
    out += line;
  }
  for (const std::string& n : check.notes) out += "note: " + n + "\n";
  for (const std::string& w : check.warnings) out += "warning: " + w + "\n";
  out += "(a linearisation at the case files' values: a guide for planning a test, not a fit's result)\n";
  return out;
}

}  // namespace cablefit
