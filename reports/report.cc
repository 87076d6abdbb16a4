// Renders a validation report (reports/report.h) as self-contained HTML and as Markdown
// (metrics.json: report_json.cc). The HTML has inline CSS and the figures' inline SVG only:
// no script, no external reference, so it opens offline and reads without JavaScript.
#include "reports/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "reports/report_overview.h"
#include "reports/report_text.h"
#include "src/atomic_file.h"
#include "src/error.h"

namespace cablefit {

namespace {

using report_text::Escape;
using report_text::Num;
using report_text::UnitSuffix;


// "[low, high]" or "-". Built with a stream: GCC 12 warns falsely (-Wrestrict) on the
// chain of string additions.
// The tables give the errors that allow for the residuals' autocorrelation where the fit
// formed them (marked *, and AutocorrelationNote names the independent-noise ones): a 1 kHz
// record's independent-noise intervals are tens of times too narrow.
bool AllowsForAutocorrelation(const CoefficientRow& c) { return std::isfinite(c.std_error_autocorrelated); }

std::string IntervalOf(double low, double high) {
  if (!std::isfinite(low)) return "-";
  std::ostringstream o;
  o << '[' << Num(low, 4) << ", " << Num(high, 4) << ']';
  return o.str();
}

std::string Interval(const CoefficientRow& c) {
  return AllowsForAutocorrelation(c) ? IntervalOf(c.ci95_autocorrelated_low, c.ci95_autocorrelated_high) + "*"
                                     : IntervalOf(c.ci95_low, c.ci95_high);
}

std::string StdError(const CoefficientRow& c) {
  return AllowsForAutocorrelation(c) ? Num(c.std_error_autocorrelated, 3) + "*" : Num(c.std_error, 3);
}

// "* allowing for ...; assuming independent noise: Cn 0.0042 [2.245, 2.262]", or "".
std::string AutocorrelationNote(const FitReport& f) {
  std::ostringstream o;
  for (const CoefficientRow& c : f.coefficients) {
    if (!AllowsForAutocorrelation(c)) continue;
    o << (o.tellp() == 0 ? "" : "; ") << c.coefficient << " " << Num(c.std_error, 3) << " "
      << IntervalOf(c.ci95_low, c.ci95_high);
  }
  if (o.tellp() == 0) return "";
  return "* Allowing for the residuals' autocorrelation (each history's sigma inflated by its lag-1 factor, "
         "fit.json std_error_autocorrelated); assuming independent noise instead: " + o.str() + ".";
}

// A metric cell: case file / fitted (the model with the case file's coefficients / the fitted ones).
std::string Pair(double handbook, double fitted, int digits = 3) { return Num(handbook, digits) + " / " + Num(fitted, digits); }

struct MetricLine {
  const char* name;
  const char* unit;
  double ComparisonMetrics::*field;
};

const MetricLine kMetricLines[] = {
    {"cross-correlation lag (+: model leads)", "s", &ComparisonMetrics::lag_s},
    {"correlation at that lag (1: a pure shift)", "1", &ComparisonMetrics::lag_correlation},
    {"Pearson correlation at zero lag", "1", &ComparisonMetrics::pearson_correlation},
    {"RMS error", "", &ComparisonMetrics::rms_error},
    {"normalised RMS error", "1", &ComparisonMetrics::normalised_rms_error},
    {"peak error", "", &ComparisonMetrics::peak_error},
    {"steady-state error (last 10%)", "", &ComparisonMetrics::steady_state_error},
    {"2% settling time, data", "s", &ComparisonMetrics::measured_settling_time_s},
    {"2% settling time, model", "s", &ComparisonMetrics::computed_settling_time_s},
};

const char* kCss = R"(body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;line-height:1.4}
h1{font-size:1.6em}h2{border-bottom:2px solid #1f64b4;padding-bottom:.2em;margin-top:2em}h3{margin-top:1.5em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}td,th{border:1px solid #bbb;padding:.25em .5em;text-align:right}
th{background:#eef2f8}td.l,th.l{text-align:left}.warn{background:#fff4e0;border-left:4px solid #e67814;padding:.4em .8em;margin:.4em 0}
.ok{color:#176b2c}.bad{color:#b01c1c}figure{margin:1em 0}figcaption{font-size:.85em;color:#555}
code{font-size:.9em}.small{font-size:.85em;color:#555})";

// Per cycle of a periodic response, handbook / fitted in each cell: both models share the
// cycles (they are the data's).
void HtmlCycleTable(std::ostringstream& o, const HistoryReport& h) {
  const size_t count = std::min(h.handbook.cycles.size(), h.fitted.cycles.size());
  if (count == 0) return;
  o << "<table><tr><th class=\"l\">cycle of the data's (case file / fitted)</th><th>window (s)</th><th>data ("
    << Escape(h.unit) << ")</th><th>error (% of " << Num(h.fitted.amplitude_reference, 3) << " " << Escape(h.unit)
    << ")</th><th>time error t<sub>model</sub> &minus; t<sub>data</sub> (s; +: model lags)</th><th>RMS error over the cycle ("
    << Escape(h.unit) << ")</th></tr>\n";
  int maxima = 0, minima = 0;
  for (size_t k = 0; k < count; ++k) {
    const CycleErrors& a = h.handbook.cycles[k];
    const CycleErrors& b = h.fitted.cycles[k];
    o << "<tr><td class=\"l\">" << (b.maximum ? "maximum " : "minimum ") << (b.maximum ? ++maxima : ++minima)
      << "</td><td>" << Num(b.t_start, 4) << " &ndash; " << Num(b.t_end, 4) << "</td><td>" << Num(b.measured, 4)
      << "</td><td>" << Pair(a.error_pct, b.error_pct) << "</td><td>" << Pair(a.time_error_s, b.time_error_s)
      << "</td><td>" << Pair(a.rms_error, b.rms_error) << "</td></tr>\n";
  }
  o << "</table>\n";
}

// ", a circle at each of its 146 samples, grey band +-sigma (the fit's estimate)" for a
// sparse record (the band only where sigma is known), else "".
std::string SparseDataCaption(const HistoryReport& h) {
  if (!h.sparse) return "";
  std::string out = ", a circle at each of its " + std::to_string(h.samples) + " samples";
  if (std::isfinite(h.sigma) && h.sigma > 0)
    out += std::string(", grey band &plusmn;sigma") + (h.sigma_estimated ? " (the fit's estimate)" : "");
  return out;
}

// The verdicts, and what the data's noise allows the metrics to say.
void HtmlVerdicts(std::ostringstream& o, const HistoryReport& h, const char* judged) {
  for (const auto& [name, v] : {std::pair{"case file's coefficients", &h.handbook_verdict}, std::pair{judged, &h.fitted_verdict}})
    o << "<p>Verdict, " << name << ": <span class=\""
      << (v->kind == VerdictKind::kWithin ? "ok" : v->kind == VerdictKind::kOutside ? "bad" : "small") << "\">"
      << VerdictName(v->kind) << "</span> (" << Escape(v->reason) << ").</p>\n";
  if (h.fitted.signal_to_noise < kLowSignalToNoise)
    o << "<div class=\"warn\">The data's signal is near its noise: the RMS of its dynamic part is "
      << Num(h.fitted.signal_to_noise, 3) << " sigma (sigma " << Num(h.sigma, 3) << " " << Escape(h.unit)
      << (h.sigma_estimated ? ", estimated from the fit's residuals" : "")
      << "). Its lag, correlations and settling time describe the noise more than the model.</div>\n";
}

// After the data's settling time where its band was its noise's, not the 2% one.
const char* NoiseBandNote(const HistoryReport& h, const MetricLine& line) {
  const bool noise_band = line.field == &ComparisonMetrics::measured_settling_time_s && h.fitted.measured_settling_noise_limited;
  return noise_band ? " (band set by the noise, 2 sigma: when the noise last crossed it)" : "";
}

void HtmlMetricsTable(std::ostringstream& o, const HistoryReport& h) {
  o << "<table><tr><th class=\"l\">metric</th><th>case file</th><th>fitted</th></tr>\n";
  for (const MetricLine& line : kMetricLines) {
    const std::string unit = *line.unit ? line.unit : h.unit;
    o << "<tr><td class=\"l\">" << Escape(line.name + UnitSuffix(unit)) << NoiseBandNote(h, line) << "</td><td>"
      << Num(h.handbook.*line.field) << "</td><td>" << Num(h.fitted.*line.field) << "</td></tr>\n";
  }
  o << "<tr><td class=\"l\">signal-to-noise ratio of the data (RMS of its dynamic part / sigma)</td><td colspan=\"2\">"
    << Num(h.fitted.signal_to_noise, 3) << "</td></tr>\n";
  auto sg_row = [&](const char* name, double SpragueGeers::*f, const SpragueGeers ComparisonMetrics::*which) {
    o << "<tr><td class=\"l\">" << name << "</td><td>" << Num(h.handbook.*which.*f) << "</td><td>"
      << Num(h.fitted.*which.*f) << "</td></tr>\n";
  };
  auto ru_row = [&](const char* name, double Russell::*f, const Russell ComparisonMetrics::*which) {
    o << "<tr><td class=\"l\">" << name << "</td><td>" << Num(h.handbook.*which.*f) << "</td><td>"
      << Num(h.fitted.*which.*f) << "</td></tr>\n";
  };
  sg_row("Sprague&ndash;Geers M (dynamic part)", &SpragueGeers::magnitude, &ComparisonMetrics::sprague_geers);
  sg_row("Sprague&ndash;Geers P (dynamic part)", &SpragueGeers::phase, &ComparisonMetrics::sprague_geers);
  sg_row("Sprague&ndash;Geers C (dynamic part)", &SpragueGeers::comprehensive, &ComparisonMetrics::sprague_geers);
  ru_row("Russell RM (dynamic part)", &Russell::magnitude, &ComparisonMetrics::russell);
  ru_row("Russell RP (dynamic part)", &Russell::phase, &ComparisonMetrics::russell);
  ru_row("Russell RC (dynamic part)", &Russell::comprehensive, &ComparisonMetrics::russell);
  sg_row("Sprague&ndash;Geers C (raw signals)", &SpragueGeers::comprehensive, &ComparisonMetrics::sprague_geers_raw);
  ru_row("Russell RC (raw signals)", &Russell::comprehensive, &ComparisonMetrics::russell_raw);
  o << "</table>\n";
  // Extremum pairs of the fitted model.
  if (!h.fitted.extrema.empty()) {
    o << "<table><tr><th class=\"l\">extremum (fitted model)</th><th>data time (s)</th>"
         "<th>time error t<sub>model</sub> &minus; t<sub>data</sub> (s; +: model lags)</th>"
         "<th>amplitude error (% of " << Num(h.fitted.amplitude_reference, 3) << " " << Escape(h.unit)
      << ")</th><th>same, phase removed (%)</th></tr>\n";
    int k = 0;
    for (const ExtremumPair& p : h.fitted.extrema)
      o << "<tr><td class=\"l\">" << (p.measured.maximum ? "maximum " : "minimum ") << ++k << "</td><td>"
        << Num(p.measured.time_s) << "</td><td>" << Num(p.time_error_s, 3) << "</td><td>"
        << Num(p.amplitude_error_pct, 3) << "</td><td>" << Num(p.amplitude_error_phase_removed_pct, 3)
        << "</td></tr>\n";
    o << "</table>\n";
  }
  HtmlCycleTable(o, h);
  const size_t unpaired = h.fitted.unpaired_measured.size() + h.fitted.unpaired_computed.size();
  if (unpaired > 0)
    o << "<p class=\"small\">Extrema without a partner within the pairing gap (fitted model): "
      << h.fitted.unpaired_measured.size() << " in the data, " << h.fitted.unpaired_computed.size()
      << " in the model.</p>\n";
}

// What the coefficient table's columns hold: "start" is the case file's value for a
// coefficient, which a user may have guessed; "handbook" is only ever the handbook file's.
constexpr const char* kCoefficientColumns =
    "start: the case file's value (a free time shift: the best point of its scan); handbook: the entries of the "
    "handbook file (report --handbook) for this cable or sphere.";

void HtmlCoefficients(std::ostringstream& o, const FitReport& f) {
  o << "<h3>Coefficients: start, fitted, handbook</h3>\n<p>" << kCoefficientColumns << "</p>\n"
       "<table><tr><th class=\"l\">parameter</th><th>start</th>"
       "<th>fitted</th><th>std error</th><th>95% interval</th><th class=\"l\">handbook (at the experiment's Re)</th></tr>\n";
  for (const CoefficientRow& c : f.coefficients) {
    if (c.coefficient == "time_shift" && !c.free) continue;
    if (c.coefficient == "friction" && !c.free && c.value == 0) continue;  // no floor, or none on it
    std::string status = !c.free ? " (fixed)" : (!c.identifiable ? " (not identifiable)" : "");
    o << "<tr><td class=\"l\">" << Escape(c.name + UnitSuffix(c.unit)) << Escape(status) << "</td><td>"
      << Num(c.start) << "</td><td>" << Num(c.value, 5) << "</td><td>" << StdError(c) << "</td><td>"
      << Interval(c)
      << "</td><td class=\"l\">";
    for (const HandbookComparison& h : c.handbook) {
      o << Escape(h.source) << ": <b>";
      if (h.high > h.low)
        o << Num(h.low, 3) << "&ndash;" << Num(h.high, 3);
      else
        o << Num(h.value, 4);
      o << "</b>";
      if (h.reynolds > 0) o << " at Re " << Num(h.reynolds, 3);
      if (h.outside_range) o << " (outside its range)";
      if (!h.note.empty() && !std::isfinite(h.value)) o << " (" << Escape(h.note) << ")";
      o << "<br>";
    }
    o << "</td></tr>\n";
  }
  o << "</table>\n";
  if (const std::string note = AutocorrelationNote(f); !note.empty()) o << "<p class=\"small\">" << Escape(note) << "</p>\n";
  for (const std::string& c : f.conventions) o << "<p class=\"small\">Conventions: " << Escape(c) << ".</p>\n";
}

}  // namespace

std::string DescribeConventions(const CableConventions& c) {
  std::string construction = c.construction == "studless_chain"   ? "studless chain"
                             : c.construction == "studlink_chain" ? "studlink chain"
                                                                  : "round cable";
  std::ostringstream o;
  o << construction << ", d = " << Num(c.diameter_m * 1e3, 4) << " mm: Cn per d (0.5 rho Cn d |u_n| u_n); Ct per unit "
    << "surface (0.5 rho Ct pi d |u_t| u_t: a Ct given per d, 0.5 rho Ct d |u_t| u_t, is pi times larger); Cm on ";
  const double ratio = c.displaced_area_m2 / c.disc_area_m2;
  if (std::fabs(ratio - 1.0) < 1e-9) {
    o << "the disc of d, which is the displaced area (" << Num(c.disc_area_m2, 4) << " m^2)";
  } else if (c.added_mass_area == "diameter") {
    o << "the disc of d (" << Num(c.disc_area_m2, 4) << " m^2), not the displaced area (" << Num(c.displaced_area_m2, 4)
      << " m^2): on that it would be " << Num(ratio, 3) << " times smaller";
  } else {
    o << "the displaced area (" << Num(c.displaced_area_m2, 4) << " m^2), not the disc of d (" << Num(c.disc_area_m2, 4)
      << " m^2): on that it would be " << Num(ratio, 3) << " times larger";
  }
  return o.str();
}

std::string ReportHtml(const Report& r) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << Escape(r.title)
    << "</title>\n<style>" << kCss << "</style></head><body>\n<h1>" << Escape(r.title) << "</h1>\n";
  o << "<p class=\"small\">cablefit " << Escape(r.cablefit_version) << " (commit " << Escape(r.git_commit) << "), "
    << Escape(r.created_utc) << ". Command: <code>" << Escape(r.command_line) << "</code>. Reynolds numbers with "
    << "&nu; = " << Num(r.kinematic_viscosity_m2_s, 3) << " m&sup2;/s (fresh water at " << Num(r.water_temperature_C, 3)
    << " &deg;C). Metrics: docs/metrics.md; positive lag: the model leads.</p>\n";
  for (const std::string& n : r.notes) o << "<div class=\"warn\">" << Escape(n) << "</div>\n";
  HtmlOverview(o, r);
  o << "<h2>Contents</h2><ul>\n";
  for (size_t i = 0; i < r.fits.size(); ++i)
    o << "<li><a href=\"#fit" << i << "\">" << Escape(r.fits[i].title) << "</a>"
      << (r.fits[i].converged ? "" : " <span class=\"bad\">(did not converge)</span>") << "</li>\n";
  o << "</ul>\n";
  int figure_number = 0;
  for (size_t i = 0; i < r.fits.size(); ++i) {
    const FitReport& f = r.fits[i];
    o << "<h2 id=\"fit" << i << "\">" << Escape(f.title) << "</h2>\n";
    o << "<p>Fit <code>" << Escape(f.fit_dir) << "</code>: " << (f.converged ? "<span class=\"ok\">converged</span>" : "<span class=\"bad\">did not converge</span>")
      << " in " << f.iterations << " iterations, " << Num(f.wall_time_s, 3) << " s; cost " << Num(f.initial_cost, 6)
      << " &rarr; " << Num(f.final_cost, 6) << " (" << Escape(f.termination) << ").</p>\n";
    for (const std::string& w : f.warnings) o << "<div class=\"warn\">" << Escape(w) << "</div>\n";
    HtmlCoefficients(o, f);
    if (!f.correlation_names.empty()) {
      o << "<h3>Correlation matrix</h3>\n<table><tr><th></th>";
      for (const std::string& n : f.correlation_names) o << "<th>" << Escape(n) << "</th>";
      o << "</tr>\n";
      for (size_t a = 0; a < f.correlation.size(); ++a) {
        o << "<tr><th class=\"l\">" << Escape(f.correlation_names[a]) << "</th>";
        for (size_t b = 0; b < f.correlation[a].size(); ++b) {
          const double v = f.correlation[a][b];
          o << "<td" << (a != b && std::isfinite(v) && std::fabs(v) > 0.95 ? " class=\"bad\"" : "") << ">" << Num(v, 3)
            << "</td>";
        }
        o << "</tr>\n";
      }
      o << "</table>\n";
    }
    for (const ExperimentReport& e : f.experiments) {
      o << "<h3>" << Escape(e.name) << (e.prediction ? ": prediction (not in this fit)" : "") << "</h3>\n<p>"
        << Escape(e.description) << "</p>\n";
      if (e.prediction) {
        o << "<p>Simulated with the case file's coefficients and with this fit's where their group is this "
             "case's (\"fitted\" below: predicted); nothing fitted but a free clock:</p>\n<ul>\n";
        for (const std::string& line : e.coefficients_applied) o << "<li>" << Escape(line) << "</li>\n";
        o << "</ul>\n";
      }
      if (!e.reynolds.empty()) {
        o << "<p>Reynolds numbers of the fitted simulation (5th / 50th / 95th percentile while moving): ";
        for (size_t k = 0; k < e.reynolds.size(); ++k)
          o << (k ? "; " : "") << Escape(e.reynolds[k].what) << " " << Num(e.reynolds[k].low, 3) << " / "
            << Num(e.reynolds[k].typical, 3) << " / " << Num(e.reynolds[k].high, 3);
        o << ".</p>\n";
      }
      for (const HistoryReport& h : e.histories) {
        o << "<h4>" << Escape(h.label) << " (" << Escape(h.quantity) << ", " << Escape(h.unit) << ")</h4>\n";
        const int comparison = ++figure_number, residual = ++figure_number;
        o << "<figure>" << SvgWithUniqueIds(h.comparison_svg, "figure" + std::to_string(comparison))
          << "<figcaption>Figure " << comparison << ": " << Escape(h.label)
          << ": data (black" << SparseDataCaption(h)
          << "), model with the case file's coefficients (orange), with the " << (e.prediction ? "predicted" : "fitted")
          << " ones (blue)."
          << (h.time_shift_s != 0 ? " Model shifted by the fitted time shift " + Num(h.time_shift_s, 4) + " s." : "")
          << "</figcaption></figure>\n";
        o << "<figure>" << SvgWithUniqueIds(h.residual_svg, "figure" + std::to_string(residual))
          << "<figcaption>Figure " << residual << ": " << Escape(h.label)
          << ": model minus data.</figcaption></figure>\n";
        HtmlVerdicts(o, h, JudgedModel(e));
        HtmlMetricsTable(o, h);
      }
      o << "<p class=\"small\">Files:</p><table class=\"small\"><tr><th class=\"l\">role</th><th class=\"l\">path</th>"
           "<th class=\"l\">SHA-256</th></tr>\n";
      for (const FileProvenance& p : e.files)
        o << "<tr><td class=\"l\">" << Escape(p.role) << "</td><td class=\"l\">" << Escape(p.path)
          << "</td><td class=\"l\"><code>" << Escape(p.sha256) << "</code></td></tr>\n";
      o << "</table>\n";
    }
  }
  o << "<h2>Provenance</h2>\n<table class=\"small\"><tr><th class=\"l\">role</th><th class=\"l\">path</th><th class=\"l\">SHA-256</th></tr>\n";
  for (const FileProvenance& p : r.files)
    o << "<tr><td class=\"l\">" << Escape(p.role) << "</td><td class=\"l\">" << Escape(p.path)
      << "</td><td class=\"l\"><code>" << Escape(p.sha256) << "</code></td></tr>\n";
  o << "</table>\n</body></html>\n";
  return o.str();
}

std::string ReportMarkdown(const Report& r) {
  std::ostringstream o;
  o << "# " << r.title << "\n\ncablefit " << r.cablefit_version << " (commit " << r.git_commit << "), " << r.created_utc
    << ". Command: `" << r.command_line << "`. Figures are in index.html. Positive lag: the model leads.\n";
  for (const std::string& n : r.notes) o << "\n> " << n << "\n";
  MarkdownOverview(o, r);
  for (const FitReport& f : r.fits) {
    o << "\n## " << f.title << "\n\nFit `" << f.fit_dir << "`: " << (f.converged ? "converged" : "DID NOT CONVERGE")
      << " in " << f.iterations << " iterations, " << Num(f.wall_time_s, 3) << " s; cost " << Num(f.initial_cost, 6)
      << " -> " << Num(f.final_cost, 6) << " (" << f.termination << ").\n\n";
    for (const std::string& w : f.warnings) o << "- warning: " << w << "\n";
    o << "\n" << kCoefficientColumns << "\n\n| parameter | start | fitted | std error | 95% interval | handbook |\n|---|---|---|---|---|---|\n";
    for (const CoefficientRow& c : f.coefficients) {
      if (c.coefficient == "time_shift" && !c.free) continue;
      if (c.coefficient == "friction" && !c.free && c.value == 0) continue;
      std::string hb;
      for (const HandbookComparison& h : c.handbook) {
        if (!hb.empty()) hb += "; ";
        hb += h.source + " " + (h.high > h.low ? Num(h.low, 3) + "-" + Num(h.high, 3) : Num(h.value, 4));
        if (h.reynolds > 0) hb += " at Re " + Num(h.reynolds, 3);
      }
      o << "| " << c.name << UnitSuffix(c.unit) << (!c.free ? " (fixed)" : !c.identifiable ? " (n.i.)" : "")
        << " | " << Num(c.start) << " | " << Num(c.value, 5) << " | " << StdError(c) << " | "
        << Interval(c) << " | "
        << hb << " |\n";
    }
    if (const std::string note = AutocorrelationNote(f); !note.empty()) o << "\n" << note << "\n";
    for (const std::string& c : f.conventions) o << "\nConventions: " << c << ".\n";
    if (!f.correlation_names.empty()) {
      o << "\nCorrelation matrix:\n\n|  |";
      for (const std::string& n : f.correlation_names) o << " " << n << " |";
      o << "\n|---|";
      for (size_t b = 0; b < f.correlation_names.size(); ++b) o << "---|";
      o << "\n";
      for (size_t a = 0; a < f.correlation.size(); ++a) {
        o << "| " << f.correlation_names[a] << " |";
        for (double v : f.correlation[a]) o << " " << Num(v, 3) << " |";
        o << "\n";
      }
    }
    for (const ExperimentReport& e : f.experiments) {
      o << "\n### " << e.name << (e.prediction ? ": prediction (not in this fit)" : "") << "\n\n"
        << e.description << "\n\n";
      if (e.prediction) {
        o << "Simulated with the case file's coefficients and with this fit's where their group is this case's "
             "(\"fitted\" below: predicted); nothing fitted but a free clock:\n\n";
        for (const std::string& line : e.coefficients_applied) o << "- " << line << "\n";
        o << "\n";
      }
      for (const HistoryReport& h : e.histories) {
        o << "#### " << h.label << " (" << h.quantity << ", " << h.unit << ")\n\n| metric | case file | fitted |\n|---|---|---|\n";
        for (const MetricLine& line : kMetricLines)
          o << "| " << line.name << UnitSuffix(*line.unit ? line.unit : h.unit) << NoiseBandNote(h, line) << " | "
            << Num(h.handbook.*line.field)
            << " | " << Num(h.fitted.*line.field) << " |\n";
        o << "| Sprague-Geers M / P / C (dynamic part) | " << Num(h.handbook.sprague_geers.magnitude, 3) << " / "
          << Num(h.handbook.sprague_geers.phase, 3) << " / " << Num(h.handbook.sprague_geers.comprehensive, 3) << " | "
          << Num(h.fitted.sprague_geers.magnitude, 3) << " / " << Num(h.fitted.sprague_geers.phase, 3) << " / "
          << Num(h.fitted.sprague_geers.comprehensive, 3) << " |\n";
        o << "| Russell RM / RP / RC (dynamic part) | " << Num(h.handbook.russell.magnitude, 3) << " / "
          << Num(h.handbook.russell.phase, 3) << " / " << Num(h.handbook.russell.comprehensive, 3) << " | "
          << Num(h.fitted.russell.magnitude, 3) << " / " << Num(h.fitted.russell.phase, 3) << " / "
          << Num(h.fitted.russell.comprehensive, 3) << " |\n\n";
        if (!h.fitted.extrema.empty()) {
          o << "| extremum (fitted) | data time (s) | t_model - t_data (s) | amplitude error (%) | phase removed (%) |\n"
               "|---|---|---|---|---|\n";
          int k = 0;
          for (const ExtremumPair& p : h.fitted.extrema)
            o << "| " << (p.measured.maximum ? "maximum " : "minimum ") << ++k << " | " << Num(p.measured.time_s) << " | "
              << Num(p.time_error_s, 3) << " | " << Num(p.amplitude_error_pct, 3) << " | "
              << Num(p.amplitude_error_phase_removed_pct, 3) << " |\n";
          o << "\n";
        }
        const size_t cycles = std::min(h.handbook.cycles.size(), h.fitted.cycles.size());
        if (cycles > 0) {
          o << "| cycle of the data's (case file / fitted) | window (s) | data (" << h.unit << ") | error (% of "
            << Num(h.fitted.amplitude_reference, 3) << " " << h.unit << ") | t_model - t_data (s) | RMS error over the cycle ("
            << h.unit << ") |\n|---|---|---|---|---|---|\n";
          int maxima = 0, minima = 0;
          for (size_t k = 0; k < cycles; ++k) {
            const CycleErrors& a = h.handbook.cycles[k];
            const CycleErrors& b = h.fitted.cycles[k];
            o << "| " << (b.maximum ? "maximum " : "minimum ") << (b.maximum ? ++maxima : ++minima) << " | "
              << Num(b.t_start, 4) << " - " << Num(b.t_end, 4) << " | " << Num(b.measured, 4) << " | "
              << Pair(a.error_pct, b.error_pct) << " | " << Pair(a.time_error_s, b.time_error_s) << " | "
              << Pair(a.rms_error, b.rms_error) << " |\n";
          }
          o << "\n";
        }
      }
      o << "Summary:\n\n";
      o << "| history | lag (s) | NRMS | S&G M | S&G P | S&G C | Russell RC |\n|---|---|---|---|---|---|---|\n";
      for (const HistoryReport& h : e.histories)
        o << "| " << h.label << " (case file / fitted) | " << Pair(h.handbook.lag_s, h.fitted.lag_s) << " | "
          << Pair(h.handbook.normalised_rms_error, h.fitted.normalised_rms_error) << " | "
          << Pair(h.handbook.sprague_geers.magnitude, h.fitted.sprague_geers.magnitude) << " | "
          << Pair(h.handbook.sprague_geers.phase, h.fitted.sprague_geers.phase) << " | "
          << Pair(h.handbook.sprague_geers.comprehensive, h.fitted.sprague_geers.comprehensive) << " | "
          << Pair(h.handbook.russell.comprehensive, h.fitted.russell.comprehensive) << " |\n";
      o << "\n";
      for (const FileProvenance& p : e.files) o << "- " << p.role << ": `" << p.path << "` sha256 " << p.sha256 << "\n";
    }
  }
  o << "\n## Provenance\n\n";
  for (const FileProvenance& p : r.files) o << "- " << p.role << ": `" << p.path << "` sha256 " << p.sha256 << "\n";
  return o.str();
}

void WriteReport(const std::string& dir, const Report& report) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create report directory '" + dir + "': " + ec.message());
  const std::filesystem::path base(dir);
  // Render everything before writing anything, so that a failure leaves no mixed set.
  const std::string html = ReportHtml(report), md = ReportMarkdown(report), js = ReportJson(report);
  WriteFileAtomically((base / "metrics.json").string(), js);
  WriteFileAtomically((base / "report.md").string(), md);
  WriteFileAtomically((base / "index.html").string(), html);
}

}  // namespace cablefit
