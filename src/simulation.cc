// One forward simulation of a case (see simulation.h): initial state, time integration,
// outputs sampled from the dense output.
#include "src/simulation.h"

#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

#include "src/cable_model.h"
#include "src/cable_system.h"
#include "src/spectral_mesh.h"
#include "src/error.h"
#include "src/initial_state.h"
#include "src/model_integration.h"

namespace cablefit {
namespace {

// Samples the outputs at t_k = k * interval from each accepted step's dense output.
class OutputSampler {
 public:
  OutputSampler(const CableModel<double>& model, double interval, double duration, SimulationResult* result)
      : model_(model), interval_(interval), duration_(duration), result_(result),
        state_(model.Size()), slope_(model.Size()) {
    const long samples = std::lround(std::floor(duration / interval * (1 + 1e-12))) + 1;
    result_->time_s.reserve(samples);
    // Written in place, a row per sample (no per-sample allocation); trimmed in Finish.
    for (SimulationResult::NodeHistory* m : NodeMatrices()) m->resize(samples, model.num_nodes());
  }

  // Samples every k * interval up to the duration, and the duration itself if the
  // interval does not divide it.
  void operator()(const DenseStep<double>& step) {
    const double tiny = 1e-12 * std::max(1.0, duration_);
    while (!done_) {
      double t = next_ * interval_;
      if (t > duration_ - tiny) {
        if (!(result_->time_s.empty() || result_->time_s.back() < duration_ - tiny)) {
          done_ = true;
          break;
        }
        t = duration_;
      }
      if (t > step.t1 + tiny) break;
      step.Evaluate(std::min(t, step.t1), &state_);
      Record(t);
      ++next_;
      if (t == duration_) done_ = true;
    }
  }

  void Finish() {
    const long count = static_cast<long>(result_->time_s.size());
    for (SimulationResult::NodeHistory* m : NodeMatrices()) m->conservativeResize(count, Eigen::NoChange);
  }

 private:
  std::array<SimulationResult::NodeHistory*, 5> NodeMatrices() const {
    SimulationResult& r = *result_;
    return {&r.node_x_m, &r.node_y_m, &r.node_vx_m_s, &r.node_vy_m_s, &r.node_tension_N};
  }

  void Record(double t) {
    const CableWorkspace<double>& w = model_.Evaluate(t, state_.data(), slope_.data());
    const CableSystem& sys = model_.system();
    const SpectralMesh& mesh = model_.mesh();
    const int n = mesh.n;
    SimulationResult& r = *result_;
    auto wall = [&](int j) { return sys.WallTension(w.te[j], w.py[j], w.e[j]); };
    double stretched = 0.0, min_te = w.te[0];
    bool slack = false;  // some node compressed (e < 1) or pushing (Te < 0, compression = allow)
    for (int j = 0; j <= n; ++j) {
      stretched += mesh.weight[j] * w.e[j];
      min_te = std::min(min_te, w.te[j]);
      slack = slack || w.e[j] < 1.0 || w.te[j] < 0.0;
      if (w.py[j] > r.max_node_y_m) r.max_node_y_m = w.py[j];
    }
    r.time_s.push_back(t);
    r.unstretched_length_m.push_back(w.lambda);
    r.payout_rate_m_s.push_back(w.lambda_dot);
    r.stretched_length_m.push_back(w.lambda * stretched);
    r.top_tension_N.push_back(w.te[n]);
    r.top_wall_tension_N.push_back(wall(n));
    r.sphere_tension_N.push_back(w.te[0]);
    r.sphere_wall_tension_N.push_back(wall(0));
    r.min_tension_N.push_back(min_te);
    r.sphere_x_m.push_back(w.px[0]);
    r.sphere_y_m.push_back(w.py[0]);
    r.sphere_vx_m_s.push_back(w.vx[0]);
    r.sphere_vy_m_s.push_back(w.vy[0]);
    if (slack) {
      if (!IsGiven(r.first_slack_time_s)) r.first_slack_time_s = t;
      if (previous_slack_) r.slack_time_s += t - previous_time_;  // slack across the interval
    }
    previous_slack_ = slack;
    previous_time_ = t;
    const long k = static_cast<long>(r.time_s.size()) - 1;
    if (k >= r.node_x_m.rows()) {  // more samples than the constructor counted: grow
      for (SimulationResult::NodeHistory* m : NodeMatrices()) m->conservativeResize(2 * k + 1, Eigen::NoChange);
    }
    for (int j = 0; j <= n; ++j) {
      r.node_x_m(k, j) = w.px[j];
      r.node_y_m(k, j) = w.py[j];
      r.node_vx_m_s(k, j) = w.vx[j];
      r.node_vy_m_s(k, j) = w.vy[j];
      r.node_tension_N(k, j) = w.te[j];
    }
  }

  const CableModel<double>& model_;
  double interval_, duration_;
  SimulationResult* result_;
  VectorX<double> state_, slope_;
  long next_ = 0;
  bool previous_slack_ = false;
  bool done_ = false;
  double previous_time_ = 0.0;
};

}  // namespace

SimulationResult Simulate(const CaseSpec& spec) {
  const CableSystem system = MakeCableSystem(spec);
  const SpectralMesh mesh = MakeSpectralMesh(spec.numerics);
  const InitialState initial = MakeInitialState(spec, system, mesh);
  CableModel<double> model(system, system.coefficients, mesh, initial.lambda0);

  SimulationResult result;
  result.spec = spec;
  result.node_sigma = mesh.sigma;
  result.node_weight = mesh.weight;
  result.warnings = initial.warnings;
  {
    VectorX<double> f(model.Size());
    const CableWorkspace<double>& w = model.Evaluate(0.0, initial.y.data(), f.data());
    result.initial_top_tension_N = w.te[mesh.n];
  }

  const double duration = spec.numerics.duration_s;
  const double interval = spec.output.sample_interval_s;
  OutputSampler sampler(model, interval, duration, &result);
  VectorX<double> y = initial.y;
  const auto start = std::chrono::steady_clock::now();
  result.stats = IntegrateModel(model, model, 0.0, duration, &y, IntegratorOptionsFor(spec.numerics), sampler);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sampler.Finish();

  // With water.surface_y_m the line may leave the water (mooring.md §5): no warning then.
  if (!IsGiven(spec.water.surface_y_m) && result.max_node_y_m > 1e-9)
    result.warnings.push_back("a node rose to y = " + FormatNumber(result.max_node_y_m) +
                              " m, above the water surface: the model assumes y <= 0 (model.md §8)");
  if (IsGiven(result.first_slack_time_s)) {
    const bool ill_posed = spec.model.compression == Compression::kAllow;
    result.warnings.push_back("the cable went slack (a node with strain <= 0) from t = " + FormatNumber(result.first_slack_time_s) +
                              " s (slack for " + FormatNumber(result.slack_time_s) + " s)" +
                              (ill_posed ? ": with compression = allow the transverse problem is ill-posed "
                                           "there (model.md §5)"
                                         : ""));
  }
  return result;
}

}  // namespace cablefit
