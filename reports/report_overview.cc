// The report's overview (reports/report_overview.h), as HTML and as Markdown.
#include "reports/report_overview.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "reports/report_text.h"

namespace cablefit {

namespace {

using report_text::Escape;
using report_text::Num;
using report_text::UnitSuffix;

double IntervalLow(const CoefficientRow& c) {
  return std::isfinite(c.ci95_autocorrelated_low) ? c.ci95_autocorrelated_low : c.ci95_low;
}
double IntervalHigh(const CoefficientRow& c) {
  return std::isfinite(c.ci95_autocorrelated_high) ? c.ci95_autocorrelated_high : c.ci95_high;
}

bool Listed(const CoefficientRow& c) { return c.free && c.coefficient != "time_shift"; }

// One history's row, as text cells (HTML-escaped where `html`).
struct HistoryRow {
  std::string fit, experiment, history, model;
  std::string lag, peak, rms, beyond_noise, rms_over_sigma, snr;
  bool low_snr = false;
  const Verdict* verdict = nullptr;       // the judged model's
  const Verdict* case_verdict = nullptr;  // the case file's coefficients'
};

std::vector<HistoryRow> HistoryRows(const Report& r) {
  std::vector<HistoryRow> rows;
  for (const FitReport& f : r.fits)
    for (const ExperimentReport& e : f.experiments)
      for (const HistoryReport& h : e.histories) {
        HistoryRow row;
        row.fit = f.title;
        row.experiment = e.name;
        row.history = h.label + UnitSuffix(h.unit);
        row.model = JudgedModel(e);
        const ComparisonMetrics& m = h.fitted;
        row.lag = Num(m.lag_s, 3);
        row.peak = m.amplitude_reference > 0 ? Num(100.0 * m.peak_error / m.amplitude_reference, 3) : "-";
        row.rms = Num(100.0 * h.fitted_verdict.error, 3);
        row.beyond_noise = Num(100.0 * h.fitted_verdict.beyond_noise, 3);
        const double rms = h.fitted_verdict_inputs.rms_at_samples;
        row.rms_over_sigma = std::isfinite(h.sigma) && h.sigma > 0 ? Num(rms / h.sigma, 3) : "-";
        if (std::isfinite(h.sigma) && h.sigma > 0 && h.sigma_estimated) row.rms_over_sigma += " (est.)";
        row.snr = Num(m.signal_to_noise, 3);
        row.low_snr = m.signal_to_noise < kLowSignalToNoise;
        row.verdict = &h.fitted_verdict;
        row.case_verdict = &h.handbook_verdict;
        rows.push_back(row);
      }
  return rows;
}

std::string Percent(double fraction) { return Num(100.0 * fraction, 3) + "%"; }

// "Of 12 histories, the fitted or predicted model is within 5% on 9 and outside on 2; 1
// has no verdict."
std::string Summary(const Report& r, const std::vector<HistoryRow>& rows) {
  int within = 0, outside = 0, undetermined = 0, none = 0;
  for (const HistoryRow& row : rows) {
    if (row.verdict->kind == VerdictKind::kWithin) ++within;
    else if (row.verdict->kind == VerdictKind::kOutside) ++outside;
    else if (row.verdict->kind == VerdictKind::kUndetermined) ++undetermined;
    else ++none;
  }
  std::ostringstream o;
  o << "Of " << rows.size() << " histor" << (rows.size() == 1 ? "y" : "ies")
    << ", the fitted (or, in a prediction, the predicted) model is within the tolerance of " << Percent(r.tolerance)
    << " on " << within << " and outside it on " << outside;
  if (undetermined > 0) o << "; on " << undetermined << " the data's noise cannot tell";
  if (none > 0) o << "; " << none << " could not be judged";
  o << ". The verdict is on the RMS error at the data's samples as a share of each history's amplitude "
       "reference (its steady tension, else the data's range), less the data's noise where the experiment file "
       "gives its sigma, with that subtraction's own uncertainty (report --tolerance; docs/report-format.md, "
       "\"Verdict\").";
  return o.str();
}

const char* VerdictClass(const Verdict& v) {
  return v.kind == VerdictKind::kWithin ? "ok" : v.kind == VerdictKind::kOutside ? "bad" : "small";
}

std::string RangeText(const CoefficientRow& c) {
  double lo = 0, hi = 0;
  if (!HandbookRange(c, &lo, &hi)) return "-";
  return lo == hi ? Num(lo, 4) : Num(lo, 3) + " - " + Num(hi, 3);
}

std::string IntervalText(const CoefficientRow& c) {
  if (!std::isfinite(IntervalLow(c))) return "-";
  return "[" + Num(IntervalLow(c), 4) + ", " + Num(IntervalHigh(c), 4) + "]";
}

}  // namespace

bool HandbookRange(const CoefficientRow& c, double* low, double* high) {
  bool any = false;
  for (const HandbookComparison& h : c.handbook) {
    if (!std::isfinite(h.value) && !(std::isfinite(h.low) && std::isfinite(h.high))) continue;
    const double lo = std::isfinite(h.low) && h.high > h.low ? h.low : h.value;
    const double hi = std::isfinite(h.high) && h.high > h.low ? h.high : h.value;
    if (!std::isfinite(lo) || !std::isfinite(hi)) continue;
    *low = any ? std::min(*low, lo) : lo;
    *high = any ? std::max(*high, hi) : hi;
    any = true;
  }
  return any;
}

std::string HandbookRelation(const CoefficientRow& c) {
  double lo = 0, hi = 0;
  if (!c.identifiable || !HandbookRange(c, &lo, &hi)) return "";
  double a = IntervalLow(c), b = IntervalHigh(c);
  if (!std::isfinite(a) || !std::isfinite(b)) a = b = c.value;
  if (!std::isfinite(a)) return "";
  if (b < lo) return "below";
  if (a > hi) return "above";
  return "consistent";
}

const char* JudgedModel(const ExperimentReport& e) { return e.prediction ? "predicted" : "fitted"; }

void HtmlOverview(std::ostream& o, const Report& r) {
  const std::vector<HistoryRow> rows = HistoryRows(r);
  o << "<h2 id=\"overview\">Overview</h2>\n<p>" << Escape(Summary(r, rows)) << "</p>\n";
  // One block of rows per fit, under a row naming it: the fit's title once, not per row.
  o << "<table><tr><th class=\"l\">experiment</th><th class=\"l\">history</th><th>lag (s; +: model leads)</th>"
       "<th>peak error (%)</th><th>RMS error (%)</th><th>beyond the noise (%)</th><th>RMS / sigma</th>"
       "<th>signal / noise</th><th class=\"l\">verdict</th><th class=\"l\">with the case file's coefficients</th></tr>\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const HistoryRow& row = rows[i];
    if (i == 0 || rows[i - 1].fit != row.fit)
      o << "<tr><th class=\"l\" colspan=\"10\">" << Escape(row.fit) << "</th></tr>\n";
    o << "<tr><td class=\"l\">" << Escape(row.experiment) << (row.model == std::string("predicted") ? " (prediction)" : "")
      << "</td><td class=\"l\">" << Escape(row.history) << "</td><td>" << row.lag << "</td><td>" << row.peak
      << "</td><td>" << row.rms << "</td><td>" << row.beyond_noise << "</td><td>" << Escape(row.rms_over_sigma)
      << "</td><td" << (row.low_snr ? " class=\"bad\"" : "") << ">" << row.snr << "</td><td class=\"l "
      << VerdictClass(*row.verdict) << "\">" << VerdictName(row.verdict->kind) << "</td><td class=\"l "
      << VerdictClass(*row.case_verdict) << "\">" << VerdictName(row.case_verdict->kind) << "</td></tr>\n";
  }
  o << "</table>\n<p class=\"small\">Errors as a share of each history's amplitude reference (named in its "
       "verdict below); peak error: the model's largest excursion minus the data's. RMS / sigma near 1: the "
       "misfit is the size of the noise (est.: sigma estimated from these residuals, so near 1 by construction). "
       "Signal / noise: the RMS of the data's dynamic part over sigma; below "
    << Num(kLowSignalToNoise, 2) << " (red) the lag, correlations and settling time say little.</p>\n";

  o << "<table><tr><th class=\"l\">coefficient</th><th>start (case file)</th><th>fitted</th>"
       "<th>95% interval</th><th>handbook range</th><th class=\"l\">fitted vs handbook</th></tr>\n";
  for (const FitReport& f : r.fits) {
    bool named = false;
    for (const CoefficientRow& c : f.coefficients) {
      if (!Listed(c)) continue;
      if (!named) o << "<tr><th class=\"l\" colspan=\"6\">" << Escape(f.title) << "</th></tr>\n";
      named = true;
      const std::string relation = HandbookRelation(c);
      o << "<tr><td class=\"l\">" << Escape(c.name + UnitSuffix(c.unit)) << (c.identifiable ? "" : " (not identifiable)")
        << "</td><td>" << Num(c.start) << "</td><td>" << Num(c.value, 5) << "</td><td>" << IntervalText(c)
        << "</td><td>" << RangeText(c) << "</td><td class=\"l"
        << (relation == "consistent" ? " ok" : relation.empty() ? "" : " bad") << "\">"
        << (relation.empty() ? "-" : relation) << "</td></tr>\n";
    }
  }
  o << "</table>\n<p class=\"small\">Handbook: the entries of the handbook file for this cable or sphere, at the "
       "experiment's Reynolds numbers (each fit's section lists them with their sources); consistent: the 95% "
       "interval meets the range.</p>\n";
}

void MarkdownOverview(std::ostream& o, const Report& r) {
  const std::vector<HistoryRow> rows = HistoryRows(r);
  o << "\n## Overview\n\n" << Summary(r, rows) << "\n\n";
  o << "| fit | experiment | history | model | lag (s) | peak error (%) | RMS error (%) | beyond the noise (%) | "
       "RMS / sigma | signal / noise | verdict | case file's coefficients |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const HistoryRow& row : rows)
    o << "| " << row.fit << " | " << row.experiment << " | " << row.history << " | " << row.model << " | " << row.lag
      << " | " << row.peak << " | " << row.rms << " | " << row.beyond_noise << " | " << row.rms_over_sigma << " | "
      << row.snr << (row.low_snr ? " (low)" : "") << " | " << VerdictName(row.verdict->kind) << " | "
      << VerdictName(row.case_verdict->kind) << " |\n";
  o << "\n| fit | coefficient | start (case file) | fitted | 95% interval | handbook range | fitted vs handbook |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const FitReport& f : r.fits)
    for (const CoefficientRow& c : f.coefficients) {
      if (!Listed(c)) continue;
      const std::string relation = HandbookRelation(c);
      o << "| " << f.title << " | " << c.name << UnitSuffix(c.unit) << (c.identifiable ? "" : " (not identifiable)")
        << " | " << Num(c.start) << " | " << Num(c.value, 5) << " | " << IntervalText(c) << " | " << RangeText(c)
        << " | " << (relation.empty() ? "-" : relation) << " |\n";
    }
}

}  // namespace cablefit
