// Tests of the history-CSV reader (fit/history_csv.h, docs/experiment-format.md): a
// byte-order mark and CRLF endings read as plain files do, directly and through an
// experiment file; units from the column headers; a fixture in lbf with an extra column and
// a comment; the headerless WebPlotDigitizer form; times stepping backwards are an error
// or, asked for, sorted (with a warning).
#include "fit/history_csv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fit/experiment.h"
#include "src/error.h"
#include "tests/experiment_test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace history_csv_test {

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

// What a European spreadsheet writes: ';' between cells and decimal commas, or tabs:
// detected, or given, the numbers are the plain file's exactly (reference: kPlainCsv read
// as it is). A delimiter given that the file does not use is named in the message, as is a
// decimal comma with a ',' delimiter; through an experiment file the keys are
// `delimiter` and `decimal`.
TEST(HistoryCsv, SemicolonsTabsAndDecimalCommas) {
  const HistoryCsv reference = ParseHistoryCsvText(kPlainCsv, "plain.csv", TensionColumn());
  const std::string semicolons = "time_s;top_tension_N\n0,1;4,38\n0,2;4,37\n0,35;4,3\n";
  const std::string tabs = "time_s\ttop_tension_N\n0.1\t4.38\n0.2\t4.37\n0.35\t4.3\n";
  for (const std::string& text : {semicolons, tabs}) {
    const HistoryCsv h = ParseHistoryCsvText(text, "dialect.csv", TensionColumn());
    EXPECT_EQ(h.time_s, reference.time_s) << text;
    EXPECT_EQ(h.value, reference.value) << text;
  }
  EXPECT_EQ(ParseHistoryCsvText(semicolons, "s.csv", TensionColumn()).delimiter, ';');
  EXPECT_TRUE(ParseHistoryCsvText(semicolons, "s.csv", TensionColumn()).decimal_comma);
  EXPECT_FALSE(reference.decimal_comma);
  HistoryCsvOptions given = TensionColumn();
  given.delimiter = ';';
  given.decimal = ',';
  EXPECT_EQ(ParseHistoryCsvText(semicolons, "s.csv", given).value, reference.value);
  // A ',' delimiter given to a ';' file: the missing column's message says what was seen.
  given.delimiter = ',';
  given.decimal = '.';
  try {
    ParseHistoryCsvText(semicolons, "s.csv", given);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no time column 'time_s'; the columns are 'time_s;top_tension_N'; the "
                                         "file's first line is separated by ';', not by the delimiter given, ','"),
              std::string::npos)
        << e.what();
  }
  // Decimal commas in a ',' file cannot be told from cells.
  given.decimal = ',';
  EXPECT_THROW(ParseHistoryCsvText(kPlainCsv, "plain.csv", given), InputError);
  // In an experiment file.
  const auto dir = ScratchDir("dialect");
  WriteText(dir / "s.csv", semicolons);
  const std::string toml = "[experiment]\ncase = \"" + kSourceDir +
                           "/data/cases/ward_rubber_payout.toml\"\n\n[[history]]\nfile = \"s.csv\"\n"
                           "quantity = \"top_tension\"\ncolumn = \"top_tension_N\"\nsigma = 0.04\n";
  WriteText(dir / "exp.toml", toml + "delimiter = \";\"\ndecimal = \",\"\n");
  EXPECT_EQ(ReadExperimentFile((dir / "exp.toml").string()).histories[0].value, reference.value);
  WriteText(dir / "bad.toml", toml + "delimiter = \",\"\ndecimal = \",\"\n");
  EXPECT_THROW(ReadExperimentFile((dir / "bad.toml").string()), InputError);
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

}  // namespace history_csv_test
}  // namespace cablefit
