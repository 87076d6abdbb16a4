// A validation report as plain data, and its three renderings: index.html
// (self-contained: inline SVG, inline CSS, no script, no network request), report.md and
// metrics.json (schema: docs/report-format.md). Filled by apps/ from fit outputs and
// simulations; this module only renders and writes (atomically: src/atomic_file.h).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "reports/figures.h"
#include "reports/metrics.h"
#include "reports/reynolds.h"
#include "reports/verdict.h"

namespace cablefit {

struct FileProvenance {
  std::string role;  // "experiment", "case", "data", "handbook", "fit"
  std::string path;
  std::string sha256;  // hex
};

// The model against one measured history, with the case file's and with the fitted
// coefficients (the predicted ones in a prediction).
struct HistoryReport {
  std::string label, quantity, unit, file;
  double time_shift_s = 0.0;
  size_t samples = 0;  // the data's, in the window
  bool sparse = false;  // few samples: drawn with a marker at each and a +-sigma band
  // The data's noise sigma (signal units; NaN: not known) and whether the fit estimated it
  // from its residuals (else the experiment file gave it).
  double sigma = std::numeric_limits<double>::quiet_NaN();
  bool sigma_estimated = false;
  ComparisonMetrics handbook, fitted;
  // Against Report::tolerance (reports/verdict.h), from these inputs.
  VerdictInputs handbook_verdict_inputs, fitted_verdict_inputs;
  Verdict handbook_verdict, fitted_verdict;
  std::string comparison_svg, residual_svg;  // RenderSvg output
};

struct HandbookComparison {
  std::string source;    // entry name
  std::string citation;  // entry citation
  double reynolds = 0.0;  // where it was evaluated (0 for constants)
  double value = 0.0;
  double low = 0.0, high = 0.0;  // a range entry's bounds (else equal to value)
  bool outside_range = false;
  std::string note;
};

// One fitted parameter beside its handbook values.
struct CoefficientRow {
  std::string name, coefficient, group, unit;
  bool free = false, identifiable = true;
  double start = 0.0, value = 0.0;
  double std_error = 0.0, ci95_low = 0.0, ci95_high = 0.0;  // NaN when not given
  // Allowing for the residuals' autocorrelation (fit.json std_error_autocorrelated): NaN
  // where the fit gave none. Where given, the tables show these and name the others.
  double std_error_autocorrelated = std::numeric_limits<double>::quiet_NaN();
  double ci95_autocorrelated_low = std::numeric_limits<double>::quiet_NaN();
  double ci95_autocorrelated_high = std::numeric_limits<double>::quiet_NaN();
  std::vector<HandbookComparison> handbook;
};

// The conventions of a case's cable coefficients, which the handbook comparison converts
// to and the report states beside the fitted values: Cn per d (0.5 rho Cn d |u_n| u_n), Ct
// per unit surface (0.5 rho Ct pi d |u_t| u_t), Cm on added_mass_area.
struct CableConventions {
  std::string construction = "round";       // src/enum_names.h kCableConstructionNames
  std::string added_mass_area = "displaced";  // kAddedMassAreaNames: the area Cm is on
  double diameter_m = 0.0;                  // the hydrodynamic diameter d
  double displaced_area_m2 = 0.0;           // A_b (pi d^2/4 unless the case gives it)
  double disc_area_m2 = 0.0;                // pi d^2/4
};

// "Ct per unit surface ...; Cm on the disc of d = 2.2 mm ...": for people.
std::string DescribeConventions(const CableConventions& c);

struct ExperimentReport {
  std::string name, description;
  CableConventions cable;
  // Not in the fit: simulated with its coefficients where their groups are this case's
  // (`report --predict`); coefficients_applied says which, one line each.
  bool prediction = false;
  std::vector<std::string> coefficients_applied;
  std::vector<ReynoldsRange> reynolds;  // from the fitted simulation
  std::vector<HistoryReport> histories;
  std::vector<FileProvenance> files;
};

struct FitReport {
  std::string title;  // "ward_rubber_payout_synthetic" or "3 experiments jointly"
  std::string fit_dir;
  bool converged = false;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0, wall_time_s = 0.0;
  std::string termination;
  std::vector<std::string> warnings;
  std::vector<std::string> correlation_names;
  std::vector<std::vector<double>> correlation;  // NaN where not given
  std::vector<CoefficientRow> coefficients;
  // DescribeConventions of each cable in the fit, once each: the fitted values' meaning.
  std::vector<std::string> conventions;
  std::vector<ExperimentReport> experiments;
};

struct Report {
  std::string title;
  std::string created_utc, cablefit_version, git_commit, command_line;
  double kinematic_viscosity_m2_s = 0.0, water_temperature_C = 0.0;
  double tolerance = kDefaultTolerance;  // of the verdicts (a fraction of each history's amplitude reference)
  std::vector<std::string> notes;  // shown first: fits that failed, inputs that changed
  std::vector<FitReport> fits;
  std::vector<FileProvenance> files;  // handbook and other shared inputs
};

std::string ReportHtml(const Report& report);
std::string ReportMarkdown(const Report& report);
std::string ReportJson(const Report& report);  // metrics.json

// Writes DIR/index.html, DIR/report.md and DIR/metrics.json (each atomically; DIR is
// created). Throws IoError naming the path.
void WriteReport(const std::string& dir, const Report& report);

}  // namespace cablefit
