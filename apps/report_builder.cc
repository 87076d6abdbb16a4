// Report assembly (apps/report_builder.h): fit.json + experiment files -> simulations with
// handbook and fitted coefficients -> metrics, Reynolds numbers, handbook values, figures.
//
// Handbook correlations are evaluated at the 50th percentile of the fitted run's
// drag-weighted Reynolds numbers (reports/reynolds.h).
#include "apps/report_builder.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "fit/coefficient_table.h"
#include "fit/experiment.h"
#include "fit/fit_json.h"
#include "fit/fitted_coefficients.h"
#include "fit/parameter_layout.h"
#include "fit/sigma_estimate.h"
#include "fit/time_shift_scan.h"
#include "src/enum_names.h"
#include "src/model_sampler.h"
#include "reports/handbook.h"
#include "reports/handbook_comparison.h"
#include "reports/record_gaps.h"
#include "reports/reynolds.h"
#include "src/error.h"
#include "src/result_writer.h"
#include "src/sha256.h"
#include "src/simulation.h"
#include "src/version.h"

namespace cablefit {

namespace {

// Samples per history on the comparison grid: fine against every feature of the tests
// (the sharpest, the buoy's release transient, lasts ~0.1 s of an 8 s record).
constexpr int kGridSamples = 4000;
// Figures draw every 4th grid point (1000 intervals on 720 points of width): the page
// stays small (a few hundred kB per history) with no visible difference.
constexpr size_t kPlotStride = 4;
// A record of at most this many samples is sparse (a digitized curve, a slow logger): drawn
// with a marker at each sample and a +-sigma band, since a line alone would hide where the
// data are and how far they can be trusted. 250 samples on a 720-point-wide figure leave
// about 3 points between markers.
constexpr size_t kSparseSamples = 250;

bool IsTension(Quantity q) { return q == Quantity::kTopTension || q == Quantity::kSphereTension; }

std::string QuantityLabel(Quantity q) {
  switch (q) {
    case Quantity::kTopTension: return "top tension (N)";
    case Quantity::kSphereTension: return "tension at the sphere (N)";
    case Quantity::kSphereX: return "sphere x (m)";
    case Quantity::kSphereY: return "sphere y (m)";
    case Quantity::kSphereVx: return "sphere vx (m/s)";
    case Quantity::kSphereVy: return "sphere vy (m/s)";
  }
  return "value";
}

// One history's comparison grid.
struct Grid {
  double t1 = 0, t2 = 0, dt = 0;
  size_t count = 0;
};

Grid GridFor(const MeasuredHistory& h) {
  Grid g;
  g.t1 = h.time_s.front();
  g.t2 = h.time_s.back();
  if (!(g.t2 > g.t1)) throw InputError(h.file + ": history '" + h.label + "' spans no time");
  g.count = kGridSamples + 1;
  g.dt = (g.t2 - g.t1) / kGridSamples;
  return g;
}

UniformSignal OnGrid(const std::vector<double>& values, size_t offset, const Grid& g) {
  UniformSignal s;
  s.t0 = g.t1;
  s.dt = g.dt;
  s.value.assign(values.begin() + static_cast<long>(offset), values.begin() + static_cast<long>(offset + g.count));
  return s;
}

// period_s: the top's harmonic period (NaN if it has none): amplitude errors are % of the
// data's range, and the lag is searched within half a period (MetricOptions::period_s
// says why) with per-cycle errors. in_steady_state: the window starts after the motion's
// ramp (a record of the periodic steady state, the Lindahl test's): no static value
// precedes it, so both signals' reference is the model's mean over the window.
MetricOptions OptionsFor(Quantity q, const UniformSignal& data, const UniformSignal& model, double sigma,
                         double period_s, bool in_steady_state, std::string* reference_name = nullptr) {
  MetricOptions o;
  // The static value before the transient, for both signals: the model's at the window's
  // start. The data's first sample would be a noisy estimate of it (a digitized point;
  // the synthetic buoy's first y sample carries noise of ~20% of its travel, enough to
  // move Sprague-Geers M by 0.25), and a common reference makes a static offset count as
  // the error it is.
  o.measured_steady = model.value.front();
  o.computed_steady = model.value.front();
  const bool periodic = std::isfinite(period_s) && period_s > 0;
  if (periodic) o.period_s = period_s;
  if (periodic && in_steady_state) {
    double mean = 0;
    for (double v : model.value) mean += v;
    o.measured_steady = o.computed_steady = mean / static_cast<double>(model.value.size());
  }
  o.noise_sigma = sigma;
  const auto [lo, hi] = std::minmax_element(data.value.begin(), data.value.end());
  const double range = *hi - *lo;
  // The paper's amplitude differences are relative to the steady tension: the data's own
  // plateau (mean of the last 10%: a payout's or reel-in's steady tension, the hanging
  // load's after an anchor-last fall), unless that is under 10% of the range (a line that
  // ends slack); kinematic histories have no such scale, so theirs are relative to the range.
  const size_t tail = std::max<size_t>(1, data.value.size() / 10);
  double plateau = 0;
  for (size_t i = data.value.size() - tail; i < data.value.size(); ++i) plateau += data.value[i];
  plateau = std::fabs(plateau / static_cast<double>(tail));
  const bool steady = IsTension(q) && plateau > 0.1 * range && !periodic;
  o.amplitude_reference = steady ? plateau : range;
  if (!(o.amplitude_reference > 0)) o.amplitude_reference = 1.0;
  if (reference_name)
    *reference_name = (steady ? "steady tension " : "data's range ") + FormatNumber(o.amplitude_reference, 3) + " " + SiUnit(q);
  return o;
}

bool IsSparse(const MeasuredHistory& data) { return data.time_s.size() <= kSparseSamples; }

Figure ComparisonFigure(const HistoryReport& h, const MeasuredHistory& data, const UniformSignal& handbook,
                        const UniformSignal& fitted, Quantity q) {
  Figure f;
  f.title = h.label;
  f.x_label = "time (s)";
  f.y_label = QuantityLabel(q);
  FigureSeries measured{"data", SeriesStyle::kData, data.time_s, data.value};
  if (h.sparse) {
    measured.markers = true;
    measured.band = h.sigma;
    measured.band_label = h.sigma_estimated ? "data ± sigma (estimated)" : "data ± sigma";
  }
  f.series.push_back(std::move(measured));
  auto series = [](const std::string& label, SeriesStyle style, const UniformSignal& s) {
    FigureSeries out{label, style, {}, {}};
    for (size_t i = 0; i < s.value.size(); i += kPlotStride) {
      out.x.push_back(s.Time(i));
      out.y.push_back(s.value[i]);
    }
    return out;
  };
  f.series.push_back(series("model, case file's coefficients", SeriesStyle::kHandbook, handbook));
  f.series.push_back(series("model, fitted coefficients", SeriesStyle::kFitted, fitted));
  return f;
}

Figure ResidualFigure(const HistoryReport& h, const UniformSignal& data, const UniformSignal& handbook,
                      const UniformSignal& fitted, Quantity q) {
  Figure f;
  f.title = h.label + ": model minus data";
  f.x_label = "time (s)";
  f.y_label = "residual " + QuantityLabel(q);
  auto residual = [&](const std::string& label, SeriesStyle style, const UniformSignal& model) {
    FigureSeries s{label, style, {}, {}};
    for (size_t i = 0; i < data.value.size(); i += kPlotStride) {
      s.x.push_back(data.Time(i));
      s.y.push_back(model.value[i] - data.value[i]);
    }
    return s;
  };
  f.series.push_back({"", SeriesStyle::kZero, {data.t0, data.End()}, {0.0, 0.0}});
  f.series.push_back(residual("case file", SeriesStyle::kHandbook, handbook));
  f.series.push_back(residual("fitted", SeriesStyle::kFitted, fitted));
  return f;
}

// Digests of the experiment's inputs as fitted (fit.json) and now; a changed file is a
// warning, since the report re-reads it.
std::vector<FileProvenance> FilesNow(const Experiment& experiment);

std::vector<FileProvenance> InputFiles(const RecordedExperiment& recorded, const Experiment& experiment,
                                       std::vector<std::string>* warnings) {
  std::vector<FileProvenance> files;
  if (recorded.files) {
    for (const RecordedInput& f : *recorded.files) {
      FileProvenance p{f.role, f.path, ""};
      if (!f.sha256) {
        warnings->push_back(experiment.name + ": " + p.path + " had no SHA-256 at the fit (it was unreadable then)");
        p.sha256 = Sha256File(p.path);
        files.push_back(p);
        continue;
      }
      p.sha256 = *f.sha256;
      std::string now;
      try {
        now = Sha256File(p.path);
      } catch (const IoError&) {
        now = "";
      }
      if (now != p.sha256)
        warnings->push_back(experiment.name + ": " + p.path + (now.empty() ? " is gone" : " has changed") +
                            " since the fit (SHA-256 at the fit " + p.sha256 + ")");
      files.push_back(p);
    }
    return files;
  }
  // A fit.json from before digests were recorded: today's digests, said as such.
  warnings->push_back(experiment.name + ": fit.json records no input digests; those listed are of the files now");
  return FilesNow(experiment);
}

std::vector<FileProvenance> FilesNow(const Experiment& experiment) {
  std::vector<FileProvenance> files;
  files.push_back({"experiment", experiment.path, Sha256File(experiment.path)});
  files.push_back({"case", experiment.case_path, Sha256File(experiment.case_path)});
  for (const MeasuredHistory& h : experiment.histories) {
    bool seen = false;
    for (const FileProvenance& f : files) seen = seen || f.path == h.file;
    if (!seen) files.push_back({"data", h.file, Sha256File(h.file)});
  }
  return files;
}

// The numerics the fit integrated the experiment with (fit.json "numerics", ModelCase), so
// that the report's runs are the fitted model's, step for step. A fit.json from before
// they were recorded: the experiment's own, said in a warning.
void ApplyFitNumerics(const RecordedExperiment& recorded, Experiment* experiment,
                      std::vector<std::string>* warnings) {
  if (!recorded.numerics) {
    warnings->push_back(experiment->name + ": fit.json records no numerics; the report integrates with the "
                        "experiment's, which may differ from the fit's (a frozen explicit step)");
    return;
  }
  const RecordedNumerics& n = *recorded.numerics;
  NumericsSpec& numerics = experiment->spec.numerics;
  numerics.integrator = n.integrator;
  numerics.step_s = n.step_s;
  numerics.elements = n.elements;
  numerics.degree = n.degree;
  numerics.nodes = numerics.elements * numerics.degree + 1;
  numerics.safety = n.safety;
  numerics.rtol = n.rtol;
  numerics.atol = n.atol;
  experiment->spec.model.smooth_strain_scale = n.smooth_strain_scale;
}

// The conventions of the case's cable coefficients (reports/report.h).
CableConventions ConventionsOf(const CableSpec& cable) {
  CableConventions c;
  c.construction = NameOf(kCableConstructionNames, cable.construction);
  c.added_mass_area = NameOf(kAddedMassAreaNames, cable.added_mass_area);
  c.diameter_m = cable.diameter_m;
  c.disc_area_m2 = std::numbers::pi * cable.diameter_m * cable.diameter_m / 4.0;
  c.displaced_area_m2 = IsGiven(cable.displaced_area_m2) ? cable.displaced_area_m2 : c.disc_area_m2;
  return c;
}

// prediction: an experiment that was not in the fit (BuildPrediction), integrated with its
// own numerics, its files as they are now.
ExperimentReport BuildExperiment(const RecordedExperiment& recorded, const Handbook& handbook,
                                 std::ostream* progress, std::vector<std::string>* warnings,
                                 bool prediction = false) {
  Experiment experiment = ReadExperimentFile(recorded.path);
  if (!prediction) ApplyFitNumerics(recorded, &experiment, warnings);
  ExperimentReport er;
  er.prediction = prediction;
  er.name = experiment.name;
  er.cable = ConventionsOf(experiment.spec.cable);
  er.description = experiment.description;
  if (progress) *progress << "  report: " << experiment.name << '\n';

  // "Handbook" model: the case file's coefficients, which are the paper's handbook
  // constants (data/handbook.toml cites them) and the fit's start.
  const Coefficients<double> start = CaseCoefficients(experiment.spec);
  Coefficients<double> fitted = recorded.coefficients;
  // A fit.json from before the friction was a coefficient: the case file's was fitted with
  // (if it has not changed since; the input digests would say).
  if (std::isnan(fitted.friction)) {
    fitted.friction = start.friction;
    if (experiment.spec.seabed.present)
      warnings->push_back(experiment.name + ": its fit.json records no seabed friction (it predates friction as a "
                          "coefficient): the case file's " + FormatNumber(start.friction) + " is used");
  }
  std::map<std::string, double> shifts;
  for (const RecordedHistory& h : recorded.histories)
    shifts[h.label] = std::isfinite(h.time_shift_s) ? h.time_shift_s : 0.0;

  // All histories' grids in one request list per coefficient set. Both models are read
  // at the fitted time shifts: the shift belongs to the data (its time origin).
  std::vector<Grid> grids;
  std::vector<SampleRequest> requests;
  for (const MeasuredHistory& h : experiment.histories) {
    grids.push_back(GridFor(h));
    const double shift = shifts.count(h.label) ? shifts[h.label] : h.time_shift_s;
    for (size_t i = 0; i < grids.back().count; ++i)
      requests.push_back({h.quantity, ModelTime(experiment.steady_state,
                                                grids.back().t1 + static_cast<double>(i) * grids.back().dt, shift)});
  }
  const ModelSamples<double> with_handbook = SampleModel(experiment.spec, start, requests, TimeDerivatives::kWithout);
  const ModelSamples<double> with_fitted = SampleModel(experiment.spec, fitted, requests, TimeDerivatives::kWithout);

  double last = 0.0;
  for (const SampleRequest& q : requests) last = std::max(last, q.time_s);
  const SimulationResult fitted_run = Simulate(ModelCase(experiment.spec, fitted, last));
  er.reynolds = ReynoldsNumbers(fitted_run, handbook.kinematic_viscosity_m2_s);

  size_t offset = 0;
  for (size_t k = 0; k < experiment.histories.size(); ++k) {
    const MeasuredHistory& h = experiment.histories[k];
    const Grid& g = grids[k];
    HistoryReport hr;
    hr.label = h.label;
    hr.quantity = QuantityName(h.quantity);
    hr.unit = SiUnit(h.quantity);
    hr.file = h.file;
    hr.time_shift_s = shifts.count(h.label) ? shifts[h.label] : h.time_shift_s;
    const UniformSignal data = ResampleLinear(h.time_s, h.value, g.t1, g.t2, g.dt);
    UniformSignal model_handbook = OnGrid(with_handbook.value, offset, g);
    UniformSignal model_fitted = OnGrid(with_fitted.value, offset, g);
    offset += g.count;
    // ResampleLinear may drop the end point to round-off; compare equal lengths.
    model_handbook.value.resize(data.value.size());
    model_fitted.value.resize(data.value.size());
    // The measurement's sigma (the fit's estimate where it was estimated) sets the noise
    // level below which extrema and settling do not count.
    double sigma = h.sigma;
    bool sigma_estimated = false;
    double residual_autocorrelation = std::nan("");  // the fit's, where it tested them
    double residual_dof = std::nan("");              // nu_h, where it tested them
    for (const RecordedHistory& rh : recorded.histories)
      if (rh.label == h.label) {
        sigma = rh.sigma;
        sigma_estimated = rh.sigma_estimated.value_or(false);
        if (rh.goodness) {
          residual_autocorrelation = rh.goodness->lag1_autocorrelation;
          residual_dof = rh.goodness->dof;
        }
      }
    hr.sigma = sigma;
    hr.sigma_estimated = sigma_estimated;
    hr.samples = h.time_s.size();
    hr.sparse = IsSparse(h);
    // A history the metrics cannot judge (a model with no dynamic part, a constant data
    // record) keeps NaN metrics and says why, rather than losing the whole report.
    auto no_metrics = [&](ComparisonMetrics* out) {
      *out = ComparisonMetrics{};
      const double nan = std::nan("");
      for (double* x : {&out->lag_s, &out->lag_correlation, &out->pearson_correlation, &out->rms_error, &out->normalised_rms_error,
                        &out->peak_error, &out->steady_state_error, &out->measured_settling_time_s,
                        &out->computed_settling_time_s})
        *x = nan;
      for (SpragueGeers* sg : {&out->sprague_geers, &out->sprague_geers_raw}) *sg = {nan, nan, nan};
      for (Russell* ru : {&out->russell, &out->russell_raw}) *ru = {nan, nan, nan};
      out->t1 = g.t1;
      out->t2 = g.t2;
      out->dt = g.dt;
    };
    // A record with gaps (value_window): the grid would fill them by interpolation, so only
    // the RMS error at the measured samples is computed, and the report says so.
    const RecordGaps gaps = h.value_window_dropped > 0 ? FindGaps(h.time_s) : RecordGaps{};
    const TopMotionSpec& top = experiment.spec.top;
    const double period_s = top.kind == TopMotionKind::kHarmonic ? top.period_s : std::nan("");
    const bool in_steady_state = g.t1 - hr.time_shift_s > top.start_s + top.ramp_s;
    if (gaps.count > 0)
      warnings->push_back(experiment.name + "/" + h.label + ": the data have " + std::to_string(gaps.count) +
                          " gap(s), the largest " + FormatNumber(gaps.largest_s, 3) +
                          " s (value_window left out " + std::to_string(h.value_window_dropped) +
                          " samples): the metrics that need a continuous record "
                          "(lag, peak, settling, Sprague-Geers, Russell, extrema) are not computed; the RMS "
                          "error is over the measured samples");
    auto compare = [&](const UniformSignal& model, const char* which, ComparisonMetrics* out) {
      if (gaps.count > 0) {
        no_metrics(out);
        out->rms_error = RmsErrorAtSamples(h.time_s, h.value, model);
        double lo = h.value.front(), hi = h.value.front();
        for (double v : h.value) lo = std::min(lo, v), hi = std::max(hi, v);
        out->normalised_rms_error = hi > lo ? out->rms_error / (hi - lo) : std::nan("");
        return;
      }
      try {
        *out = CompareHistories(data, model, OptionsFor(h.quantity, data, model, sigma, period_s, in_steady_state));
      } catch (const InputError& e) {
        no_metrics(out);
        warnings->push_back(experiment.name + "/" + h.label + ": no metrics for the model with " + which +
                            " coefficients: " + e.what());
      }
    };
    compare(model_handbook, "handbook", &hr.handbook);
    compare(model_fitted, "fitted", &hr.fitted);
    // The verdicts' inputs (reports/verdict.h): the RMS error at the data's own samples.
    std::string reference_name;
    const double reference =
        OptionsFor(h.quantity, data, model_fitted, sigma, period_s, in_steady_state, &reference_name).amplitude_reference;
    for (auto [model, in] : {std::pair{&model_handbook, &hr.handbook_verdict_inputs},
                             std::pair{&model_fitted, &hr.fitted_verdict_inputs}}) {
      in->rms_at_samples = RmsErrorAtSamples(h.time_s, h.value, *model);
      in->amplitude_reference = reference;
      in->reference_name = reference_name;
      in->sigma = sigma;
      in->sigma_estimated = sigma_estimated;
      in->samples = h.time_s.size();
      in->noise_autocorrelation = residual_autocorrelation;
    }
    // The fitted model's residuals keep nu_h / N of the noise (not in a prediction: none
    // of its coefficients were fitted to these data).
    if (!prediction && residual_dof >= 1 && !h.time_s.empty())
      hr.fitted_verdict_inputs.noise_share = std::min(1.0, residual_dof / static_cast<double>(h.time_s.size()));
    hr.comparison_svg = RenderSvg(ComparisonFigure(hr, h, model_handbook, model_fitted, h.quantity));
    hr.residual_svg = RenderSvg(ResidualFigure(hr, data, model_handbook, model_fitted, h.quantity));
    er.histories.push_back(std::move(hr));
  }
  er.files = prediction ? FilesNow(experiment) : InputFiles(recorded, experiment, warnings);
  return er;
}

// A prediction (issue 12): an experiment that was not in the fit, simulated with its case
// file's coefficients and with the fit's where their cable or sphere group is its case's
// (fit/fitted_coefficients.h, as `simulate --coefficients`). Nothing is fitted: a free
// clock is scanned over its range at the predicted coefficients (fit/time_shift_scan.h;
// a record in periodic steady state has no other), a fixed one kept.
ExperimentReport BuildPrediction(const FitRecord& fit, const std::string& path, const Handbook& handbook,
                                 std::ostream* progress, std::vector<std::string>* warnings) {
  Experiment experiment = ReadExperimentFile(path);
  CaseSpec predicted = experiment.spec;
  const std::vector<std::string> applied =
      ApplyFittedCoefficients(fit, {experiment.cable_group, experiment.sphere_group}, &predicted);
  RecordedExperiment recorded;
  recorded.name = experiment.name;
  recorded.path = path;
  recorded.case_path = experiment.case_path;
  recorded.coefficients = CaseCoefficients(predicted);
  std::vector<double> shifts;
  bool any_free = false;
  for (const MeasuredHistory& h : experiment.histories) {
    shifts.push_back(h.time_shift_s);
    any_free = any_free || h.fit_time_shift;
  }
  if (any_free) {
    Experiment scanned = experiment;
    scanned.spec = predicted;
    const std::vector<Experiment> one{scanned};
    FitSettings settings;
    settings.free.fill(false);
    Layout layout = MakeLayout(one, settings);
    ScanTimeShifts(one, StartingSigmas(one, layout), &layout, progress);
    const std::vector<int> clocks = HistoryClocks(experiment.histories);
    for (size_t h = 0; h < experiment.histories.size(); ++h)
      if (experiment.histories[h].fit_time_shift)
        shifts[h] = layout.parameters[layout.blocks[0][kNumCoefficients + clocks[h]]].start;
  }
  for (size_t h = 0; h < experiment.histories.size(); ++h) {
    RecordedHistory r;
    r.label = experiment.histories[h].label;
    r.sigma = experiment.histories[h].sigma;
    r.time_shift_s = shifts[h];
    recorded.histories.push_back(r);
  }
  ExperimentReport er = BuildExperiment(recorded, handbook, progress, warnings, /*prediction=*/true);
  er.coefficients_applied = applied;
  return er;
}

FitReport BuildFit(const std::string& dir, const std::vector<std::string>& predictions, const Handbook& handbook,
                   std::ostream* progress) {
  const FitRecord record = ReadFitJson((std::filesystem::path(dir) / "fit.json").string());
  FitReport f;
  f.fit_dir = dir;
  f.converged = record.solver.converged;
  f.iterations = record.solver.iterations;
  f.initial_cost = record.solver.initial_cost;
  f.final_cost = record.solver.final_cost;
  f.wall_time_s = record.solver.wall_time_s;
  f.termination = record.solver.termination;
  f.warnings = record.warnings;
  f.correlation_names = record.correlation_names;
  f.correlation = record.correlation;
  for (const RecordedExperiment& e : record.experiments)
    f.experiments.push_back(BuildExperiment(e, handbook, progress, &f.warnings));
  for (const ExperimentReport& e : f.experiments) {
    const std::string conventions = DescribeConventions(e.cable);
    if (std::find(f.conventions.begin(), f.conventions.end(), conventions) == f.conventions.end())
      f.conventions.push_back(conventions);
  }
  f.title = f.experiments.size() == 1 ? f.experiments[0].name
                                      : std::to_string(f.experiments.size()) + " experiments jointly (" +
                                            std::filesystem::path(dir).filename().string() + ")";
  for (const FittedParameter& p : record.parameters) {
    CoefficientRow c{p.name, p.coefficient, p.group, p.unit, p.free, p.identifiable, p.start, p.value,
                     p.std_error, p.ci95_low, p.ci95_high, p.std_error_autocorrelated, p.ci95_autocorrelated_low,
                     p.ci95_autocorrelated_high, {}};
    // Handbook values at the Reynolds numbers of the first experiment the parameter
    // belongs to (a shared cable coefficient: the first of its experiments).
    for (const ExperimentReport& e : f.experiments)
      if (!p.experiments.empty() && e.name == p.experiments.front()) {
        c.handbook = CompareWithHandbook(handbook, c.coefficient, e.reynolds, e.cable);
        break;
      }
    f.coefficients.push_back(c);
  }
  for (const std::string& path : predictions) {
    if (progress) *progress << "  prediction: " << path << '\n';
    f.experiments.push_back(BuildPrediction(record, path, handbook, progress, &f.warnings));
  }
  return f;
}

}  // namespace

Report BuildReport(const ReportInputs& inputs) {
  if (inputs.fit_dirs.empty()) throw InputError("report: no fit directory given");
  const Handbook handbook = ReadHandbook(inputs.handbook_path);
  Report r;
  r.title = inputs.title;
  r.created_utc = UtcTimestamp();
  r.cablefit_version = kVersion;
  r.git_commit = kGitCommit;
  r.command_line = inputs.command_line;
  r.kinematic_viscosity_m2_s = handbook.kinematic_viscosity_m2_s;
  r.water_temperature_C = handbook.water_temperature_C;
  if (!inputs.predictions.empty() && inputs.fit_dirs.size() != 1)
    throw InputError("--predict takes one fit directory (whose coefficients predict), not " +
                     std::to_string(inputs.fit_dirs.size()));
  if (!inputs.fit_predictions.empty() && inputs.fit_predictions.size() != inputs.fit_dirs.size())
    throw std::invalid_argument("ReportInputs::fit_predictions: one list per fit directory");
  for (size_t i = 0; i < inputs.fit_dirs.size(); ++i) {
    const std::string& dir = inputs.fit_dirs[i];
    const std::vector<std::string>& predictions =
        inputs.fit_predictions.empty() ? inputs.predictions : inputs.fit_predictions[i];
    r.fits.push_back(BuildFit(dir, predictions, handbook, inputs.progress));
    const std::string fit_json = (std::filesystem::path(dir) / "fit.json").string();
    r.files.push_back({"fit", fit_json, Sha256File(fit_json)});
  }
  // Two fits of one experiment (other settings, other data) would share a heading: name
  // each by its directory too.
  std::map<std::string, int> titles;
  for (const FitReport& f : r.fits) ++titles[f.title];
  for (FitReport& f : r.fits)
    if (titles[f.title] > 1) f.title += " (" + f.fit_dir + ")";
  r.files.push_back({"handbook", inputs.handbook_path, Sha256File(inputs.handbook_path)});
  r.notes = inputs.notes;
  r.tolerance = inputs.tolerance;
  for (FitReport& f : r.fits)
    for (ExperimentReport& e : f.experiments)
      for (HistoryReport& h : e.histories) {
        h.handbook_verdict = JudgeHistory(h.handbook_verdict_inputs, r.tolerance);
        h.fitted_verdict = JudgeHistory(h.fitted_verdict_inputs, r.tolerance);
      }
  return r;
}

}  // namespace cablefit
