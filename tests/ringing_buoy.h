// A history whose cost is multimodal (tests of the global search, issue 13): the anchor
// tension of the Meggitt nylon buoy's release (data/cases/meggitt_nylon_buoy_relaxation.toml,
// N = 10, SDIRK3 at 4 ms as its experiment file fits it, 1 s), which rings in axial modes
// whose frequency goes as sqrt(EA). Simulated with the case's coefficients (EA 1000 N) at
// 100 times in [0.1, 0.95] s on a clock `clock_offset_s` ahead of the model's, with
// Gaussian noise of 0.2% of the static tension (sigma 0.0011 N, given).
#pragma once

#include <random>
#include <vector>

#include "fit/experiment.h"
#include "src/case_file.h"
#include "src/model_sampler.h"
#include "tests/test_support.h"

namespace cablefit::testing {

inline Experiment RingingBuoy(double clock_offset_s, unsigned seed, int samples = 100) {
  Experiment e;
  e.name = "buoy";
  e.spec = ReadCaseFile(DataPath("data/cases/meggitt_nylon_buoy_relaxation.toml"));
  e.spec.numerics.nodes = 10;
  e.spec.numerics.integrator = IntegratorKind::kSdirk3;
  e.spec.numerics.step_s = 0.004;
  e.spec.numerics.duration_s = 1.0;
  const Coefficients<double> truth = {e.spec.cable.EA_N, e.spec.cable.Cn, e.spec.cable.Ct,
                                      e.spec.cable.Cm,   e.spec.sphere.CD, e.spec.sphere.CLm};
  MeasuredHistory h;
  h.label = "anchor tension";
  h.quantity = Quantity::kTopTension;
  h.file = "(simulated)";
  for (int k = 0; k < samples; ++k) h.time_s.push_back(0.1 + 0.85 * k / (samples - 1));
  std::vector<SampleRequest> requests;
  for (double t : h.time_s) requests.push_back({h.quantity, t - clock_offset_s});
  h.value = SampleModel(e.spec, truth, requests).value;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.0011);
  for (double& v : h.value) v += noise(rng);
  h.sigma = 0.0011;
  e.histories.push_back(h);
  return e;
}

}  // namespace cablefit::testing
