// Tests of the experiment-file and history-CSV readers (fit/experiment.h,
// fit/history_csv.h, docs/experiment-format.md): every bundled experiment file reads, with
// its histories in SI (the reel-in's lbf become N and agree with the clean history); a
// byte-order mark and CRLF endings read as plain files do; the headerless WebPlotDigitizer
// form reads; times stepping backwards are an error or, asked for, sorted; and every kind
// of bad experiment file or CSV is an InputError naming the file, the line, the key or
// column and the offending value.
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

namespace cablefit {
namespace {

const std::string kSourceDir = CABLEFIT_SOURCE_DIR;
constexpr double kLbf_N = 4.4482216152605;

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh directory under the test temp dir.
std::filesystem::path ScratchDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("cablefit_experiment_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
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

// ---------------------------------------------------------------------------------------
// CSV forms.

const char kPlainCsv[] =
    "time_s,top_tension_N\n"
    "0.1,4.38\n"
    "0.2,4.37\n"
    "0.35,4.3\n";

HistoryCsvOptions TensionColumn(const std::string& column = "top_tension_N") {
  HistoryCsvOptions options;
  options.value_column = column;
  options.value_dimension = Dimension::kForce;
  return options;
}

TEST(HistoryCsv, BomAndCrlfReadAsPlain) {
  const auto dir = ScratchDir("bom_crlf");
  const std::string plain = kPlainCsv;
  const std::string crlf = Replace(plain, "\n", "\r\n");
  const std::string bom = "\xEF\xBB\xBF";
  WriteText(dir / "plain.csv", plain);
  WriteText(dir / "bom.csv", bom + plain);
  WriteText(dir / "crlf.csv", crlf);
  WriteText(dir / "bom_crlf.csv", bom + crlf);
  WriteText(dir / "crlf_no_final_newline.csv", crlf.substr(0, crlf.size() - 2));
  const HistoryCsv reference = ReadHistoryCsv((dir / "plain.csv").string(), TensionColumn());
  ASSERT_EQ(reference.time_s.size(), 3u);
  EXPECT_EQ(reference.time_s, (std::vector<double>{0.1, 0.2, 0.35}));  // exactly, from_chars
  EXPECT_EQ(reference.value, (std::vector<double>{4.38, 4.37, 4.3}));
  EXPECT_EQ(reference.line, (std::vector<unsigned>{2, 3, 4}));
  for (const char* name : {"bom.csv", "crlf.csv", "bom_crlf.csv", "crlf_no_final_newline.csv"}) {
    SCOPED_TRACE(name);
    const HistoryCsv h = ReadHistoryCsv((dir / name).string(), TensionColumn());
    EXPECT_EQ(h.time_s, reference.time_s);
    EXPECT_EQ(h.value, reference.value);
    EXPECT_EQ(h.line, reference.line);
    EXPECT_TRUE(h.warnings.empty());
  }
  // And through an experiment file, itself with a byte-order mark and CRLF endings.
  const std::string toml = bom + "[experiment]\r\ncase = \"" + kSourceDir +
                           "/data/cases/ward_rubber_payout.toml\"\r\n\r\n[[history]]\r\n"
                           "file = \"bom_crlf.csv\"\r\nquantity = \"top_tension\"\r\n"
                           "column = \"top_tension_N\"\r\nsigma = 0.04\r\n";
  WriteText(dir / "exp.toml", toml);
  const Experiment e = ReadExperimentFile((dir / "exp.toml").string());
  EXPECT_EQ(e.name, "exp");
  ASSERT_EQ(e.histories.size(), 1u);
  EXPECT_EQ(e.histories[0].label, "top_tension");  // the default: the quantity's name
  EXPECT_EQ(e.histories[0].value, reference.value);
}

TEST(HistoryCsv, UnitsFromHeaders) {
  struct Case {
    const char* header;
    Dimension dimension;
    double to_si;
  };
  const Case cases[] = {
      {"time_s", Dimension::kTime, 1.0},
      {"t_ms", Dimension::kTime, 1e-3},
      {"top_tension_N", Dimension::kForce, 1.0},
      {"top_tension_kN", Dimension::kForce, 1e3},
      {"top_tension_lbf", Dimension::kForce, kLbf_N},
      {"tension_fixed_end_kgf", Dimension::kForce, 9.80665},
      {"sphere_x_m", Dimension::kLength, 1.0},
      {"sphere_x_mm", Dimension::kLength, 1e-3},
      {"sphere_x_cm", Dimension::kLength, 1e-2},
      {"load_z_ft", Dimension::kLength, 0.3048},
      {"load_z_in", Dimension::kLength, 0.0254},
      {"sphere_vy_m_s", Dimension::kSpeed, 1.0},
      {"sphere_vy_ft_s", Dimension::kSpeed, 0.3048},
      {"load_vz_mps", Dimension::kSpeed, 1.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.header);
    const std::optional<Unit> unit = HeaderUnit(c.header);
    ASSERT_TRUE(unit.has_value());
    EXPECT_EQ(unit->dimension, c.dimension);
    EXPECT_DOUBLE_EQ(unit->to_si, c.to_si);
  }
  EXPECT_FALSE(HeaderUnit("top_tension").has_value());
  EXPECT_FALSE(HeaderUnit("top_tension_lb").has_value());
  EXPECT_FALSE(HeaderUnit("time").has_value());
  EXPECT_EQ(UnitList(Dimension::kForce), "N, kN, lbf, kgf");
}

TEST(HistoryCsv, FixtureInLbfWithExtraColumnAndComment) {
  HistoryCsvOptions options = TensionColumn("top_tension_lbf");
  const HistoryCsv h =
      ReadHistoryCsv(kSourceDir + "/tests/data/histories/top_tension_lbf.csv", options);
  ASSERT_EQ(h.time_s.size(), 7u);
  EXPECT_EQ(h.value_unit.spelling, "lbf");
  EXPECT_DOUBLE_EQ(h.value.front(), 0.987 * kLbf_N);
  EXPECT_DOUBLE_EQ(h.time_s.back(), 4.986);
  EXPECT_EQ(h.line.front(), 3u);  // line 1 is a comment, line 2 the header
  // An explicit unit that agrees with the header (lbf) is accepted; one that does not is
  // an error naming both.
  options.value_unit = ParseUnit("lbf");
  EXPECT_NO_THROW(
      ReadHistoryCsv(kSourceDir + "/tests/data/histories/top_tension_lbf.csv", options));
  options.value_unit = ParseUnit("N");
  try {
    ReadHistoryCsv(kSourceDir + "/tests/data/histories/top_tension_lbf.csv", options);
    FAIL() << "no error";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("top_tension_lbf.csv:2:8: column 'top_tension_lbf' is in lbf but "
                           "value_units = \"N\""),
              std::string::npos)
        << message;
  }
}

TEST(HistoryCsv, WebPlotDigitizerHeaderlessForm) {
  const auto dir = ScratchDir("wpd");
  const std::string fixture = kSourceDir + "/tests/data/histories/webplotdigitizer_top_tension.csv";
  std::filesystem::copy_file(fixture, dir / "wpd.csv");
  WriteText(dir / "exp.toml", "[experiment]\nname = \"wpd\"\ncase = \"" + kSourceDir +
                                  "/data/cases/ward_rubber_payout.toml\"\n\n[[history]]\n"
                                  "label = \"top tension (digitized)\"\nfile = \"wpd.csv\"\n"
                                  "quantity = \"top_tension\"\nheaderless = true\n"
                                  "time_units = \"s\"\nvalue_units = \"N\"\nsigma = 0.05\n"
                                  "time_shift = \"free\"\ntime_shift_s = 0.02\n");
  const Experiment e = ReadExperimentFile((dir / "exp.toml").string());
  ASSERT_EQ(e.histories.size(), 1u);
  const MeasuredHistory& h = e.histories[0];
  ASSERT_EQ(h.time_s.size(), 7u);
  EXPECT_DOUBLE_EQ(h.time_s.front(), 0.017241379310344827);
  EXPECT_DOUBLE_EQ(h.value.front(), 4.3856);
  EXPECT_DOUBLE_EQ(h.value.back(), 3.8330);
  EXPECT_DOUBLE_EQ(h.sigma, 0.05);
  EXPECT_TRUE(h.fit_time_shift);
  EXPECT_DOUBLE_EQ(h.time_shift_s, 0.02);
  // The default range of a free shift: its start -+ 0.5 s.
  EXPECT_DOUBLE_EQ(h.ShiftLower(), 0.02 - 0.5);
  EXPECT_DOUBLE_EQ(h.ShiftUpper(), 0.02 + 0.5);

  // In other units: ms and lbf, converted.
  HistoryCsvOptions options;
  options.headerless = true;
  options.time_unit = ParseUnit("ms");
  options.value_unit = ParseUnit("lbf");
  WriteText(dir / "wpd_ms_lbf.csv", "17,0.987\n512,0.922\n");
  const HistoryCsv converted = ReadHistoryCsv((dir / "wpd_ms_lbf.csv").string(), options);
  EXPECT_DOUBLE_EQ(converted.time_s[1], 0.512);
  EXPECT_DOUBLE_EQ(converted.value[0], 0.987 * kLbf_N);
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

TEST(HistoryCsv, BackwardsTimeIsAnErrorUnlessSorted) {
  const auto dir = ScratchDir("backwards");
  const std::string csv =
      "time_s,top_tension_N\n0.1,4.38\n0.25,4.37\n0.2,4.36\n0.4,4.3\n"
      "0.39,4.31\n";
  WriteText(dir / "h.csv", csv);
  const std::string path = (dir / "h.csv").string();
  try {
    ReadHistoryCsv(path, TensionColumn());
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              path +
                  ":4:1: time_s = 0.2: time steps backwards at line 4: 0.2 s after 0.25 s at "
                  "line 3; set sort = true in the experiment file to sort");
  }
  HistoryCsvOptions sorted = TensionColumn();
  sorted.sort = true;
  const HistoryCsv h = ReadHistoryCsv(path, sorted);
  EXPECT_EQ(h.time_s, (std::vector<double>{0.1, 0.2, 0.25, 0.39, 0.4}));
  EXPECT_EQ(h.value, (std::vector<double>{4.38, 4.36, 4.37, 4.31, 4.3}));
  EXPECT_EQ(h.line, (std::vector<unsigned>{2, 4, 3, 6, 5}));
  ASSERT_EQ(h.warnings.size(), 1u);
  EXPECT_NE(h.warnings[0].find("time steps backwards at line 4 (0.2 s after 0.25 s) and at 1 "
                               "more line; sorted by time"),
            std::string::npos)
      << h.warnings[0];

  // Through an experiment file, the warning is kept in the history.
  WriteText(dir / "exp.toml", "[experiment]\ncase = \"" + kSourceDir +
                                  "/data/cases/ward_rubber_payout.toml\"\n[[history]]\n"
                                  "file = \"h.csv\"\nquantity = \"top_tension\"\n"
                                  "column = \"top_tension_N\"\nsigma = 0.04\nsort = true\n");
  const Experiment e = ReadExperimentFile((dir / "exp.toml").string());
  ASSERT_EQ(e.histories[0].warnings.size(), 1u);
  EXPECT_EQ(e.histories[0].time_s.size(), 5u);

  // A duplicate that sorting brings next to its twin is still an error.
  WriteText(dir / "dup.csv", "time_s,top_tension_N\n0.1,4.38\n0.3,4.37\n0.1,4.36\n");
  try {
    ReadHistoryCsv((dir / "dup.csv").string(), sorted);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("dup.csv:4:1: time_s = 0.1: duplicate time: line 4 and line 2 are both "
                        "at 0.1 s"),
              std::string::npos)
        << error.what();
  }
}

// ---------------------------------------------------------------------------------------
// Bad experiment files and CSV files. The base below is valid; each case edits it.
// Lines of the base experiment file:
//   1 [experiment]            5 [[history]]          9 column = "top_tension_N"
//   2 name = "t"              6 label = "top tension" 10 sigma = 0.04
//   3 case = "CASE"           7 file = "h.csv"       11... extra keys
//   4                         8 quantity = "top_tension"

std::string BaseExperiment() {
  return "[experiment]\n"
         "name = \"t\"\n"
         "case = \"" +
         kSourceDir +
         "/data/cases/ward_rubber_payout.toml\"\n"
         "\n"
         "[[history]]\n"
         "label = \"top tension\"\n"
         "file = \"h.csv\"\n"
         "quantity = \"top_tension\"\n"
         "column = \"top_tension_N\"\n"
         "sigma = 0.04\n";
}

struct BadCase {
  std::string name;
  std::vector<std::pair<std::string, std::string>> edits;  // of the base experiment file
  std::string append;                                      // lines added after line 10
  std::string csv;                                         // h.csv (a directory if "DIR")
  // Each must occur in the message; "{dir}" is the scratch directory.
  std::vector<std::string> expected;
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.name; }

std::vector<BadCase> BadCases() {
  const std::string csv = kPlainCsv;
  const std::string exp = "{dir}/exp.toml";
  const std::string h = "{dir}/h.csv";
  const std::string from_exp = "(history 'top tension' of {dir}/exp.toml:7:1)";
  return {
      // --- experiment files -------------------------------------------------------------
      {"UnknownKeyWithSuggestion",
       {{"sigma = 0.04", "sigm = 0.04"}},
       "",
       csv,
       {exp + ":10:1: unknown key 'sigm' in [history[0]]; did you mean 'sigma'?"}},
      {"UnknownTable",
       {},
       "[experimnt]\nname = \"x\"\n",
       csv,
       {exp + ":11:2: unknown table [experimnt]; did you mean 'experiment'?"}},
      {"MissingExperimentTable",
       {{"[experiment]", "# no experiment table"},
        {"name = \"t\"", ""},
        {"case = \"", "# case = \""}},
       "",
       csv,
       {exp + ":1:1: missing required table [experiment]"}},
      {"UnknownTableInsteadOfHistory",
       {{"[[history]]", "[other]"}},
       "",
       csv,
       {exp + ":5:2: unknown table [other]"}},
      {"NoHistoryAtAll",
       {{"[[history]]\n", ""},
        {"label = \"top tension\"\n", ""},
        {"file = \"h.csv\"\n", ""},
        {"quantity = \"top_tension\"\n", ""},
        {"column = \"top_tension_N\"\n", ""},
        {"sigma = 0.04\n", ""}},
       "",
       csv,
       {exp + ":1:1: no [[history]]"}},
      {"HistoryNotAnArrayOfTables",
       {{"[[history]]", "[history]"}},
       "",
       csv,
       {exp + ":5:1: history = {...}: must be an array of tables, [[history]]"}},
      {"MissingCaseKey",
       {{"case = \"", "# case = \""}},
       "",
       csv,
       {exp + ":1:1: missing required key experiment.case"}},
      {"MissingRequiredSigma",
       {{"sigma = 0.04", "# sigma"}},
       "",
       csv,
       {exp + ":5:1: missing required key history[0].sigma"}},
      {"MissingRequiredColumn",
       {{"column = \"top_tension_N\"", "# no column"}},
       "",
       csv,
       {exp + ":5:1: missing required key history[0].column (or headerless = true)"}},
      {"UnknownQuantity",
       {{"quantity = \"top_tension\"", "quantity = \"tension_fixed_end\""}},
       "",
       csv,
       {exp + ":8:1: history[0].quantity = \"tension_fixed_end\": unknown value; allowed: "
              "\"top_tension\", \"sphere_tension\", \"sphere_x\""}},
      {"NegativeSigma",
       {{"sigma = 0.04", "sigma = -0.04"}},
       "",
       csv,
       {exp + ":10:1: history[0].sigma = -0.04: must be a positive finite number"}},
      {"ZeroSigma",
       {{"sigma = 0.04", "sigma = 0"}},
       "",
       csv,
       {exp + ":10:1: history[0].sigma = 0: must be a positive"}},
      {"NanSigma",
       {{"sigma = 0.04", "sigma = nan"}},
       "",
       csv,
       {exp + ":10:1: history[0].sigma = nan: must be a positive finite number"}},
      {"SigmaWrongType",
       {{"sigma = 0.04", "sigma = true"}},
       "",
       csv,
       {exp + ":10:1: history[0].sigma = true: must be a positive number or \"estimate\", not a "
              "boolean"}},
      {"SigmaWrongWord",
       {{"sigma = 0.04", "sigma = \"auto\""}},
       "",
       csv,
       {exp + ":10:1: history[0].sigma = \"auto\": must be a positive number in the value "
              "column's units, or \"estimate\""}},
      {"WindowReversed",
       {},
       "window_s = [2.0, 1.0]\n",
       csv,
       {exp + ":11:1: history[0].window_s = [2, 1]: the lower bound must be below the upper"}},
      {"WindowOutsideData",
       {},
       "window_s = [3.0, 4.0]\n",
       csv,
       {exp + ":11:1: history[0].window_s = [3, 4]: leaves no samples: the data of " + h +
        " span 0.1 to 0.35 s"}},
      {"WindowNotAPair",
       {},
       "window_s = [1.0]\n",
       csv,
       {exp + ":11:1: history[0].window_s = [1]: must be an array of 2 numbers"}},
      {"DuplicateLabels",
       {},
       "\n[[history]]\nlabel = \"top tension\"\nfile = \"h.csv\"\n"
       "quantity = \"top_tension\"\ncolumn = \"top_tension_N\"\n"
       "sigma = 0.04\n",
       csv,
       {exp +
        ":13:1: history[1].label = \"top tension\": duplicate label \"top tension\" "
        "(first at " +
        exp + ":6:1)"}},
      {"MissingCaseFile",
       {{"/data/cases/ward_rubber_payout.toml", "/data/cases/nope.toml"}},
       "",
       csv,
       {exp + ":3:1: experiment.case = \"", "nope.toml\": no such case file",
        "/data/cases/nope.toml"}},
      {"ErrorInsideCaseKeepsItsPlace",
       {{kSourceDir + "/data/cases/ward_rubber_payout.toml", "case.toml"}},
       "",
       csv,
       {"{dir}/case.toml:1:1: missing required table [cable]", "(the case of " + exp + ":3:1)"}},
      {"MissingCsvFile",
       {{"file = \"h.csv\"", "file = \"missing.csv\""}},
       "",
       csv,
       {exp +
        ":7:1: history[0].file = \"missing.csv\": no such history CSV file {dir}/missing.csv"}},
      {"CsvIsADirectory",
       {},
       "",
       "DIR",
       {exp + ":7:1: history[0].file = \"h.csv\": " + h + " is a directory"}},
      {"TensionInMetres",
       {},
       "value_units = \"m\"\n",
       csv,
       {exp + ":11:1: history[0].value_units = \"m\": a length unit does not fit quantity "
              "\"top_tension\", a force (N, kN, lbf, kgf)"}},
      {"UnknownUnitKey",
       {},
       "value_units = \"lb\"\n",
       csv,
       {exp + ":11:1: history[0].value_units = \"lb\": unknown unit; allowed for quantity "
              "\"top_tension\": N, kN, lbf, kgf"}},
      {"HeaderlessWithoutUnits",
       {{"column = \"top_tension_N\"", "headerless = true"}},
       "",
       "0.1,4.3\n0.2,4.2\n",
       {exp + ":5:1: missing required key history[0].time_units for headerless = true"}},
      {"DataPastDuration",
       {},
       "",
       "time_s,top_tension_N\n0.1,4.38\n5.2,4.37\n",
       {exp + ":7:1: history[0].file = \"h.csv\": the data run to 5.2 s (" + h + ":3)",
        "past the case's numerics.duration_s = 5 s"}},
      {"DataPastDurationWithFreeShiftMargin",
       {},
       "time_shift = \"free\"\n",
       "time_s,top_tension_N\n0.1,4.38\n5.6,4.37\n",
       {"the data run to 5.6 s", "numerics.duration_s = 5 s",
        "with time_shift = \"free\" the data may reach 0.5 s beyond"}},
      {"DataBeforeZero",
       {},
       "",
       "time_s,top_tension_N\n-0.1,4.38\n0.2,4.37\n",
       {exp + ":7:1: history[0].file = \"h.csv\": the data start at -0.1 s (" + h + ":2)",
        "before the simulation starts at t = 0"}},
      {"DataBeforeZeroAfterShift",
       {},
       "time_shift_s = 0.5\n",
       csv,
       {exp + ":7:1: history[0].file = \"h.csv\": the data start at 0.1 s",
        "minus time_shift_s = 0.5 s, before the simulation starts at t = 0"}},
      {"TimeShiftRangeWithFixedShift",
       {},
       "time_shift_range_s = [-0.1, 0.1]\n",
       csv,
       {exp + ":11:1: history[0].time_shift_range_s = [-0.1, 0.1]: bounds a free shift: it needs "
              "time_shift = \"free\""}},
      {"TimeShiftRangeReversed",
       {},
       "time_shift = \"free\"\ntime_shift_range_s = [0.1, -0.1]\n",
       csv,
       {exp + ":12:1: history[0].time_shift_range_s = [0.1, -0.1]: the lower bound must be below the upper"}},
      {"TimeShiftRangeWithoutStart",
       {},
       "time_shift = \"free\"\ntime_shift_s = 0.2\ntime_shift_range_s = [-0.1, 0.1]\n",
       csv,
       {exp + ":13:1: history[0].time_shift_range_s = [-0.1, 0.1]: [-0.1, 0.1] s does not contain the "
              "start value time_shift_s = 0.2 s"}},
      {"TimeShiftRangeNotFinite",
       {},
       "time_shift = \"free\"\ntime_shift_range_s = [-inf, 0.1]\n",
       csv,
       {"history[0].time_shift_range_s", "must be a finite number"}},
      {"DataPastDurationBeyondShiftRange",
       {},
       "time_shift = \"free\"\ntime_shift_range_s = [-0.5, 0.2]\n",
       "time_s,top_tension_N\n0.1,4.38\n5.3,4.37\n",
       {"the data run to 5.3 s", "numerics.duration_s = 5 s",
        "with time_shift = \"free\" the data may reach 0.2 s beyond"}},
      {"DataBeforeZeroBeyondShiftRange",
       {},
       "time_shift = \"free\"\ntime_shift_range_s = [-0.2, 0.5]\n",
       "time_s,top_tension_N\n-0.3,4.38\n0.2,4.37\n",
       {"the data start at -0.3 s", "before the simulation starts at t = 0",
        "with time_shift = \"free\" the data may reach 0.2 s beyond"}},
      {"UnknownTimeShift",
       {},
       "time_shift = \"fitted\"\n",
       csv,
       {exp + ":11:1: history[0].time_shift = \"fitted\": unknown value; allowed: \"fixed\", "
              "\"free\""}},
      // --- CSV files --------------------------------------------------------------------
      {"MissingColumnListsAvailable",
       {},
       "",
       "time_s,top_tension_lbf\n0.1,0.98\n",
       {h + ":1:1: no value column 'top_tension_N'; the columns are 'time_s', 'top_tension_lbf' " +
        from_exp}},
      {"MissingTimeColumn",
       {},
       "",
       "t_s,top_tension_N\n0.1,4.3\n",
       {h + ":1:1: no time column 'time_s'; the columns are 't_s', 'top_tension_N'"}},
      {"HeaderlessFileReadAsNamed",
       {},
       "",
       "0.1,4.3\n0.2,4.2\n",
       {h + ":1:1: no time column 'time_s'; the columns are '0.1', '4.3'",
        "set headerless = true"}},
      {"MalformedNumber",
       {},
       "",
       "time_s,top_tension_N\n0.1,4.38\n0.2,4.3x\n",
       {h + ":3:5: top_tension_N = \"4.3x\": must be a number " + from_exp}},
      {"MalformedTime",
       {},
       "",
       "time_s,top_tension_N\n0.1,4.38\n0..2,4.3\n",
       {h + ":3:1: time_s = \"0..2\": must be a number"}},
      {"EmptyCell",
       {},
       "",
       "time_s,top_tension_N\n0.1,4.38\n0.2,\n",
       {h + ":3:5: top_tension_N = \"\": must be a number, not an empty cell"}},
      {"NanInCsv",
       {},
       "",
       "time_s,top_tension_N\n0.1,nan\n",
       {h + ":2:5: top_tension_N = \"nan\": must be a finite number"}},
      {"InfInCsv",
       {},
       "",
       "time_s,top_tension_N\n0.1,4.3\n0.2,-inf\n",
       {h + ":3:5: top_tension_N = \"-inf\": must be a finite number"}},
      {"TooFewCells",
       {},
       "",
       "time_s,top_tension_N\n0.1,4.38\n0.2\n",
       {h + ":3:1: row has 1 cell, too few: the header (line 1) has 2"}},
      {"TooManyCells",
       {},
       "",
       "time_s,top_tension_N\n0.1,4.38\n0.2,4.3,7\n",
       {h + ":3:9: row has 3 cells, too many: the header (line 1) has 2"}},
      {"DuplicateTime",
       {},
       "",
       "time_s,top_tension_N\n0.1,4.38\n0.2,4.37\n0.2,4.36\n",
       {h + ":4:1: time_s = 0.2: duplicate time: line 4 and line 3 are both at 0.2 s"}},
      {"BackwardsTime",
       {},
       "",
       "time_s,top_tension_N\n0.1,4.38\n0.3,4.37\n0.25,4.36\n",
       {h + ":4:1: time_s = 0.25: time steps backwards at line 4: 0.25 s after 0.3 s at line 3; "
            "set sort = true in the experiment file to sort"}},
      {"UnknownUnitInHeader",
       {{"top_tension_N", "top_tension_lb"}},
       "",
       "time_s,top_tension_lb\n0.1,0.98\n",
       {h + ":1:8: column 'top_tension_lb': unknown unit 'lb' (known: N, kN, lbf, kgf)"}},
      {"HeaderUnitDoesNotFitQuantity",
       {{"top_tension_N", "top_tension_m"}},
       "",
       "time_s,top_tension_m\n0.1,0.98\n",
       {h + ":1:8: column 'top_tension_m': unit m is a length, but this column must be a force"}},
      {"HeaderUnitDisagreesWithValueUnits",
       {},
       "value_units = \"lbf\"\n",
       csv,
       {h + ":1:8: column 'top_tension_N' is in N but value_units = \"lbf\""}},
      {"EmptyCsv",
       {},
       "",
       "",
       {h + ":1: empty history CSV: no header and no data rows " + from_exp}},
      {"HeaderOnlyCsv",
       {},
       "",
       "time_s,top_tension_N\n",
       {h + ":1: history CSV has a header but no data rows"}},
      {"HeaderlessWithHeaderLine",
       {{"column = \"top_tension_N\"",
         "headerless = true\ntime_units = \"s\"\nvalue_units = \"N\""}},
       "",
       "x,y\n0.1,4.3\n",
       {h + ":1:1: x (time) = \"x\": must be a number (headerless = true: every line, the first "
            "too, must be two numbers)"}},
  };
}

class BadExperimentTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadExperimentTest, ThrowsInputErrorNamingFileLineKeyAndValue) {
  const BadCase& c = GetParam();
  const auto dir = ScratchDir("bad_" + c.name);
  std::string text = BaseExperiment();
  for (const auto& [from, to] : c.edits) {
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text = Replace(text, from, Replace(to, "{dir}", dir.string()));
  }
  text += c.append;
  WriteText(dir / "exp.toml", text);
  if (c.csv == "DIR") {
    std::filesystem::create_directory(dir / "h.csv");
  } else {
    WriteText(dir / "h.csv", c.csv);
  }
  WriteText(dir / "case.toml", "[case]\nname = \"broken\"\n");  // for the case-error test
  try {
    ReadExperimentFile((dir / "exp.toml").string());
    FAIL() << "no InputError for " << c.name;
  } catch (const InputError& error) {
    const std::string message = error.what();
    for (const std::string& expected : c.expected) {
      EXPECT_NE(message.find(Replace(expected, "{dir}", dir.string())), std::string::npos)
          << "expected: " << Replace(expected, "{dir}", dir.string()) << "\n  actual: " << message;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Experiment, BadExperimentTest, ::testing::ValuesIn(BadCases()),
                         [](const ::testing::TestParamInfo<BadCase>& info) {
                           return info.param.name;
                         });

// A free shift's range sets how far the data may reach beyond the simulated interval:
// before t = 0 by start - lower (a smaller shift brings them in), past the duration by
// upper - start. The mirrored ranges are refused (DataPastDurationBeyondShiftRange,
// DataBeforeZeroBeyondShiftRange above).
TEST(Experiment, TimeShiftRangeSetsHowFarTheDataMayReach) {
  const auto dir = ScratchDir("shift_range");
  const std::string base = BaseExperiment();
  WriteText(dir / "late.toml", base + "time_shift = \"free\"\ntime_shift_range_s = [-0.2, 0.5]\n");
  WriteText(dir / "early.toml", base + "time_shift = \"free\"\ntime_shift_range_s = [-0.5, 0.2]\n");
  WriteText(dir / "h.csv", "time_s,top_tension_N\n0.1,4.38\n5.3,4.37\n");  // 0.3 s past 5 s
  const Experiment late = ReadExperimentFile((dir / "late.toml").string());
  EXPECT_EQ(late.histories[0].ShiftLower(), -0.2);
  EXPECT_EQ(late.histories[0].ShiftUpper(), 0.5);
  WriteText(dir / "h.csv", "time_s,top_tension_N\n-0.3,4.38\n0.2,4.37\n");  // 0.3 s before 0
  const Experiment early = ReadExperimentFile((dir / "early.toml").string());
  EXPECT_EQ(early.histories[0].ShiftLower(), -0.5);
  EXPECT_EQ(early.histories[0].ShiftUpper(), 0.2);
}

TEST(ExperimentErrors, MissingFileAndDirectory) {
  const auto dir = ScratchDir("missing");
  EXPECT_THROW(
      {
        try {
          ReadExperimentFile((dir / "none.toml").string());
        } catch (const InputError& error) {
          EXPECT_EQ(std::string(error.what()),
                    (dir / "none.toml").string() + ": cannot read experiment file: no such file");
          throw;
        }
      },
      InputError);
  EXPECT_THROW(ReadExperimentFile(dir.string()), InputError);
  WriteText(dir / "empty.toml", "\n  \n");
  EXPECT_THROW(ReadExperimentFile((dir / "empty.toml").string()), InputError);
  WriteText(dir / "syntax.toml", "[experiment\nname = 1\n");
  try {
    ReadExperimentFile((dir / "syntax.toml").string());
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("syntax.toml:1:"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("TOML syntax error"), std::string::npos);
  }
  // The CSV reader on its own: a missing file and a directory.
  try {
    ReadHistoryCsv((dir / "none.csv").string(), TensionColumn());
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              (dir / "none.csv").string() + ": cannot read history CSV: no such file");
  }
  try {
    ReadHistoryCsv(dir.string(), TensionColumn());
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              dir.string() + ": cannot read history CSV: it is a directory");
  }
}

TEST(Quantities, NamesAndUnits) {
  EXPECT_STREQ(QuantityName(Quantity::kTopTension), "top_tension");
  EXPECT_STREQ(QuantityName(Quantity::kSphereVy), "sphere_vy");
  EXPECT_STREQ(SiUnit(Quantity::kSphereTension), "N");
  EXPECT_STREQ(SiUnit(Quantity::kSphereY), "m");
  EXPECT_STREQ(SiUnit(Quantity::kSphereVx), "m/s");
}

}  // namespace
}  // namespace cablefit

namespace cablefit {
namespace {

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

}  // namespace
}  // namespace cablefit

namespace cablefit {
namespace {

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

}  // namespace
}  // namespace cablefit
