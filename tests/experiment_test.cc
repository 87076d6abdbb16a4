// Tests of the experiment-file reader on the bundled experiments (fit/experiment.h,
// docs/experiment-format.md): every bundled experiment file reads, with its histories in
// SI (the reel-in's lbf become N and agree with the clean history); an experiment's
// [numerics] overrides the case's; the quantities' names and units; and what Fit() and the
// parameter layout make of the experiments given (two of one name, an anchored end). The
// CSV forms are tested in history_csv_test.cc, the bad files in experiment_errors_test.cc.
#include "fit/coefficient_table.h"
#include "fit/experiment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "fit/fit.h"
#include "fit/history_csv.h"
#include "fit/parameter_layout.h"
#include "src/case_file.h"
#include "src/error.h"
#include "tests/experiment_test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace experiment_test {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Experiment ReadBundled(const std::string& name) {
  return ReadExperimentFile(kSourceDir + "/data/experiments/" + name + ".toml");
}

// Linear interpolation of a clean history.
double Interpolate(const HistoryCsv& clean, double t) {
  const auto it = std::upper_bound(clean.time_s.begin(), clean.time_s.end(), t);
  if (it == clean.time_s.begin()) return clean.value.front();
  if (it == clean.time_s.end()) return clean.value.back();
  const std::size_t j = static_cast<std::size_t>(it - clean.time_s.begin());
  const double w = (t - clean.time_s[j - 1]) / (clean.time_s[j] - clean.time_s[j - 1]);
  return (1 - w) * clean.value[j - 1] + w * clean.value[j];
}

// A digitized history lies on its clean one within the noise and 3-figure rounding, and
// its mean offset is within the noise of the mean (a wrong unit factor is far outside).
void ExpectOnCleanHistory(const MeasuredHistory& history, const std::string& clean_file,
                          const std::string& clean_column) {
  HistoryCsvOptions options;
  options.value_column = clean_column;
  const HistoryCsv clean = ReadHistoryCsv(clean_file, options);
  ASSERT_GT(clean.time_s.size(), 100u);
  double sum = 0.0;
  for (std::size_t i = 0; i < history.time_s.size(); ++i) {
    const double expected = Interpolate(clean, history.time_s[i]);
    const double rounding = 0.005 * std::abs(expected);
    EXPECT_NEAR(history.value[i], expected, 5.0 * history.sigma + rounding)
        << history.label << " at t = " << history.time_s[i];
    sum += history.value[i] - expected;
  }
  const double n = static_cast<double>(history.time_s.size());
  EXPECT_LT(std::abs(sum / n),
            4.0 * history.sigma / std::sqrt(n) + 0.0025 * std::abs(clean.value[0]))
      << history.label;
}

// ---------------------------------------------------------------------------------------
// The bundled experiment files.

TEST(BundledExperiments, WardRubberPayoutSynthetic) {
  const Experiment e = ReadBundled("ward_rubber_payout_synthetic");
  EXPECT_EQ(e.name, "ward_rubber_payout_synthetic");
  EXPECT_EQ(e.case_path, kSourceDir + "/data/cases/ward_rubber_payout.toml");
  EXPECT_EQ(e.spec.name, "ward_rubber_payout");
  EXPECT_DOUBLE_EQ(e.spec.cable.EA_N, 9.0);  // the handbook start, not the truth 9.5
  EXPECT_EQ(e.text, ReadText(e.path));
  EXPECT_FALSE(e.provenance.empty());
  ASSERT_EQ(e.histories.size(), 1u);
  const MeasuredHistory& h = e.histories[0];
  EXPECT_EQ(h.label, "top tension");
  EXPECT_EQ(h.quantity, Quantity::kTopTension);
  EXPECT_EQ(h.file, kSourceDir + "/data/synthetic/ward_rubber_payout/digitized/top_tension.csv");
  ASSERT_EQ(h.time_s.size(), 146u);
  EXPECT_DOUBLE_EQ(h.time_s.front(), 0.017);
  EXPECT_DOUBLE_EQ(h.value.front(), 4.39);
  EXPECT_DOUBLE_EQ(h.time_s.back(), 4.975);
  EXPECT_DOUBLE_EQ(h.value.back(), 3.83);
  EXPECT_DOUBLE_EQ(h.sigma, 0.04382511443218519);
  EXPECT_FALSE(h.fit_time_shift);
  EXPECT_EQ(h.time_shift_s, 0.0);
  EXPECT_TRUE(h.warnings.empty());
  EXPECT_FALSE(h.provenance.empty());
  ExpectOnCleanHistory(h, kSourceDir + "/data/synthetic/ward_rubber_payout/clean/top_tension.csv",
                       "top_tension_N");
}

// The project's first measured record: 1 kHz, all 15 s of it, the taut part of each cycle
// (value_window), compared with the model's period of steady state from 10.5 to 14 s, to
// which its fit simulates (steady_state_period_s, steady_state_from_s).
TEST(BundledExperiments, LindahlMeasuredRecord) {
  const Experiment e = ReadBundled("lindahl_T3.5s");
  EXPECT_EQ(e.case_path, kSourceDir + "/data/cases/lindahl_T3.5s.toml");
  EXPECT_EQ(e.spec.end0, EndKind::kAnchor);
  EXPECT_TRUE(e.spec.seabed.present);
  ASSERT_EQ(e.histories.size(), 1u);
  const MeasuredHistory& h = e.histories[0];
  EXPECT_EQ(h.quantity, Quantity::kTopTension);
  EXPECT_EQ(h.file, kSourceDir + "/data/lindahl/top_tension_T3.5s_R0.2m.csv");
  // 0 to 15 s every 1 ms (the record has no t = 7.500 s), those of 15 N and more: counted
  // with numpy from the CSV.
  ASSERT_EQ(h.time_s.size(), 9313u);
  EXPECT_DOUBLE_EQ(h.time_s.front(), 0.0);
  EXPECT_DOUBLE_EQ(h.value.front(), 50.556453);
  for (double v : h.value) ASSERT_GE(v, 15.0);
  EXPECT_EQ(e.derivatives.method, DerivativeMethod::kCentralDifferences);
  // [fit] free: Cn, Ct, Cm and the seabed's friction, not EA.
  ASSERT_TRUE(e.default_free.has_value());
  EXPECT_EQ(*e.default_free, (std::array<bool, kNumCoefficients>{false, true, true, true, false, false, true}));
  // [fit] predict: the whole record, which validate predicts from this fit.
  EXPECT_EQ(e.predictions,
            std::vector<std::string>{kSourceDir + "/data/experiments/predict_only/lindahl_T3.5s_whole_record.toml"});
  EXPECT_FALSE(IsGiven(h.sigma));  // estimated
  EXPECT_TRUE(h.fit_time_shift);
  EXPECT_EQ(h.time_shift_lower_s, -14.0);
  EXPECT_EQ(h.time_shift_upper_s, -10.5);
  EXPECT_EQ(e.steady_state.period_s, 3.5);
  EXPECT_EQ(e.steady_state.from_s, 10.5);
  EXPECT_EQ(e.spec.numerics.duration_s, 14.0) << "the fit simulates to the period's end";
}

// The same record whole, for predictions (report --predict): every sample of 0-14 s, the
// slack phases too (14001 times at 1 ms less the missing 7.500 s).
TEST(BundledExperiments, LindahlWholeRecordForPredictions) {
  const Experiment e = ReadBundled("predict_only/lindahl_T3.5s_whole_record");
  ASSERT_EQ(e.histories.size(), 1u);
  EXPECT_EQ(e.histories[0].time_s.size(), 14000u);
  EXPECT_EQ(e.histories[0].value_window_dropped, 0u);
  EXPECT_FALSE(e.default_free.has_value());
}

TEST(BundledExperiments, WardNylonReelInSyntheticConvertsLbfToNewtons) {
  const Experiment e = ReadBundled("ward_nylon_reelin_synthetic");
  EXPECT_EQ(e.spec.name, "ward_nylon_reelin");
  ASSERT_EQ(e.histories.size(), 1u);
  const MeasuredHistory& h = e.histories[0];
  ASSERT_EQ(h.time_s.size(), 114u);
  EXPECT_DOUBLE_EQ(h.time_s.front(), 0.011);
  EXPECT_DOUBLE_EQ(h.value.front(), 0.949 * kLbf_N);  // 4.2212 N
  EXPECT_DOUBLE_EQ(h.time_s.back(), 4.978);
  EXPECT_DOUBLE_EQ(h.value.back(), 1.04 * kLbf_N);
  // 1% of the static 4.27318 N, given in lbf.
  EXPECT_NEAR(h.sigma, 0.0427318, 1e-6);
  ExpectOnCleanHistory(h, kSourceDir + "/data/synthetic/ward_nylon_reelin/clean/top_tension.csv",
                       "top_tension_N");
}

TEST(BundledExperiments, MeggittNylonBuoySyntheticHasFiveHistories) {
  const Experiment e = ReadBundled("meggitt_nylon_buoy_relaxation_synthetic");
  EXPECT_EQ(e.spec.name, "meggitt_nylon_buoy_relaxation");
  ASSERT_EQ(e.histories.size(), 5u);
  const std::string clean =
      kSourceDir + "/data/synthetic/meggitt_nylon_buoy_relaxation/clean/history.csv";
  struct Expected {
    const char* label;
    Quantity quantity;
    std::size_t size;
    double t0, v0, t1, v1, sigma;
    const char* clean_column;
  };
  const Expected expected[] = {
      // The tension windowed to [0.5, 8] s: 80 of the 85 points.
      {"anchor tension", Quantity::kTopTension, 80, 0.518, 0.539, 7.962, 0.552,
       0.005503678217308624, "tension_fixed_end_N"},
      {"buoy x", Quantity::kSphereX, 126, 0.021, 0.595, 7.96, 0.0103, 0.012, "sphere_x_m"},
      {"buoy y", Quantity::kSphereY, 122, 0.02, -1.28, 7.954, -1.2, 0.026037893397264266,
       "sphere_y_m"},
      {"buoy vx", Quantity::kSphereVx, 135, 0.031, -0.102, 7.957, -0.0176, 0.008755309902501576,
       "sphere_vx_m_s"},
      {"buoy vy", Quantity::kSphereVy, 91, 0.051, 0.0636, 7.953, 0.00499, 0.002630368796754761,
       "sphere_vy_m_s"},
  };
  for (std::size_t i = 0; i < 5; ++i) {
    SCOPED_TRACE(expected[i].label);
    const MeasuredHistory& h = e.histories[i];
    EXPECT_EQ(h.label, expected[i].label);
    EXPECT_EQ(h.quantity, expected[i].quantity);
    ASSERT_EQ(h.time_s.size(), expected[i].size);
    EXPECT_DOUBLE_EQ(h.time_s.front(), expected[i].t0);
    EXPECT_DOUBLE_EQ(h.value.front(), expected[i].v0);
    EXPECT_DOUBLE_EQ(h.time_s.back(), expected[i].t1);
    EXPECT_DOUBLE_EQ(h.value.back(), expected[i].v1);
    EXPECT_DOUBLE_EQ(h.sigma, expected[i].sigma);
    ExpectOnCleanHistory(h, clean, expected[i].clean_column);
  }
}

TEST(BundledExperiments, MoorDynSets) {
  struct Expected {
    const char* name;
    const char* case_name;
    std::size_t histories, samples;
    double duration_s, last_time_s, first_tension_N;
  };
  const Expected expected[] = {
      {"ward_rubber_payout_moordyn", "ward_rubber_payout_moordyn", 3, 551, 5.5, 5.5, 4.382461},
      {"ward_nylon_reelin_moordyn", "ward_nylon_reelin_moordyn", 3, 551, 5.5, 5.5, 4.2735149},
      {"meggitt_nylon_buoy_relaxation_moordyn", "meggitt_nylon_buoy_relaxation_moordyn", 5, 1001,
       10.0, 10.0, 0.57275663},
      {"meggitt_rubber_anchor_last_moordyn", "meggitt_rubber_anchor_last_moordyn", 5, 301, 3.0, 3.0,
       0.0098432427},
  };
  for (const Expected& x : expected) {
    SCOPED_TRACE(x.name);
    const Experiment e = ReadBundled(x.name);
    EXPECT_EQ(e.spec.name, x.case_name);
    EXPECT_EQ(e.spec.model.law, ConstitutiveLaw::kLinear);  // MoorDyn's law
    EXPECT_DOUBLE_EQ(e.spec.numerics.duration_s, x.duration_s);
    ASSERT_EQ(e.histories.size(), x.histories);
    for (const MeasuredHistory& h : e.histories) {
      EXPECT_EQ(h.time_s.size(), x.samples) << h.label;
      EXPECT_FALSE(IsGiven(h.sigma)) << h.label;  // "estimate"
      EXPECT_DOUBLE_EQ(h.time_s.back(), x.last_time_s);
    }
    EXPECT_EQ(e.histories[0].quantity, Quantity::kTopTension);
    EXPECT_DOUBLE_EQ(e.histories[0].time_s.front(), 0.0);
    EXPECT_DOUBLE_EQ(e.histories[0].value.front(), x.first_tension_N);
    EXPECT_EQ(e.joint, std::vector<std::string>{"moordyn"});  // validate's joint_moordyn
  }
  // Where the MoorDyn set-up differs from the bundled cases.
  const Experiment payout = ReadBundled("ward_rubber_payout_moordyn");
  EXPECT_DOUBLE_EQ(payout.spec.winch.start_s, 0.5);
  EXPECT_EQ(payout.histories[1].quantity, Quantity::kSphereY);
  EXPECT_DOUBLE_EQ(payout.histories[1].value.front(), -2.2590465);
  EXPECT_DOUBLE_EQ(payout.histories[2].value.back(), -0.88800682);
  EXPECT_DOUBLE_EQ(ReadBundled("ward_nylon_reelin_moordyn").spec.winch.start_s, 0.5);
  const Experiment buoy = ReadBundled("meggitt_nylon_buoy_relaxation_moordyn");
  EXPECT_EQ(buoy.spec.initial.kind, InitialKind::kStraight);
  EXPECT_EQ(buoy.spec.initial.sphere_position_m, (Vec2{0.6, -1.30185}));
  EXPECT_DOUBLE_EQ(buoy.spec.initial.tension_N, 0.573);
  EXPECT_DOUBLE_EQ(buoy.histories[1].value.front(), 0.6);
  EXPECT_DOUBLE_EQ(buoy.histories[4].value.back(), 3.8738505e-05);
}

// [numerics] overrides the case's discretisation for the fit, validated like the case's.
TEST(ExperimentNumerics, OverridesAndErrors) {
  const auto dir = ScratchDir("numerics");
  std::filesystem::copy_file(kSourceDir + "/tests/data/histories/webplotdigitizer_top_tension.csv", dir / "wpd.csv");
  const std::string head = "[experiment]\nname = \"n\"\ncase = \"" + kSourceDir +
                           "/data/cases/ward_rubber_payout.toml\"\n\n";
  const std::string history = "[[history]]\nfile = \"wpd.csv\"\nquantity = \"top_tension\"\nheaderless = true\n"
                              "time_units = \"s\"\nvalue_units = \"N\"\nsigma = 0.05\n";
  WriteText(dir / "good.toml", head + "[numerics]\nnodes = 12\nintegrator = \"sdirk3\"\nstep_s = 0.002\n\n" + history);
  const Experiment e = ReadExperimentFile((dir / "good.toml").string());
  EXPECT_EQ(e.spec.numerics.nodes, 12);
  EXPECT_EQ(e.spec.numerics.integrator, IntegratorKind::kSdirk3);
  EXPECT_DOUBLE_EQ(e.spec.numerics.step_s, 0.002);
  EXPECT_EQ(e.derivatives.method, DerivativeMethod::kDual);
  WriteText(dir / "differences.toml",
            head + "[numerics]\nderivatives = \"central_differences\"\ndifference_step = 0.003\n\n" + history);
  const Experiment d = ReadExperimentFile((dir / "differences.toml").string());
  EXPECT_EQ(d.derivatives.method, DerivativeMethod::kCentralDifferences);
  EXPECT_DOUBLE_EQ(d.derivatives.relative_step, 0.003);
  EXPECT_FALSE(d.default_free.has_value());
  // [fit] free: the record's own default set, in kCoefficientNames order.
  WriteText(dir / "free.toml", head + "[fit]\nfree = [\"friction\", \"Cn\"]\n\n" + history);
  const Experiment f = ReadExperimentFile((dir / "free.toml").string());
  ASSERT_TRUE(f.default_free.has_value());
  EXPECT_EQ(*f.default_free, (std::array<bool, kNumCoefficients>{false, true, false, false, false, false, true}));
  const std::pair<std::string, std::string> bad[] = {
      {"[numerics]\nnodes = 2\n", "numerics.nodes = 2"},
      {"[numerics]\nintegrator = \"euler\"\n", "numerics.integrator"},
      {"[numerics]\nstep_s = -1.0\n", "numerics.step_s = -1"},
      {"[numerics]\nnode = 10\n", "node"},
  };
  for (const auto& [table, expected] : bad) {
    WriteText(dir / "bad.toml", head + table + "\n" + history);
    try {
      ReadExperimentFile((dir / "bad.toml").string());
      ADD_FAILURE() << "no error for " << table;
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("bad.toml:"), std::string::npos) << message;
      EXPECT_NE(message.find(expected), std::string::npos) << message;
    }
  }
}

// value_window keeps the samples whose value lies in it, compared in the column's unit
// (as sigma is given): here lbf, 1 lbf = 4.448 N, so [1, 1.05] lbf keeps 4.5 N and 4.6 N
// and leaves 4.3 N and 4.9 N out; window_s applies first.
TEST(ExperimentValueWindow, KeepsTheSamplesInRangeInTheColumnsUnit) {
  const auto dir = ScratchDir("value_window");
  WriteText(dir / "h.csv",
            "time_s,top_tension_lbf\n0.1,0.96669\n0.2,1.01164\n0.3,1.03412\n0.4,1.10157\n0.5,1.02\n");
  const std::string text = "[experiment]\nname = \"v\"\ncase = \"" + kSourceDir +
                           "/data/cases/ward_rubber_payout.toml\"\n\n[[history]]\nfile = \"h.csv\"\n"
                           "quantity = \"top_tension\"\ncolumn = \"top_tension_lbf\"\nsigma = 0.01\n"
                           "window_s = [0.0, 0.45]\nvalue_window = [1.0, 1.05]\n";
  WriteText(dir / "v.toml", text);
  const Experiment e = ReadExperimentFile((dir / "v.toml").string());
  ASSERT_EQ(e.histories.size(), 1u);
  const MeasuredHistory& h = e.histories[0];
  ASSERT_EQ(h.time_s.size(), 2u);
  EXPECT_DOUBLE_EQ(h.time_s[0], 0.2);
  EXPECT_DOUBLE_EQ(h.time_s[1], 0.3);
  EXPECT_NEAR(h.value[0], 1.01164 * 4.4482216152605, 1e-12);
}

// [experiment]'s time_shift keys are one clock for every history that gives none of its
// own (HistoryClocks numbers the clocks); a history's own keys replace it; its errors name
// the [experiment] key.
TEST(ExperimentClock, SharedByHistoriesWithoutTheirOwn) {
  const auto dir = ScratchDir("clock");
  std::filesystem::copy_file(kSourceDir + "/tests/data/histories/webplotdigitizer_top_tension.csv", dir / "wpd.csv");
  const std::string head = "[experiment]\nname = \"c\"\ncase = \"" + kSourceDir +
                           "/data/cases/ward_rubber_payout.toml\"\n";
  const std::string clock = "time_shift = \"free\"\ntime_shift_s = 0.01\ntime_shift_range_s = [-0.2, 0.2]\n";
  auto history = [](const std::string& label, const std::string& extra) {
    return "[[history]]\nlabel = \"" + label + "\"\nfile = \"wpd.csv\"\nquantity = \"top_tension\"\n" +
           "headerless = true\ntime_units = \"s\"\nvalue_units = \"N\"\nsigma = 0.05\n" + extra;
  };
  WriteText(dir / "shared.toml", head + clock + history("a", "") + history("own", "time_shift_s = 0.05\n") +
                                     history("b", ""));
  const Experiment e = ReadExperimentFile((dir / "shared.toml").string());
  ASSERT_EQ(e.histories.size(), 3u);
  EXPECT_TRUE(e.histories[0].shared_clock);
  EXPECT_TRUE(e.histories[0].fit_time_shift);
  EXPECT_EQ(e.histories[0].time_shift_s, 0.01);
  EXPECT_EQ(e.histories[0].ShiftLower(), -0.2);
  EXPECT_EQ(e.histories[0].ShiftUpper(), 0.2);
  EXPECT_FALSE(e.histories[1].shared_clock);  // its own, fixed at 0.05 s
  EXPECT_FALSE(e.histories[1].fit_time_shift);
  EXPECT_EQ(e.histories[1].time_shift_s, 0.05);
  EXPECT_TRUE(e.histories[2].shared_clock);
  EXPECT_EQ(HistoryClocks(e.histories), (std::vector<int>{0, 1, 0}));

  // Without [experiment] keys every history has its own clock, as before.
  WriteText(dir / "own.toml", head + history("a", "") + history("b", ""));
  const Experiment own = ReadExperimentFile((dir / "own.toml").string());
  EXPECT_FALSE(own.histories[0].shared_clock);
  EXPECT_EQ(HistoryClocks(own.histories), (std::vector<int>{0, 1}));

  WriteText(dir / "bad.toml", head + "time_shift_range_s = [-0.1, 0.1]\n" + history("a", ""));
  try {
    ReadExperimentFile((dir / "bad.toml").string());
    ADD_FAILURE() << "no error for a range without a free shift";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("bad.toml:4:1: experiment.time_shift_range_s = [-0.1, 0.1]: bounds a "
                                             "free shift"),
              std::string::npos)
        << error.what();
  }
}

TEST(Quantities, NamesAndUnits) {
  EXPECT_STREQ(QuantityName(Quantity::kTopTension), "top_tension");
  EXPECT_STREQ(QuantityName(Quantity::kSphereVy), "sphere_vy");
  EXPECT_STREQ(SiUnit(Quantity::kSphereTension), "N");
  EXPECT_STREQ(SiUnit(Quantity::kSphereY), "m");
  EXPECT_STREQ(SiUnit(Quantity::kSphereVx), "m/s");
}

// Two experiments of one name (and no sphere_group) would share "sphere of NAME": Fit()
// itself refuses them, whoever calls it (before, only the command line checked).
TEST(FitInputs, TwoExperimentsWithOneNameAreRefusedByFit) {
  const std::string path = std::string(CABLEFIT_SOURCE_DIR) + "/data/experiments/ward_rubber_payout_synthetic.toml";
  const Experiment e = ReadExperimentFile(path);
  try {
    Fit({e, e}, FitSettings{});
    FAIL() << "no error for two experiments named " << e.name;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("experiment name '" + e.name + "' is also used by"), std::string::npos)
        << error.what();
  }
}

// An experiment whose case has an anchor instead of a sphere: CD and CLm have nothing to
// act on, so the layout holds them at 0 (not NaN from an absent [sphere]) and says why.
TEST(FitInputs, AnAnchoredExperimentHoldsTheSphereCoefficientsAtZero) {
  Experiment e;
  e.name = "anchored";
  e.spec = ReadCaseFile(std::string(CABLEFIT_SOURCE_DIR) + "/tests/data/verification/two_fixed_points.toml");
  ASSERT_EQ(e.spec.end0, EndKind::kAnchor);
  MeasuredHistory h;
  h.label = "top tension";
  h.time_s = {0.0, 0.05};
  h.value = {5.68, 5.68};
  e.histories = {h};
  const Layout layout = MakeLayout({e}, FitSettings{});  // default: EA, Cn, Ct, Cm, CD free
  int warned = 0;
  for (const Parameter& p : layout.parameters) {
    if (p.coefficient != "CD" && p.coefficient != "CLm") continue;
    EXPECT_FALSE(p.free) << p.Name();
    EXPECT_EQ(p.start, 0.0) << p.Name();
  }
  for (const std::string& w : layout.warnings) warned += w.find("has an anchored end and no sphere") != std::string::npos;
  EXPECT_EQ(warned, 1);  // CD only: CLm is not free by default
  for (const Parameter& p : layout.parameters) {
    if (p.coefficient == "EA") {
      EXPECT_TRUE(p.free);
    }
  }
}

// The seabed's friction is one parameter per cable group, whichever experiment comes
// first: two on one cable, one with a floor (friction 0.3) and one without. With friction
// free the parameter is free from 0.3 in either order, with no "has no seabed" warning; held,
// it starts at 0.3 too (the floorless one's 0 acts on nothing and is no disagreement).
TEST(FitInputs, FrictionIsTheFlooredExperimentsInEitherOrder) {
  auto experiment = [](const std::string& name, bool floor) {
    Experiment e;
    e.name = name;
    e.spec = ReadCaseFile(std::string(CABLEFIT_SOURCE_DIR) + "/tests/data/verification/two_fixed_points.toml");
    e.spec.seabed.present = floor;
    e.spec.seabed.y_m = -100.0;
    e.spec.seabed.friction = floor ? 0.3 : 0.0;
    MeasuredHistory h;
    h.label = "top tension";
    h.time_s = {0.0, 0.05};
    h.value = {5.68, 5.68};
    e.histories = {h};
    return e;
  };
  const Experiment floored = experiment("floored", true), bare = experiment("bare", false);
  for (bool free : {true, false}) {
    FitSettings settings;
    settings.free[kFrictionIndex] = free;
    for (const std::vector<Experiment>& order : {std::vector<Experiment>{bare, floored}, std::vector<Experiment>{floored, bare}}) {
      const Layout layout = MakeLayout(order, settings);
      int friction = 0;
      for (const Parameter& p : layout.parameters) {
        if (p.coefficient != "friction") continue;
        ++friction;
        EXPECT_EQ(p.free, free) << order[0].name;
        EXPECT_EQ(p.start, 0.3) << order[0].name;
      }
      EXPECT_EQ(friction, 1);
      for (const std::string& w : layout.warnings) EXPECT_EQ(w.find("friction"), std::string::npos) << w;
    }
  }
}

}  // namespace experiment_test
}  // namespace cablefit
