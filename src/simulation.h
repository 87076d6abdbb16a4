// One forward simulation of a case: build the cable system, find the initial state
// (statics or a prescribed shape), integrate in time, and sample the outputs every
// output.sample_interval_s from the integrator's dense output.
//
// Tensions are effective tensions Te = EA(1 - 1/e) (or the chosen law) unless named
// "wall": Tw = Te + rho g a y / e (model.md §1.3); at the water surface the two agree.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "src/case_spec.h"
#include "src/ode.h"

namespace cablefit {

struct SimulationResult {
  CaseSpec spec;
  std::vector<double> node_sigma;   // mesh nodes in sigma = s / lambda, node 0 = the s = 0 end
  std::vector<double> node_weight;  // their lumped quadrature weights on [0, 1]

  // One entry per output sample.
  std::vector<double> time_s;
  std::vector<double> unstretched_length_m;  // lambda(t)
  std::vector<double> payout_rate_m_s;       // d lambda / dt (unstretched)
  std::vector<double> stretched_length_m;    // lambda sum_j w_j e_j
  std::vector<double> top_tension_N;         // effective, at the prescribed end
  std::vector<double> top_wall_tension_N;
  std::vector<double> sphere_tension_N;  // effective, at the sphere end
  std::vector<double> sphere_wall_tension_N;
  std::vector<double> min_tension_N;  // min over nodes of the effective tension
  std::vector<double> sphere_x_m, sphere_y_m, sphere_vx_m_s, sphere_vy_m_s;

  // Samples x nodes, a sample's row contiguous (C order, as the HDF5 datasets are).
  using NodeHistory = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  NodeHistory node_x_m, node_y_m, node_vx_m_s, node_vy_m_s, node_tension_N;

  // The initial state's effective tension at the top (the static tension for static starts).
  double initial_top_tension_N = 0.0;
  // Total time during which some node was slack (strain <= 0, or Te < 0 under compression =
  // allow), at sample resolution.
  double slack_time_s = 0.0;
  double first_slack_time_s = kNotGiven;
  // Largest y of any node at any sample: the model assumes y <= 0.
  double max_node_y_m = 0.0;

  IntegratorStats stats;
  double wall_time_s = 0.0;  // integration only
  std::vector<std::string> warnings;
};

// Runs the case. Throws InputError for an inconsistent case (naming the key) and
// NumericalError for a failed static solve or a diverging integration (naming the time
// and the node).
SimulationResult Simulate(const CaseSpec& spec);

}  // namespace cablefit
