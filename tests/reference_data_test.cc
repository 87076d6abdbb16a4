// The simulator against the bundled reference histories (data/README.md):
// - data/synthetic/*/clean: an independent implementation of the same equations
//   (docs/model.md: LGL collocation, weak sphere node, rotation term, law P, RK4) with the
//   coefficients of each meta.json. Run with the same N and step, ours must reproduce it
//   to the CSV's 6 significant digits; the one known difference is the buoy's start
//   (their statics used the strong sphere equation, ours the weak one: 5e-5 N).
// - data/moordyn: MoorDyn v2 (lumped mass, law L, no Poisson thinning): different physics,
//   compared where it nearly vanishes (the buoy, strain 5e-4) and, more loosely, in the
//   anchor-last fall.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "src/case_file.h"
#include "src/simulation.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace reference_data_test {

using testing::DataPath;

// A numeric CSV with a header row, as columns by name.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  const std::vector<double>& operator[](const std::string& name) const {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return columns[i];
    throw std::runtime_error("no column " + name);
  }
};

Table ReadTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Table t;
  std::string line, cell;
  std::getline(in, line);
  std::stringstream header(line);
  while (std::getline(header, cell, ',')) t.names.push_back(cell);
  t.columns.resize(t.names.size());
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream row(line);
    for (size_t i = 0; i < t.names.size() && std::getline(row, cell, ','); ++i) t.columns[i].push_back(std::stod(cell));
  }
  return t;
}

nlohmann::json ReadMeta(const std::string& name) {
  std::ifstream in(DataPath("data/synthetic/" + name + "/meta.json"));
  return nlohmann::json::parse(in);
}

// The bundled case with the coefficients, N and step of a synthetic set's meta.json.
CaseSpec SyntheticCase(const std::string& name) {
  CaseSpec spec = ReadCaseFile(DataPath("data/cases/" + name + ".toml"));
  const nlohmann::json meta = ReadMeta(name);
  const auto& c = meta["coefficients"];
  spec.cable.Cn = c["Cn"];
  spec.cable.Ct = c["Ct"];
  spec.cable.Cm = c["Cm"];
  spec.sphere.CD = c["CD"];
  spec.sphere.CLm = c["CLm"];
  spec.cable.EA_N = c["EA"];
  spec.model.compression = Compression::kAllow;  // meta.json: compression_handling = allow
  spec.numerics.nodes = meta["discretisation"]["N_nodes"];
  spec.numerics.integrator = IntegratorKind::kRk4;
  spec.numerics.step_s = meta["discretisation"]["dt_s"];
  spec.numerics.duration_s = meta["case_parameters"]["duration_s"];
  spec.output.sample_interval_s = 0.005;
  return spec;
}

// max |ours - theirs| over the samples with t >= t_from; the sample times must coincide.
double MaxDifference(const SimulationResult& r, const std::vector<double>& ours, const Table& t,
                     const std::string& column, double t_from = 0.0) {
  const std::vector<double>& time = t["time_s"];
  const std::vector<double>& ref = t[column];
  EXPECT_EQ(time.size(), r.time_s.size());
  double worst = 0.0;
  for (size_t k = 0; k < std::min(time.size(), r.time_s.size()); ++k) {
    EXPECT_NEAR(time[k], r.time_s[k], 1e-9);
    if (time[k] >= t_from) worst = std::max(worst, std::fabs(ours[k] - ref[k]));
  }
  return worst;
}

// Half a unit in the 6th significant digit of the largest value: the CSV's rounding.
double Rounding(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return 0.5 * std::pow(10.0, std::floor(std::log10(m)) - 5);
}

TEST(SyntheticReference, RubberPayoutReproducedToPrintedDigits) {
  const SimulationResult r = Simulate(SyntheticCase("ward_rubber_payout"));
  const Table t = ReadTable(DataPath("data/synthetic/ward_rubber_payout/clean/top_tension.csv"));
  // Same equations, N and step: the difference is the CSV's rounding (2.5e-6 N) plus
  // round-off; allow twice the rounding.
  EXPECT_LT(MaxDifference(r, r.top_tension_N, t, "top_tension_N"), 2 * Rounding(t["top_tension_N"]));
}

TEST(SyntheticReference, NylonReelInReproducedToPrintedDigits) {
  const SimulationResult r = Simulate(SyntheticCase("ward_nylon_reelin"));
  const Table t = ReadTable(DataPath("data/synthetic/ward_nylon_reelin/clean/top_tension.csv"));
  EXPECT_LT(MaxDifference(r, r.top_tension_N, t, "top_tension_N"), 2 * Rounding(t["top_tension_N"]));
}

TEST(SyntheticReference, BuoyRelaxationReproduced) {
  const SimulationResult r = Simulate(SyntheticCase("meggitt_nylon_buoy_relaxation"));
  const Table t = ReadTable(DataPath("data/synthetic/meggitt_nylon_buoy_relaxation/clean/history.csv"));
  // Positions and velocities: the start differs by < 1e-7 m (weak vs strong sphere node
  // in the statics, tests/statics_test.cc), far below the 6-digit rounding.
  EXPECT_LT(MaxDifference(r, r.sphere_x_m, t, "sphere_x_m"), 2 * Rounding(t["sphere_x_m"]));
  EXPECT_LT(MaxDifference(r, r.sphere_y_m, t, "sphere_y_m"), 2 * Rounding(t["sphere_y_m"]));
  EXPECT_LT(MaxDifference(r, r.sphere_vx_m_s, t, "sphere_vx_m_s"), 1e-5);
  EXPECT_LT(MaxDifference(r, r.sphere_vy_m_s, t, "sphere_vy_m_s"), 1e-5);
  // Anchor tension: the 5e-5 N difference of the start rings on in the undamped axial
  // modes (the reference's own convergence is 1.3% there); after 0.5 s, 1e-4 N.
  EXPECT_LT(MaxDifference(r, r.top_tension_N, t, "tension_fixed_end_N"), 2e-4);
  EXPECT_LT(MaxDifference(r, r.top_tension_N, t, "tension_fixed_end_N", 0.5), 1e-4);
}

TEST(MoorDynReference, BuoyRelaxationFromStraightLine) {
  // data/README.md: an implementation of model.md at N = 10, RK4, dt = 1.6e-4 s from the
  // straight line pre-stretched to 0.573 N agrees with this MoorDyn run to 0.01 mm in
  // position, 1e-4 m/s in velocity and 0.0063 N in anchor tension (undamped ringing of
  // the instant release). Law P vs L and the diameter's thinning differ by the strain,
  // 5e-4; hold 0.02 mm, 2e-4 m/s, 0.008 N.
  CaseSpec spec = ReadCaseFile(DataPath("data/cases/meggitt_nylon_buoy_relaxation.toml"));
  spec.initial.kind = InitialKind::kStraight;
  spec.initial.sphere_position_m = {0.6, -1.30185};
  spec.initial.tension_N = 0.573;
  spec.numerics.nodes = 10;
  spec.numerics.integrator = IntegratorKind::kRk4;
  spec.numerics.step_s = 1.6e-4;
  spec.numerics.duration_s = 10.0;
  spec.model.compression = Compression::kZero;
  const SimulationResult r = Simulate(spec);
  const Table t = ReadTable(DataPath("data/moordyn/nylon_buoy_N80_dt3.125e-6_RK4.csv"));
  const std::vector<double>& time = t["t_s"];
  ASSERT_EQ(time.size(), r.time_s.size());
  double dx = 0, dz = 0, dvx = 0, dvz = 0, dt = 0;
  for (size_t k = 0; k < time.size(); ++k) {
    ASSERT_NEAR(time[k], r.time_s[k], 1e-9);
    dx = std::max(dx, std::fabs(r.sphere_x_m[k] - t["load_x_m"][k]));
    dz = std::max(dz, std::fabs(r.sphere_y_m[k] - t["load_z_m"][k]));
    dvx = std::max(dvx, std::fabs(r.sphere_vx_m_s[k] - t["load_vx_mps"][k]));
    dvz = std::max(dvz, std::fabs(r.sphere_vy_m_s[k] - t["load_vz_mps"][k]));
    dt = std::max(dt, std::fabs(r.top_tension_N[k] - t["tension_N"][k]));
  }
  EXPECT_LT(dx, 2e-5);
  EXPECT_LT(dz, 2e-5);
  EXPECT_LT(dvx, 2e-4);
  EXPECT_LT(dvz, 2e-4);
  EXPECT_LT(dt, 0.008);
}

TEST(MoorDynReference, AnchorLastFall) {
  // Run with MoorDyn's law L and zero slack tension; what still differs is the damping
  // (MoorDyn's zeta 0.5 vs our Kelvin–Voigt 0.05 N s) and the Poisson thinning (2.5% in
  // diameter at 5% strain). The fall of the load agrees to 1 cm of the 1.6 m travelled
  // and 0.015 m/s (with law P the velocity differs by up to 0.018 m/s). Also the physical
  // bound: the load never outruns its own terminal velocity, 0.973 m/s (model.md §6(g)).
  CaseSpec spec = ReadCaseFile(DataPath("data/cases/meggitt_rubber_anchor_last.toml"));
  spec.model.law = ConstitutiveLaw::kLinear;  // MoorDyn's law and slack handling
  spec.model.compression = Compression::kZero;
  const SimulationResult r = Simulate(spec);
  const Table t = ReadTable(DataPath("data/moordyn/rubber_anchorlast_N320_dt6.25e-5_RK4_zeta0.5.csv"));
  ASSERT_EQ(t["t_s"].size(), r.time_s.size());
  for (size_t k = 0; k < r.time_s.size(); ++k) {
    EXPECT_NEAR(r.sphere_x_m[k], t["load_x_m"][k], 0.01) << r.time_s[k];
    EXPECT_NEAR(r.sphere_y_m[k], t["load_z_m"][k], 0.01) << r.time_s[k];
    EXPECT_NEAR(r.sphere_vx_m_s[k], t["load_vx_mps"][k], 0.015) << r.time_s[k];
    EXPECT_NEAR(r.sphere_vy_m_s[k], t["load_vz_mps"][k], 0.015) << r.time_s[k];
    EXPECT_LT(std::hypot(r.sphere_vx_m_s[k], r.sphere_vy_m_s[k]), 0.973289);
  }
}

}  // namespace reference_data_test
}  // namespace cablefit
