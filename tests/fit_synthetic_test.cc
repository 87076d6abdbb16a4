// Fits of the bundled synthetic experiments (data/experiments/*_synthetic.toml over
// data/synthetic/*: digitized-looking histories of the same model with 1% / 2% Gaussian
// noise, the true coefficients in each meta.json). Every free coefficient the fit reports
// as identifiable must lie within 3 reported standard errors of its truth (a 99.7%
// statement each: with about ten checked here, 95% intervals would miss one by chance
// almost every other data set); the ones it cannot see must be reported as such. One set alone and all three jointly (nylon's cable
// coefficients shared between the reel-in and the buoy).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "fit/experiment.h"
#include "fit/fit.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace fit_synthetic_test {

using testing::DataPath;

std::map<std::string, double> Truth(const std::string& set) {
  std::ifstream in(DataPath("data/synthetic/" + set + "/meta.json"));
  const nlohmann::json meta = nlohmann::json::parse(in);
  std::map<std::string, double> truth;
  for (const char* name : {"EA", "Cn", "Ct", "Cm", "CD", "CLm"}) truth[name] = meta["coefficients"][name];
  return truth;
}

Experiment Read(const std::string& set) {
  return ReadExperimentFile(DataPath("data/experiments/" + set + "_synthetic.toml"));
}

// Checks every free parameter of the experiments in `sets` against the truths.
void ExpectTruthsWithinThreeErrors(const FitResult& r, int* checked) {
  for (const FittedParameter& p : r.parameters) {
    if (!p.free || p.coefficient == "time_shift") continue;
    ASSERT_FALSE(p.experiments.empty());
    const std::string set = p.experiments.front().substr(0, p.experiments.front().size() - std::string("_synthetic").size());
    const double truth = Truth(set).at(p.coefficient);
    for (const std::string& other : p.experiments)  // shared parameters share their truth
      EXPECT_EQ(Truth(other.substr(0, other.size() - std::string("_synthetic").size())).at(p.coefficient), truth)
          << p.name;
    if (!p.identifiable) continue;
    ASSERT_TRUE(IsGiven(p.std_error)) << p.name;
    EXPECT_LT(std::fabs(p.value - truth), 3 * p.std_error) << p.name << " = " << p.value << " +- " << p.std_error;
    ++*checked;
  }
}

TEST(SyntheticFit, RubberPayout) {
  const FitResult r = Fit({Read("ward_rubber_payout")}, FitSettings{});
  EXPECT_TRUE(r.converged) << r.termination;
  int checked = 0;
  ExpectTruthsWithinThreeErrors(r, &checked);
  EXPECT_EQ(checked, 2);
  for (const FittedParameter& p : r.parameters) {
    if (p.coefficient == "EA" || p.coefficient == "CD") {
      EXPECT_TRUE(p.identifiable) << p.name;
    }
    if (p.coefficient == "Cn" || p.coefficient == "Cm" || p.coefficient == "Ct") {
      // Cn, Cm act across the cable (vertical test); Ct's truth 0 is on its bound.
      EXPECT_FALSE(p.identifiable) << p.name;
    }
  }
}

TEST(SyntheticFit, NylonReelIn) {
  const FitResult r = Fit({Read("ward_nylon_reelin")}, FitSettings{});
  EXPECT_TRUE(r.converged) << r.termination;
  int checked = 0;
  ExpectTruthsWithinThreeErrors(r, &checked);
  EXPECT_EQ(checked, 3);  // EA, Ct, CD
}

TEST(SyntheticFit, AllThreeJointly) {
  const FitResult r = Fit({Read("ward_rubber_payout"), Read("ward_nylon_reelin"), Read("meggitt_nylon_buoy_relaxation")},
                          FitSettings{});
  EXPECT_TRUE(r.converged) << r.termination;
  int checked = 0;
  ExpectTruthsWithinThreeErrors(r, &checked);
  // Rubber EA, CD; nylon EA, Cn, Ct, Cm (shared by reel-in and buoy); CD of reel-in, buoy.
  EXPECT_GE(checked, 7);
  int nylon_shared = 0;
  for (const FittedParameter& p : r.parameters)
    if (p.free && p.experiments.size() == 2) ++nylon_shared;
  EXPECT_EQ(nylon_shared, 4);  // EA, Cn, Ct, Cm of the 1.5 mm nylon
}

}  // namespace fit_synthetic_test
}  // namespace cablefit
