// Merging a campaign's task results (see campaign_merge.h).
#include "campaign/campaign_merge.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>

#include <nlohmann/json.hpp>

#include "fit/bootstrap.h"
#include "fit/json_number.h"
#include "fit/parameter_layout.h"
#include "reports/figures.h"
#include "src/atomic_file.h"
#include "src/error.h"
#include "src/result_writer.h"
#include "src/toml_section.h"

namespace cablefit {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

double Value(const json& j) { return j.is_number() ? j.get<double>() : kNotGiven; }
std::string Text(double x) { return std::isfinite(x) ? FormatDouble(x) : ""; }  // exact: the CSV's
// For people (the report): 6 significant digits, "-" for none.
std::string Shown(double x) { return std::isfinite(x) ? FormatNumber(x, 6) : std::string("-"); }

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string Html(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

json ReadResult(const std::string& path) {
  std::ifstream in(path);
  try {
    return json::parse(in).at("result");
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed task result: " + e.what());
  }
}

// A figure inlined in the report, or nothing where it has nothing to draw (a summary
// that does not move over the grid is in the table).
std::string Svg(const Figure& figure, const std::string& id) {
  if (figure.series.empty()) return "";
  return "<figure>" + SvgWithUniqueIds(RenderSvg(figure), id) + "</figure>\n";
}

// The replicates' empirical distribution function, as steps, with the fit's value.
Figure BootstrapFigure(const std::string& parameter, const std::string& unit, std::vector<double> v, double fitted) {
  std::sort(v.begin(), v.end());
  Figure f;
  f.title = parameter + ": bootstrap replicates";
  f.x_label = parameter.substr(0, parameter.find(' ')) + " (" + unit + ")";
  f.y_label = "fraction of replicates at or below";
  FigureSeries steps{"replicates", SeriesStyle::kFitted, {}, {}};
  for (size_t i = 0; i < v.size(); ++i) {
    steps.x.insert(steps.x.end(), {v[i], v[i]});
    steps.y.insert(steps.y.end(), {double(i) / double(v.size()), double(i + 1) / double(v.size())});
  }
  f.series.push_back(steps);
  if (std::isfinite(fitted)) f.series.push_back({"the fit's value", SeriesStyle::kData, {fitted, fitted}, {0.0, 1.0}});
  return f;
}

// A sweep's summary over its grid (sorted); none where it does not move.
Figure SweepFigure(const std::string& key, const std::string& item, const std::string& unit, std::vector<double> x,
                   std::vector<double> y) {
  std::vector<size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
  Figure f;
  f.title = item + " over " + key;
  f.x_label = key;
  f.y_label = item + " (" + unit + ")";
  FigureSeries s{"simulated", SeriesStyle::kFitted, {}, {}};
  double lo = INFINITY, hi = -INFINITY;
  for (size_t k : order) {
    s.x.push_back(x[k]);
    s.y.push_back(y[k]);
    if (std::isfinite(y[k])) lo = std::min(lo, y[k]), hi = std::max(hi, y[k]);
  }
  if (x.size() >= 2 && hi > lo) f.series.push_back(s);
  return f;
}

struct Row {
  int task_id;
  std::string task, kind, group, item;
  double x = kNotGiven, value = kNotGiven, std_error = kNotGiven, low = kNotGiven, high = kNotGiven;
  std::string unit;
};

}  // namespace

std::vector<double> GridDerivative(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
  std::vector<double> slope(x.size(), kNotGiven);
  if (x.size() < 2) return slope;
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t lo = order[k == 0 ? 0 : k - 1], hi = order[k + 1 == order.size() ? k : k + 1];
    slope[order[k]] = (y[hi] - y[lo]) / (x[hi] - x[lo]);
  }
  return slope;
}

namespace {

MergeSummary Merge(const std::string& dir) {
  const CampaignManifest manifest = ReadManifest(dir);
  const std::vector<TaskStatus> states = CampaignStatus(dir);
  MergeSummary summary;
  summary.tasks = static_cast<int>(states.size());
  std::map<std::string, json> fits;           // by fit name
  std::map<std::string, json> replicates;     // by fit name: list of results
  std::map<std::string, json> starts;         // by fit name: its start tasks' outcomes
  std::map<std::string, json> predictions;    // by predict name
  std::map<std::string, json> sweeps;         // by sweep name
  std::vector<Row> rows;
  json unfinished = json::array();
  for (const TaskStatus& s : states) {
    const CampaignTask& t = s.task;
    if (s.state != TaskState::kDone) {
      summary.unfinished.push_back(s);
      unfinished.push_back({{"id", t.id}, {"task", t.name}, {"state", TaskStateName(s.state)}, {"message", s.message}});
      continue;
    }
    ++summary.done;
    const std::string path = TaskDirectory(dir, t) + "/result.json";
    const json r = ReadResult(path);
    const std::string kind = TaskKindName(t.kind);
    try {
    switch (t.kind) {
      case TaskKind::kFit:
        fits[t.group] = r;
        for (const json& p : r.at("parameters"))
          if (p.at("free").get<bool>())
            rows.push_back({t.id, t.name, kind, t.group, p.at("name").get<std::string>(), kNotGiven, Value(p.at("value")),
                            Value(p.at("std_error")), Value(p.at("ci95_low")), Value(p.at("ci95_high")),
                            p.at("unit").get<std::string>()});
        break;
      case TaskKind::kStart:
        starts[t.group].push_back(r);
        rows.push_back({t.id, t.name, kind, t.group, "negative_log_likelihood", kNotGiven,
                        Value(r.at("negative_log_likelihood")), kNotGiven, kNotGiven, kNotGiven, "1"});
        break;
      case TaskKind::kBootstrap: {
        replicates[t.group].push_back(r);
        const json& names = r.at("parameters");
        for (size_t i = 0; i < names.size(); ++i)
          if (r.at("free").at(i).get<bool>())
            rows.push_back({t.id, t.name, kind, t.group, names.at(i).get<std::string>(), kNotGiven, Value(r.at("values").at(i)),
                          kNotGiven, kNotGiven, kNotGiven, ""});
        break;
      }
      case TaskKind::kPredict:
        predictions[t.group].push_back(r);
        for (const json& h : r.at("histories"))
          for (const char* item : {"rms_error", "max_abs_error", "rms_over_sigma"})
            rows.push_back({t.id, t.name, kind, t.group,
                            r.at("experiment").get<std::string>() + "/" + h.at("label").get<std::string>() + " " + item,
                            kNotGiven, Value(h.at(item)), kNotGiven, kNotGiven, kNotGiven,
                            std::string(item) == "rms_over_sigma" ? "1" : h.at("unit").get<std::string>()});
        break;
      case TaskKind::kSweep:
        sweeps[t.group].push_back(r);
        for (const json& entry : r.at("summary"))
          rows.push_back({t.id, t.name, kind, t.group, entry.at(0).get<std::string>(), Value(r.at("value")), Value(entry.at(1)),
                          kNotGiven, kNotGiven, kNotGiven, entry.at(2).get<std::string>()});
        break;
    }
    } catch (const json::exception& e) {
      throw InputError(path + ": malformed task result: " + e.what());
    }
  }

  // The bootstrap's summaries, by fit/bootstrap.h's own rule.
  json fits_json = json::object();
  std::map<std::string, std::vector<std::vector<double>>> replicate_values;  // per fit: per replicate (empty: failed)
  std::vector<TableDataset> datasets;
  for (auto& [name, fit] : fits) {
    json entry = fit;
    std::vector<std::string> parameter_names, units;
    std::vector<double> value, std_error, low, high;
    Layout layout;
    for (const json& p : fit.at("parameters")) {
      parameter_names.push_back(p.at("name").get<std::string>());
      units.push_back(p.at("unit").get<std::string>());
      value.push_back(Value(p.at("value")));
      std_error.push_back(Value(p.at("std_error")));
      low.push_back(Value(p.at("ci95_low")));
      high.push_back(Value(p.at("ci95_high")));
      Parameter parameter;
      parameter.free = p.at("free").get<bool>();
      layout.parameters.push_back(parameter);
    }
    const std::string g = "fits/" + name + "/";
    datasets.push_back({g + "parameter", {parameter_names.size()}, {}, parameter_names, "", "parameter names"});
    datasets.push_back({g + "unit", {units.size()}, {}, units, "", "each parameter's unit"});
    datasets.push_back({g + "value", {value.size()}, value, {}, "various (see unit)", "fitted value"});
    datasets.push_back({g + "std_error", {value.size()}, std_error, {}, "various (see unit)", "standard error"});
    datasets.push_back({g + "ci95_low", {value.size()}, low, {}, "various (see unit)", "95% interval, lower end"});
    datasets.push_back({g + "ci95_high", {value.size()}, high, {}, "various (see unit)", "95% interval, upper end"});
    if (replicates.count(name)) {
      std::vector<std::vector<double>> fitted;
      std::vector<double> matrix;
      int converged = 0;
      for (const json& r : replicates[name]) {
        if (r.at("parameters").get<std::vector<std::string>>() != parameter_names)
          throw InputError(dir + ": bootstrap replicate " + std::to_string(r.at("replicate").get<int>()) + " of " +
                           name + " has other parameters than its fit");
        std::vector<double> v;
        if (r.at("converged").get<bool>()) {
          ++converged;
          for (const json& x : r.at("values")) v.push_back(Value(x));
          if (v.size() != parameter_names.size())
            throw InputError(dir + ": bootstrap replicate " + std::to_string(r.at("replicate").get<int>()) + " of " +
                             name + " has " + std::to_string(v.size()) + " values for " +
                             std::to_string(parameter_names.size()) + " parameters");
        }
        for (size_t i = 0; i < parameter_names.size(); ++i) matrix.push_back(v.empty() ? kNotGiven : v[i]);
        fitted.push_back(v);
      }
      BootstrapResult b;
      SummarizeBootstrap(layout, fitted, &b);
      replicate_values[name] = fitted;
      json summary_json = {{"replicates", replicates[name].size()}, {"converged", converged}, {"std_error", json::array()},
                           {"ci95_low", json::array()}, {"ci95_high", json::array()}};
      for (size_t i = 0; i < parameter_names.size(); ++i) {
        summary_json["std_error"].push_back(JsonNumber(b.std_error[i]));
        summary_json["ci95_low"].push_back(JsonNumber(b.ci95_low[i]));
        summary_json["ci95_high"].push_back(JsonNumber(b.ci95_high[i]));
        if (layout.parameters[i].free)
          rows.push_back({0, "bootstrap." + name, "bootstrap_summary", name, parameter_names[i], kNotGiven,
                          kNotGiven, b.std_error[i], b.ci95_low[i], b.ci95_high[i], units[i]});
      }
      entry["bootstrap"] = summary_json;
      datasets.push_back({g + "bootstrap/values", {replicates[name].size(), parameter_names.size()}, matrix, {},
                          "various (see unit)", "each replicate's fitted values (NaN: did not converge)"});
      datasets.push_back({g + "bootstrap/std_error", {parameter_names.size()}, b.std_error, {}, "various (see unit)",
                          "replicates' standard deviation"});
      datasets.push_back({g + "bootstrap/ci95_low", {parameter_names.size()}, b.ci95_low, {}, "various (see unit)",
                          "replicates' 2.5% quantile"});
      datasets.push_back({g + "bootstrap/ci95_high", {parameter_names.size()}, b.ci95_high, {}, "various (see unit)",
                          "replicates' 97.5% quantile"});
    }
    if (starts.count(name)) {
      json list = json::array();
      for (const json& o : starts[name])
        list.push_back({{"negative_log_likelihood", o.at("negative_log_likelihood")}, {"converged", o.at("converged")},
                        {"iterations", o.at("iterations")}, {"failure", o.at("failure")}});
      entry["start_outcomes"] = list;
    }
    fits_json[name] = entry;
  }

  json sweeps_json = json::object();
  for (auto& [name, points] : sweeps) {
    std::vector<double> x;
    for (const json& p : points) x.push_back(Value(p.at("value")));
    json entry = {{"key", points.at(0).at("key")}, {"values", x}, {"summaries", json::object()}};
    const std::string g = "sweeps/" + name + "/";
    datasets.push_back({g + "value", {x.size()}, x, {}, "as the case file's key", points.at(0).at("key").get<std::string>()});
    for (size_t k = 0; k < points.at(0).at("summary").size(); ++k) {
      const std::string item = points.at(0).at("summary").at(k).at(0).get<std::string>();
      const std::string unit = points.at(0).at("summary").at(k).at(2).get<std::string>();
      std::vector<double> y, elasticity;
      for (const json& p : points) y.push_back(Value(p.at("summary").at(k).at(1)));
      const std::vector<double> slope = GridDerivative(x, y);
      for (size_t i = 0; i < x.size(); ++i) elasticity.push_back(y[i] != 0.0 ? x[i] / y[i] * slope[i] : kNotGiven);
      json s = {{"unit", unit}, {"value", json::array()}, {"derivative", json::array()}, {"elasticity", json::array()}};
      for (size_t i = 0; i < x.size(); ++i) {
        s["value"].push_back(JsonNumber(y[i]));
        s["derivative"].push_back(JsonNumber(slope[i]));
        s["elasticity"].push_back(JsonNumber(elasticity[i]));
      }
      entry["summaries"][item] = s;
      datasets.push_back({g + item + "/value", {y.size()}, y, {}, unit, item});
      datasets.push_back({g + item + "/derivative", {y.size()}, slope, {}, unit + " per unit of the key", "d " + item + " / d key"});
      datasets.push_back({g + item + "/elasticity", {y.size()}, elasticity, {}, "1", "(key / value) d value / d key"});
    }
    sweeps_json[name] = entry;
  }
  json predictions_json = json::object();
  for (auto& [name, list] : predictions) {
    predictions_json[name] = list;
    std::vector<std::string> labels;
    std::vector<double> rms, largest;
    for (const json& p : list)
      for (const json& h : p.at("histories")) {
        labels.push_back(p.at("experiment").get<std::string>() + "/" + h.at("label").get<std::string>());
        rms.push_back(Value(h.at("rms_error")));
        largest.push_back(Value(h.at("max_abs_error")));
      }
    const std::string g = "predictions/" + name + "/";
    datasets.push_back({g + "history", {labels.size()}, {}, labels, "", "experiment/history"});
    datasets.push_back({g + "rms_error", {rms.size()}, rms, {}, "the history's", "RMS of model - data"});
    datasets.push_back({g + "max_abs_error", {largest.size()}, largest, {}, "the history's", "largest |model - data|"});
  }
  std::vector<std::string> task_names, task_states;
  for (const TaskStatus& s : states) {
    task_names.push_back(s.task.name);
    task_states.push_back(TaskStateName(s.state));
  }
  datasets.push_back({"tasks/name", {task_names.size()}, {}, task_names, "", "task names, by id"});
  datasets.push_back({"tasks/state", {task_states.size()}, {}, task_states, "", "done, running, failed or missing"});

  const json merged = {{"format", "cablefit-campaign-merged"}, {"format_version", 1}, {"campaign", manifest.name},
                       {"tasks", summary.tasks}, {"done", summary.done}, {"unfinished", unfinished},
                       {"fits", fits_json}, {"predictions", predictions_json}, {"sweeps", sweeps_json}};
  const std::string out = dir + "/merged";
  fs::create_directories(out);
  WriteFileAtomically(out + "/campaign.json", merged.dump(2) + "\n");

  std::string csv = "task_id,task,kind,group,item,x,value,std_error,ci95_low,ci95_high,unit\n";
  for (const Row& r : rows)
    csv += std::to_string(r.task_id) + "," + CsvField(r.task) + "," + r.kind + "," + CsvField(r.group) + "," +
           CsvField(r.item) + "," + Text(r.x) + "," + Text(r.value) + "," + Text(r.std_error) + "," + Text(r.low) +
           "," + Text(r.high) + "," + CsvField(r.unit) + "\n";
  WriteFileAtomically(out + "/campaign.csv", csv);
  WriteTablesHdf5(out + "/campaign.h5", {{"format", "cablefit-campaign-merged"}, {"campaign", manifest.name}}, datasets);

  // The report: a table per kind of work.
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>cablefit campaign " +
                     Html(manifest.name) + "</title><style>body{font-family:sans-serif;max-width:70em;margin:2em auto}"
                     "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:.2em .6em;"
                     "text-align:right}td:first-child,th:first-child{text-align:left}.bad{color:#b00}</style></head>"
                     "<body>\n<h1>Campaign " + Html(manifest.name) + "</h1>\n<p>" + std::to_string(summary.done) + " of " +
                     std::to_string(summary.tasks) + " tasks done.</p>\n";
  if (!summary.unfinished.empty()) {
    html += "<p class=\"bad\">Not done, so missing from every table below:</p><ul>\n";
    for (const TaskStatus& s : summary.unfinished)
      html += "<li class=\"bad\">" + Html(s.task.name) + ": " + TaskStateName(s.state) +
              (s.message.empty() ? "" : " (" + Html(s.message) + ")") + "</li>\n";
    html += "</ul>\n";
  }
  auto cell = [](double x) { return "<td>" + Shown(x) + "</td>"; };
  for (auto& [name, fit] : fits_json.items()) {
    html += "<h2>Fit " + Html(name) + "</h2>\n<p>" + (fit.at("converged").get<bool>() ? "converged" : "<span class=\"bad\">did not converge</span>") +
            "</p>\n<table><tr><th>parameter</th><th>value</th><th>std error</th><th>95% interval</th>";
    const bool bootstrap = fit.contains("bootstrap");
    if (bootstrap) html += "<th>bootstrap std error</th><th>bootstrap 95% interval</th>";
    html += "</tr>\n";
    for (size_t i = 0; i < fit.at("parameters").size(); ++i) {
      const json& p = fit.at("parameters").at(i);
      if (!p.at("free").get<bool>()) continue;
      html += "<tr><td>" + Html(p.at("name").get<std::string>()) + "</td>" + cell(Value(p.at("value"))) +
              cell(Value(p.at("std_error"))) + "<td>[" + Shown(Value(p.at("ci95_low"))) + ", " + Shown(Value(p.at("ci95_high"))) + "]</td>";
      if (bootstrap) {
        const json& b = fit.at("bootstrap");
        html += cell(Value(b.at("std_error").at(i))) + "<td>[" + Shown(Value(b.at("ci95_low").at(i))) + ", " +
                Shown(Value(b.at("ci95_high").at(i))) + "]</td>";
      }
      html += "</tr>\n";
    }
    html += "</table>\n";
    if (bootstrap) {
      html += "<p>Bootstrap: " + std::to_string(fit.at("bootstrap").at("converged").get<int>()) + " of " +
              std::to_string(fit.at("bootstrap").at("replicates").get<int>()) +
              " replicates converged; fewer than a few hundred give rough quantiles.</p>\n";
      const std::vector<std::vector<double>>& values = replicate_values[name];
      for (size_t i = 0; i < fit.at("parameters").size(); ++i) {
        const json& p = fit.at("parameters").at(i);
        std::vector<double> v;
        for (const std::vector<double>& r : values)
          if (!r.empty() && std::isfinite(r.at(i))) v.push_back(r.at(i));
        if (!p.at("free").get<bool>() || v.size() < 2) continue;
        html += Svg(BootstrapFigure(p.at("name").get<std::string>(), p.at("unit").get<std::string>(), v,
                                    Value(p.at("value"))),
                    "bootstrap-" + name + "-" + std::to_string(i));
      }
    }
  }
  for (auto& [name, list] : predictions_json.items()) {
    html += "<h2>Prediction " + Html(name) + "</h2>\n<table><tr><th>history</th><th>RMS error</th><th>largest error</th>"
            "<th>RMS / sigma</th><th>unit</th></tr>\n";
    for (const json& p : list)
      for (const json& h : p.at("histories"))
        html += "<tr><td>" + Html(p.at("experiment").get<std::string>() + "/" + h.at("label").get<std::string>()) + "</td>" +
                cell(Value(h.at("rms_error"))) + cell(Value(h.at("max_abs_error"))) + cell(Value(h.at("rms_over_sigma"))) +
                "<td>" + Html(h.at("unit").get<std::string>()) + "</td></tr>\n";
    html += "</table>\n";
  }
  for (auto& [name, sweep] : sweeps_json.items()) {
    html += "<h2>Sweep " + Html(name) + " over " + Html(sweep.at("key").get<std::string>()) +
            "</h2>\n<table><tr><th>summary</th><th>unit</th>";
    for (const json& x : sweep.at("values")) html += "<th>" + Shown(Value(x)) + "</th>";
    html += "<th>elasticity (mid-grid)</th></tr>\n";
    for (auto& [item, s] : sweep.at("summaries").items()) {
      html += "<tr><td>" + Html(item) + "</td><td>" + Html(s.at("unit").get<std::string>()) + "</td>";
      for (const json& y : s.at("value")) html += cell(Value(y));
      html += cell(Value(s.at("elasticity").at(s.at("elasticity").size() / 2))) + "</tr>\n";
    }
    html += "</table>\n";
    int k = 0;
    for (auto& [item, s] : sweep.at("summaries").items()) {
      std::vector<double> x, y;
      for (const json& v : sweep.at("values")) x.push_back(Value(v));
      for (const json& v : s.at("value")) y.push_back(Value(v));
      html += Svg(SweepFigure(sweep.at("key").get<std::string>(), item, s.at("unit").get<std::string>(), x, y),
                  "sweep-" + name + "-" + std::to_string(k++));
    }
  }
  html += "<p>Tables: campaign.csv, campaign.json and campaign.h5 beside this page.</p>\n</body></html>\n";
  WriteFileAtomically(out + "/index.html", html);
  return summary;
}

}  // namespace

MergeSummary MergeCampaign(const std::string& dir) {
  try {
    return Merge(dir);
  } catch (const nlohmann::json::exception& e) {  // a result that reads but does not fit the others
    throw InputError(dir + ": the tasks' results do not fit together: " + e.what());
  }
}

}  // namespace cablefit
