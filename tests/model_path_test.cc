// One model path (issue 11): the curve that fit.h5 and the report show is the curve that
// was fitted. References are the fit's own numbers, so every comparison is exact (bit for
// bit, float.hex through h5py) except where a sample falls on a step boundary:
// - fit.h5's per-history model values are the values the final residuals were computed
//   from (FitResult), and give its RMS residual again;
// - fit.h5's simulation is Simulate(model case), the case fit.json describes;
// - the fit's sampler (src/model_sampler.h) and Simulate agree at the output times, for an
//   explicit scheme at the fit's frozen step and for SDIRK3 on its fixed grid (1e-12 of the
//   peak: a sample on a step boundary may be read from either neighbouring step's cubic).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/fit.h"
#include "fit/fit_output.h"
#include "src/model_sampler.h"
#include "src/result_writer.h"
#include "src/simulation.h"
#include "tests/subprocess.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace model_path_test {

using testing_support::RunProcess;
using testing_support::ScratchDirectory;

std::string Source(const std::string& relative) { return std::string(CABLEFIT_SOURCE_DIR) + "/" + relative; }

// The dataset `name` of fit.h5 as exact doubles (Python's float.hex round-trips).
std::vector<double> ReadDataset(const std::string& h5, const std::string& name) {
  const std::string script =
      "import sys, h5py\n"
      "with h5py.File(sys.argv[1], 'r') as f:\n"
      "    print(' '.join(float(x).hex() for x in f[sys.argv[2]][:]))\n";
  const testing_support::ProcessResult r = RunProcess("/usr/bin/python3", {"-I", "-c", script, h5, name}, ".", 60);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<double> values;
  std::istringstream in(r.out);
  std::string token;
  while (in >> token) values.push_back(std::strtod(token.c_str(), nullptr));
  return values;
}

TEST(ModelPath, FitH5HoldsTheValuesTheFinalResidualsWereComputedFrom) {
  const Experiment e = ReadExperimentFile(Source("data/experiments/ward_rubber_payout_synthetic.toml"));
  FitSettings settings;
  settings.threads = 1;
  const FitResult result = Fit({e}, settings);
  ASSERT_EQ(result.model_cases.size(), 1u);
  ASSERT_EQ(result.histories.size(), 1u);
  const HistoryFit& h = result.histories[0];
  ASSERT_EQ(h.model_value.size(), e.histories[0].time_s.size());

  ScratchDirectory dir("cablefit-model-path");
  WriteFitOutputs(dir.path().string(), result, {e}, "test");
  const std::string h5 = (dir.path() / "fit.h5").string();
  const std::string group = e.name + "/histories/" + HistoryGroupName(h.label) + "/";
  EXPECT_EQ(ReadDataset(h5, group + "model_value"), h.model_value);
  EXPECT_EQ(ReadDataset(h5, group + "model_time_s"), h.model_time_s);
  EXPECT_EQ(ReadDataset(h5, group + "data_value"), e.histories[0].value);
  // The residuals they give are the fit's: its RMS, to the last bit.
  double ss = 0;
  for (size_t k = 0; k < h.model_value.size(); ++k)
    ss += std::pow((h.model_value[k] - e.histories[0].value[k]) * (1.0 / h.sigma), 2);
  EXPECT_EQ(std::sqrt(ss / h.samples), h.rms_normalised_residual);

  // The simulation beside them is Simulate of the model case (what fit.json records).
  const SimulationResult again = Simulate(result.model_cases[0]);
  EXPECT_EQ(ReadDataset(h5, e.name + "/top/tension_N"), again.top_tension_N);
  EXPECT_EQ(ReadDataset(h5, e.name + "/time_s"), again.time_s);
  // ... with the fit's frozen explicit step, not the case's stability estimate.
  EXPECT_TRUE(IsGiven(result.model_cases[0].numerics.step_s));
}

// The sampler and Simulate at the output times, for the case's coefficients.
void ExpectSamplerMatchesSimulate(const CaseSpec& spec_in) {
  const Coefficients<double> c{spec_in.cable.EA_N, spec_in.cable.Cn, spec_in.cable.Ct,
                               spec_in.cable.Cm,   spec_in.sphere.CD, spec_in.sphere.CLm};
  const CaseSpec model_case = ModelCase(spec_in, c, spec_in.numerics.duration_s);
  const SimulationResult sim = Simulate(model_case);
  std::vector<SampleRequest> requests;
  for (double t : sim.time_s) requests.push_back({Quantity::kTopTension, t});
  const ModelSamples<double> samples = SampleModel(model_case, c, requests);
  double peak = 0, worst = 0;
  for (size_t k = 0; k < sim.time_s.size(); ++k) {
    peak = std::max(peak, std::fabs(sim.top_tension_N[k]));
    worst = std::max(worst, std::fabs(samples.value[k] - sim.top_tension_N[k]));
  }
  EXPECT_LE(worst, 1e-12 * peak) << spec_in.name;
  EXPECT_EQ(samples.stats.steps, sim.stats.steps) << spec_in.name;
}

TEST(ModelPath, SamplerAndSimulateAreOnePathForRk4AndSdirk3) {
  // RK4 at a fixed step, as a fit freezes it.
  CaseSpec payout = ReadExperimentFile(Source("data/experiments/ward_rubber_payout_synthetic.toml")).spec;
  payout.numerics.step_s = 0.005;
  ExpectSamplerMatchesSimulate(payout);
  // SDIRK3: the anchor-last experiment's own [numerics] (sdirk3, 4 ms), on the fixed grid.
  const CaseSpec anchor_last = ReadExperimentFile(Source("data/experiments/meggitt_rubber_anchor_last_moordyn.toml")).spec;
  ASSERT_EQ(anchor_last.numerics.integrator, IntegratorKind::kSdirk3);
  ExpectSamplerMatchesSimulate(anchor_last);
}

}  // namespace model_path_test
}  // namespace cablefit
