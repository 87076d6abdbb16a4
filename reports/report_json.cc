// metrics.json (reports/report.h ReportJson): every number of a validation report, for
// programs; schema docs/metrics.schema.json, fields docs/report-format.md. Numbers that
// cannot be given (NaN: no interval, a signal that never settles) are null.
#include <nlohmann/json.hpp>

#include <cmath>

#include "reports/report.h"

namespace cablefit {

namespace {

using nlohmann::json;

json Number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json VerdictJson(const Verdict& v, const VerdictInputs& in) {
  return {{"verdict", VerdictName(v.kind)},
          {"tolerance", v.tolerance},
          {"rms_error_at_samples", Number(in.rms_at_samples)},
          {"amplitude_reference", Number(in.amplitude_reference)},
          {"error", Number(v.error)},
          {"noise", Number(v.noise)},
          {"beyond_noise", Number(v.beyond_noise)},
          {"reason", v.reason}};
}

json MetricsJson(const ComparisonMetrics& m) {
  json extrema = json::array();
  for (const ExtremumPair& p : m.extrema)
    extrema.push_back({{"kind", p.measured.maximum ? "maximum" : "minimum"},
                       {"measured_time_s", Number(p.measured.time_s)},
                       {"measured_value", Number(p.measured.value)},
                       {"computed_time_s", Number(p.computed.time_s)},
                       {"computed_value", Number(p.computed.value)},
                       {"time_error_s", Number(p.time_error_s)},
                       {"amplitude_error_pct", Number(p.amplitude_error_pct)},
                       {"amplitude_error_phase_removed_pct", Number(p.amplitude_error_phase_removed_pct)}});
  auto sg = [](const SpragueGeers& s) {
    return json{{"M", Number(s.magnitude)}, {"P", Number(s.phase)}, {"C", Number(s.comprehensive)}};
  };
  auto ru = [](const Russell& r) {
    return json{{"RM", Number(r.magnitude)}, {"RP", Number(r.phase)}, {"RC", Number(r.comprehensive)}};
  };
  auto unpaired = [](const std::vector<Extremum>& list) {
    json out = json::array();
    for (const Extremum& e : list)
      out.push_back({{"kind", e.maximum ? "maximum" : "minimum"}, {"time_s", Number(e.time_s)}, {"value", Number(e.value)}});
    return out;
  };
  json cycles = json::array();
  for (const CycleErrors& c : m.cycles)
    cycles.push_back({{"kind", c.maximum ? "maximum" : "minimum"},
                      {"window_s", {Number(c.t_start), Number(c.t_end)}},
                      {"measured_time_s", Number(c.measured_time_s)},
                      {"measured_value", Number(c.measured)},
                      {"computed_time_s", Number(c.computed_time_s)},
                      {"computed_value", Number(c.computed)},
                      {"error", Number(c.error)},
                      {"error_pct", Number(c.error_pct)},
                      {"time_error_s", Number(c.time_error_s)},
                      {"rms_error", Number(c.rms_error)}});
  return {{"window_s", {Number(m.t1), Number(m.t2)}},
          {"cycles", cycles},
          {"lag_correlation", Number(m.lag_correlation)},
          {"pearson_correlation", Number(m.pearson_correlation)},
          {"unpaired_measured_extrema", unpaired(m.unpaired_measured)},
          {"unpaired_computed_extrema", unpaired(m.unpaired_computed)},
          {"grid_dt_s", m.dt},
          {"measured_steady", Number(m.measured_steady)},
          {"computed_steady", Number(m.computed_steady)},
          {"amplitude_reference", Number(m.amplitude_reference)},
          {"lag_s", Number(m.lag_s)},
          {"rms_error", Number(m.rms_error)},
          {"normalised_rms_error", Number(m.normalised_rms_error)},
          {"peak_error", Number(m.peak_error)},
          {"steady_state_error", Number(m.steady_state_error)},
          {"measured_settling_time_s", Number(m.measured_settling_time_s)},
          {"computed_settling_time_s", Number(m.computed_settling_time_s)},
          {"measured_settling_noise_limited", m.measured_settling_noise_limited},
          {"signal_to_noise", Number(m.signal_to_noise)},
          {"sprague_geers", sg(m.sprague_geers)},
          {"russell", ru(m.russell)},
          {"sprague_geers_raw", sg(m.sprague_geers_raw)},
          {"russell_raw", ru(m.russell_raw)},
          {"extrema", extrema}};
}

}  // namespace

std::string ReportJson(const Report& r) {
  auto files_json = [](const std::vector<FileProvenance>& files) {
    json out = json::array();
    for (const FileProvenance& p : files) out.push_back({{"role", p.role}, {"path", p.path}, {"sha256", p.sha256}});
    return out;
  };
  json fits = json::array();
  for (const FitReport& f : r.fits) {
    json coefficients = json::array();
    for (const CoefficientRow& c : f.coefficients) {
      json handbook = json::array();
      for (const HandbookComparison& h : c.handbook)
        handbook.push_back({{"source", h.source},
                            {"citation", h.citation},
                            {"reynolds", Number(h.reynolds)},
                            {"value", Number(h.value)},
                            {"low", Number(h.low)},
                            {"high", Number(h.high)},
                            {"outside_range", h.outside_range}});
      coefficients.push_back({{"name", c.name},
                              {"coefficient", c.coefficient},
                              {"group", c.group},
                              {"unit", c.unit},
                              {"free", c.free},
                              {"identifiable", c.identifiable},
                              {"start", Number(c.start)},
                              {"value", Number(c.value)},
                              {"std_error", Number(c.std_error)},
                              {"ci95", {Number(c.ci95_low), Number(c.ci95_high)}},
                              {"std_error_autocorrelated", Number(c.std_error_autocorrelated)},
                              {"ci95_autocorrelated",
                               {Number(c.ci95_autocorrelated_low), Number(c.ci95_autocorrelated_high)}},
                              {"handbook", handbook}});
    }
    json experiments = json::array();
    for (const ExperimentReport& e : f.experiments) {
      json histories = json::array();
      for (const HistoryReport& h : e.histories)
        histories.push_back({{"label", h.label},
                             {"quantity", h.quantity},
                             {"unit", h.unit},
                             {"file", h.file},
                             {"time_shift_s", h.time_shift_s},
                             {"samples", h.samples},
                             {"sigma", Number(h.sigma)},
                             {"sigma_estimated", h.sigma_estimated},
                             {"handbook", MetricsJson(h.handbook)},
                             {"fitted", MetricsJson(h.fitted)},
                             {"handbook_verdict", VerdictJson(h.handbook_verdict, h.handbook_verdict_inputs)},
                             {"fitted_verdict", VerdictJson(h.fitted_verdict, h.fitted_verdict_inputs)}});
      json reynolds = json::array();
      for (const ReynoldsRange& re : e.reynolds)
        reynolds.push_back({{"what", re.what}, {"p5", Number(re.low)}, {"p50", Number(re.typical)}, {"p95", Number(re.high)}});
      experiments.push_back({{"name", e.name},
                             {"description", e.description},
                             {"cable",
                              {{"construction", e.cable.construction},
                               {"added_mass_area", e.cable.added_mass_area},
                               {"diameter_m", Number(e.cable.diameter_m)},
                               {"displaced_area_m2", Number(e.cable.displaced_area_m2)},
                               {"disc_area_m2", Number(e.cable.disc_area_m2)}}},
                             {"prediction", e.prediction},
                             {"coefficients_applied", e.coefficients_applied},
                             {"reynolds", reynolds},
                             {"histories", histories},
                             {"files", files_json(e.files)}});
    }
    json correlation = json::array();
    for (const auto& row : f.correlation) {
      json jr = json::array();
      for (double v : row) jr.push_back(Number(v));
      correlation.push_back(jr);
    }
    fits.push_back({{"title", f.title},
                    {"fit_dir", f.fit_dir},
                    {"converged", f.converged},
                    {"iterations", f.iterations},
                    {"initial_cost", Number(f.initial_cost)},
                    {"final_cost", Number(f.final_cost)},
                    {"wall_time_s", Number(f.wall_time_s)},
                    {"termination", f.termination},
                    {"warnings", f.warnings},
                    {"correlation", {{"parameters", f.correlation_names}, {"matrix", correlation}}},
                    {"coefficients", coefficients},
                    {"conventions", f.conventions},
                    {"experiments", experiments}});
  }
  json doc = {{"format", "cablefit-metrics"},
              {"format_version", 1},
              {"title", r.title},
              {"created_utc", r.created_utc},
              {"cablefit_version", r.cablefit_version},
              {"git_commit", r.git_commit},
              {"command_line", r.command_line},
              {"kinematic_viscosity_m2_s", r.kinematic_viscosity_m2_s},
              {"water_temperature_C", r.water_temperature_C},
              {"tolerance", r.tolerance},
              {"notes", r.notes},
              {"fits", fits},
              {"files", files_json(r.files)}};
  // Invalid UTF-8 (a label or path in another encoding) is replaced, not a failed write.
  return doc.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

}  // namespace cablefit
