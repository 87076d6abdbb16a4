// See time_shift_scan.h.
#include "fit/time_shift_scan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fit/coefficient_table.h"
#include "src/model_sampler.h"

namespace cablefit {
namespace {

// The median spacing, not the smallest: digitized and jittered times come in clusters a
// millisecond apart that carry no more bandwidth than the record's typical spacing.
int GridPoints(const MeasuredHistory& h, double lower, double upper) {
  std::vector<double> gaps;
  for (size_t i = 1; i < h.time_s.size(); ++i) gaps.push_back(h.time_s[i] - h.time_s[i - 1]);
  double spacing = std::numeric_limits<double>::infinity();
  if (!gaps.empty()) {
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    spacing = gaps[gaps.size() / 2];
  }
  const double range = upper - lower;
  const double step = std::min(range / 100, spacing / 2);
  const double points = std::ceil(range / step) + 1;
  return static_cast<int>(std::clamp(points, 101.0, static_cast<double>(kMaxScanPoints)));
}

}  // namespace

std::vector<TimeShiftScan> ScanTimeShifts(const std::vector<Experiment>& experiments, Layout* layout,
                                          std::ostream* progress) {
  std::vector<TimeShiftScan> scans;
  for (size_t e = 0; e < experiments.size(); ++e) {
    const Experiment& experiment = experiments[e];
    const std::vector<int>& ids = layout->blocks[e];
    // The requests of every scanned history, grid point by grid point.
    struct Pending {
      size_t history, first_request;
      int points;
      double lower, upper;
    };
    std::vector<Pending> pending;
    std::vector<SampleRequest> requests;
    for (size_t h = 0; h < experiment.histories.size(); ++h) {
      const Parameter& shift = layout->parameters[ids[kNumCoefficients + h]];
      if (!shift.free) continue;
      const MeasuredHistory& history = experiment.histories[h];
      const double lower = shift.bounds.lower, upper = shift.bounds.upper;
      const int points = GridPoints(history, lower, upper);
      pending.push_back({h, requests.size(), points, lower, upper});
      for (int j = 0; j < points; ++j) {
        const double s = lower + (upper - lower) * j / (points - 1);
        for (double t : history.time_s) requests.push_back({history.quantity, t - s});
      }
      // And the start value itself, for the comparison.
      for (double t : history.time_s) requests.push_back({history.quantity, t - shift.start});
    }
    if (pending.empty()) continue;
    Coefficients<double> c;
    double* fields[kNumCoefficients] = {&c.EA, &c.Cn, &c.Ct, &c.Cm, &c.CD, &c.CLm};
    for (int k = 0; k < kNumCoefficients; ++k) *fields[k] = layout->parameters[ids[k]].start;
    std::vector<double> model;
    try {
      model = SampleModel(experiment.spec, c, requests).value;
    } catch (const std::exception&) {
      continue;  // the fit itself reports why the model fails at the start values
    }
    for (const Pending& p : pending) {
      const MeasuredHistory& history = experiment.histories[p.history];
      Parameter& shift = layout->parameters[ids[kNumCoefficients + p.history]];
      const size_t n = history.time_s.size();
      auto cost_at = [&](size_t first) {
        double sum = 0;
        for (size_t i = 0; i < n; ++i) sum += std::pow(history.value[i] - model[first + i], 2);
        return sum;
      };
      TimeShiftScan scan;
      scan.history = experiment.name + "/" + history.label;
      scan.lower_s = p.lower;
      scan.upper_s = p.upper;
      scan.points = p.points;
      scan.start_s = shift.start;
      scan.start_cost = cost_at(p.first_request + p.points * n);
      // The start stays unless a grid point does better (or the start cannot be evaluated).
      scan.best_s = shift.start;
      scan.best_cost = std::isfinite(scan.start_cost) ? scan.start_cost : std::numeric_limits<double>::infinity();
      for (int j = 0; j < p.points; ++j) {
        const double cost = cost_at(p.first_request + j * n);
        if (std::isfinite(cost) && cost < scan.best_cost) {
          scan.best_cost = cost;
          scan.best_s = p.lower + (p.upper - p.lower) * j / (p.points - 1);
        }
      }
      shift.start = scan.best_s;
      if (progress != nullptr) {
        char line[256];
        std::snprintf(line, sizeof line, "time shift scan: %s: %d points over [%.4g, %.4g] s: start %.4g s -> %.4g s\n",
                      scan.history.c_str(), scan.points, scan.lower_s, scan.upper_s, scan.start_s, scan.best_s);
        *progress << line;
      }
      scans.push_back(scan);
    }
  }
  return scans;
}

}  // namespace cablefit
