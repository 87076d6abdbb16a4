// A fit experiment whose answer is known: the rubber payout (data/cases/ward_rubber_payout.toml,
// 4 s, a fixed 4 ms step) simulated by the model itself with chosen coefficients, its top
// tension at 120 times, with Gaussian noise or none. For the tests of the fit's bounds,
// time shifts and goodness of fit (fit_bounds_test, goodness_of_fit_test).
#pragma once

#include <random>
#include <vector>

#include "fit/experiment.h"
#include "src/case_file.h"
#include "src/model_sampler.h"
#include "tests/test_support.h"

namespace cablefit::testing {

inline CaseSpec RubberPayout() {
  CaseSpec spec = ReadCaseFile(DataPath("data/cases/ward_rubber_payout.toml"));
  spec.numerics.duration_s = 4.0;
  spec.numerics.step_s = 4e-3;
  return spec;
}

// The top tension at 120 times, simulated with `truth`, plus Gaussian noise of
// `noise_N` (sigma = noise_N, or 0.05 N without noise); the data's clock runs
// `clock_offset_s` ahead of the model's (data time t is model time t - offset).
inline Experiment PayoutExperiment(const Coefficients<double>& truth, double noise_N, std::mt19937* rng,
                                   double clock_offset_s = 0.0) {
  Experiment e;
  e.name = "payout";
  e.spec = RubberPayout();
  MeasuredHistory h;
  h.label = "top";
  h.quantity = Quantity::kTopTension;
  h.file = "(simulated)";
  for (int k = 1; k <= 120; ++k) h.time_s.push_back(e.spec.numerics.duration_s * k / 120);
  std::vector<SampleRequest> requests;
  for (double t : h.time_s) requests.push_back({h.quantity, t - clock_offset_s});
  h.value = SampleModel(e.spec, truth, requests).value;
  std::normal_distribution<double> noise(0.0, noise_N > 0 ? noise_N : 1.0);
  if (noise_N > 0)
    for (double& v : h.value) v += noise(*rng);
  h.sigma = noise_N > 0 ? noise_N : 0.05;
  e.histories.push_back(h);
  return e;
}

}  // namespace cablefit::testing
