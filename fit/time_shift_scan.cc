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

std::vector<TimeShiftScan> ScanTimeShifts(const std::vector<Experiment>& experiments, const HistorySigmas& sigmas,
                                          Layout* layout, std::ostream* progress, double max_requests) {
  std::vector<TimeShiftScan> scans;
  for (size_t e = 0; e < experiments.size(); ++e) {
    const Experiment& experiment = experiments[e];
    const std::vector<int>& ids = layout->blocks[e];
    const std::vector<int> clocks = HistoryClocks(experiment.histories);
    // The requests of every scanned clock, grid point by grid point, its histories in
    // turn at each; then at the start value.
    struct Pending {
      int clock;
      std::vector<size_t> histories;
      size_t first_request, samples;  // samples: of its histories together, per grid point
      int points;
      double lower, upper;
      size_t stride = 1;  // every stride-th sample of each history (kMaxScanRequests)
      size_t all_samples = 0;
    };
    std::vector<Pending> pending;
    std::vector<SampleRequest> requests;
    for (size_t h = 0; h < experiment.histories.size(); ++h) {
      const int clock = clocks[h];
      if (!layout->parameters[ids[kNumCoefficients + clock]].free) continue;
      auto it = std::find_if(pending.begin(), pending.end(), [&](const Pending& p) { return p.clock == clock; });
      if (it == pending.end()) {
        const Parameter& shift = layout->parameters[ids[kNumCoefficients + clock]];
        pending.push_back({clock, {}, 0, 0, 0, shift.bounds.lower, shift.bounds.upper});
        it = pending.end() - 1;
      }
      it->histories.push_back(h);
      it->all_samples += experiment.histories[h].time_s.size();
      // The finest grid any of its histories asks for.
      it->points = std::max(it->points, GridPoints(experiment.histories[h], it->lower, it->upper));
    }
    if (pending.empty()) continue;
    for (Pending& p : pending) {
      const double requested = static_cast<double>(p.points + 1) * static_cast<double>(p.all_samples);
      p.stride = static_cast<size_t>(std::max(1.0, std::ceil(requested / max_requests)));
      p.samples = 0;
      for (size_t h : p.histories) p.samples += (experiment.histories[h].time_s.size() + p.stride - 1) / p.stride;
      p.first_request = requests.size();
      const double start = layout->parameters[ids[kNumCoefficients + p.clock]].start;
      for (int j = 0; j <= p.points; ++j) {
        const double s = j < p.points ? p.lower + (p.upper - p.lower) * j / (p.points - 1) : start;
        for (size_t h : p.histories) {
          const MeasuredHistory& history = experiment.histories[h];
          for (size_t i = 0; i < history.time_s.size(); i += p.stride)
            requests.push_back({history.quantity, ModelTime(experiment.steady_state, history.time_s[i], s)});
        }
      }
    }
    Coefficients<double> c;
    for (int k = 0; k < kNumCoefficients; ++k) c[k] = layout->parameters[ids[k]].start;
    std::vector<double> model;
    try {
      model = SampleModel(experiment.spec, c, requests, TimeDerivatives::kWithout).value;
    } catch (const std::exception&) {
      continue;  // the fit itself reports why the model fails at the start values
    }
    for (const Pending& p : pending) {
      Parameter& shift = layout->parameters[ids[kNumCoefficients + p.clock]];
      // Grid point j's cost: its histories' squared residuals in units of their sigmas
      // (a shared clock weighs a tension in N against a position in m).
      // With a stride, the subsample's sum scaled to all the samples.
      auto cost_at = [&](int j) {
        size_t at = p.first_request + static_cast<size_t>(j) * p.samples;
        double sum = 0;
        for (size_t h : p.histories) {
          const MeasuredHistory& history = experiment.histories[h];
          const double sigma = sigmas.sigma[e][h];
          for (size_t i = 0; i < history.time_s.size(); i += p.stride, ++at)
            sum += std::pow((history.value[i] - model[at]) / sigma, 2);
        }
        return sum * static_cast<double>(p.all_samples) / static_cast<double>(p.samples);
      };
      TimeShiftScan scan;
      scan.history = experiment.name;
      if (!experiment.histories[p.histories.front()].shared_clock)
        scan.history += "/" + experiment.histories[p.histories.front()].label;
      scan.lower_s = p.lower;
      scan.upper_s = p.upper;
      scan.points = p.points;
      scan.start_s = shift.start;
      scan.start_cost = cost_at(p.points);
      // The start stays unless a grid point does better (or the start cannot be evaluated).
      scan.best_s = shift.start;
      scan.best_cost = std::isfinite(scan.start_cost) ? scan.start_cost : std::numeric_limits<double>::infinity();
      for (int j = 0; j < p.points; ++j) {
        const double cost = cost_at(j);
        if (std::isfinite(cost) && cost < scan.best_cost) {
          scan.best_cost = cost;
          scan.best_s = p.lower + (p.upper - p.lower) * j / (p.points - 1);
        }
      }
      shift.start = scan.best_s;
      if (progress != nullptr) {
        char line[256];
        char every[64] = "";
        if (p.stride > 1) std::snprintf(every, sizeof every, " (every %zuth sample)", p.stride);
        std::snprintf(line, sizeof line, "time shift scan: %s: %d points over [%.4g, %.4g] s%s: start %.4g s -> %.4g s\n",
                      scan.history.c_str(), scan.points, scan.lower_s, scan.upper_s, every, scan.start_s,
                      scan.best_s);
        *progress << line;
      }
      scans.push_back(scan);
    }
  }
  return scans;
}

}  // namespace cablefit
