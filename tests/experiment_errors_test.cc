// Tests of the readers' errors (fit/experiment.h, fit/history_csv.h,
// docs/experiment-format.md): every kind of bad experiment file or CSV is an InputError
// naming the file, the line, the key or column and the offending value; a free time
// shift's range sets how far the data may reach beyond the simulated interval; a missing
// file, a directory, an empty file and a TOML syntax error.
#include "fit/experiment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "fit/history_csv.h"
#include "src/error.h"
#include "src/model_sampler.h"
#include "tests/experiment_test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace experiment_errors_test {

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
      {"ValueWindowLeavesNoSamples",
       {},
       "value_window = [5.0, 6.0]\n",
       csv,
       {exp + ":11:1: history[0].value_window = [5, 6]: leaves no samples: no value of " + h +
        " lies in [5, 6] N"}},
      {"ValueWindowReversed",
       {},
       "value_window = [6.0, 5.0]\n",
       csv,
       {exp + ":11:1: history[0].value_window = [6, 5]: the lower bound must be below the upper"}},
      {"DerivativesUnknown",
       {},
       "\n[numerics]\nderivatives = \"central\"\n",
       csv,
       {exp + ":13:1: numerics.derivatives = \"central\"", "central_differences"}},
      {"DifferenceStepWithoutDifferences",
       {},
       "\n[numerics]\ndifference_step = 0.01\n",
       csv,
       {exp + ":13:1: numerics.difference_step = 0.01: is the step of central differences: it needs "
              "derivatives = \"central_differences\""}},
      // The case file's mesh limit (src/case_checks.h), at the experiment's own key; the
      // case file (one element of 10 nodes) gives the degree.
      {"MeshTooLarge",
       {},
       "\n[numerics]\nelements = 40\n",
       csv,
       {exp + ":13:1: numerics.elements = 40: gives 361 nodes (elements x degree + 1): at most 321 are "
              "supported (the case file is "}},
      {"DifferenceStepTooLarge",
       {},
       "\n[numerics]\nderivatives = \"central_differences\"\ndifference_step = 0.5\n",
       csv,
       {exp + ":14:1: numerics.difference_step = 0.5: is relative to each coefficient: at most 0.1"}},
      {"FitFreeUnknown",
       {},
       "\n[fit]\nfree = [\"Cn\", \"mu\"]\n",
       csv,
       {exp + ":13:15: fit.free[1] = \"mu\": is not a coefficient (one of EA, Cn, Ct, Cm, CD, CLm, friction)"}},
      {"FitFreeTwice",
       {},
       "\n[fit]\nfree = [\"Cn\", \"Cn\"]\n",
       csv,
       {exp + ":13:15: fit.free[1] = \"Cn\": names Cn twice"}},
      {"FitFreeEmpty",
       {},
       "\n[fit]\nfree = []\n",
       csv,
       {exp + ":13:1: fit.free = []: must be a list of coefficient names"}},
      {"FitPredictMissing",
       {},
       "\n[fit]\npredict = [\"nope.toml\"]\n",
       csv,
       {exp + ":13:12: fit.predict[0] = \"nope.toml\": no such experiment file {dir}/nope.toml"}},
      {"FitPredictItself",
       {},
       "\n[fit]\npredict = [\"exp.toml\"]\n",
       csv,
       {exp + ":13:12: fit.predict[0] = \"exp.toml\": is this experiment itself"}},
      {"FitPredictADirectory",
       {},
       "\n[fit]\npredict = [\".\"]\n",
       csv,
       {exp + ":13:12: fit.predict[0] = \".\": {dir}", "is a directory, not an experiment file"}},
      {"FitPredictNotAList",
       {},
       "\n[fit]\npredict = \"other.toml\"\n",
       csv,
       {exp + ":13:1: fit.predict = \"other.toml\": must be a list of experiment files"}},
      {"FitJointTwice",
       {},
       "\n[fit]\njoint = [\"a\", \"a\"]\n",
       csv,
       {exp + ":13:15: fit.joint[1] = \"a\": names a twice"}},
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
      // --- a periodic steady state ([experiment] steady_state_period_s, _from_s) --------
      {"SteadyStatePeriodWithoutItsStart",
       {{"name = \"t\"", "name = \"t\"\nsteady_state_period_s = 2.0"}},
       "",
       csv,
       {exp + ":1:1: missing required key experiment.steady_state_from_s with steady_state_period_s"}},
      {"SteadyStateStartWithoutItsPeriod",
       {{"name = \"t\"", "name = \"t\"\nsteady_state_from_s = 1.0"}},
       "",
       csv,
       {exp + ":3:1: experiment.steady_state_from_s = 1: needs steady_state_period_s"}},
      {"SteadyStatePeriodNotTheTopsPeriod",
       {{"/data/cases/ward_rubber_payout.toml", "/data/cases/lindahl_T3.5s.toml"},
        {"name = \"t\"", "name = \"t\"\nsteady_state_period_s = 3.0\nsteady_state_from_s = 10.5"}},
       "",
       csv,
       {exp + ":3:1: experiment.steady_state_period_s = 3: must be a whole number of the top's periods "
              "(top.period_s = 3.5 s in " + kSourceDir + "/data/cases/lindahl_T3.5s.toml)"}},
      {"SteadyStateDuringTheRamp",
       {{"/data/cases/ward_rubber_payout.toml", "/data/cases/lindahl_T3.5s.toml"},
        {"name = \"t\"", "name = \"t\"\nsteady_state_period_s = 7.0\nsteady_state_from_s = 2.0"}},
       "",
       csv,
       {exp + ":4:1: experiment.steady_state_from_s = 2: must not be before the top's motion is at its full "
              "amplitude, at t = 3.5 s"}},
      {"SteadyStateWithoutAPeriodicDrive",
       {{"name = \"t\"", "name = \"t\"\nsteady_state_period_s = 2.0\nsteady_state_from_s = 4.0"}},
       "",
       csv,
       {exp + ":3:1: experiment.steady_state_period_s = 2: declares a periodic steady state, which needs a periodic "
              "drive, top.kind = \"harmonic\"; the top of " + kSourceDir + "/data/cases/ward_rubber_payout.toml is "
              "not harmonic"}},
      {"SteadyStateWithinTheFirstPeriod",
       {{"/data/cases/ward_rubber_payout.toml", "/data/cases/lindahl_T3.5s.toml"},
        {"name = \"t\"", "name = \"t\"\nsteady_state_period_s = 7.0\nsteady_state_from_s = 3.5"}},
       "",
       csv,
       {exp + ":4:1: experiment.steady_state_from_s = 3.5: must be at least one period (7 s) after t = 0"}},
      {"SteadyStateNegativeStart",
       {{"name = \"t\"", "name = \"t\"\nsteady_state_period_s = 2.0\nsteady_state_from_s = -1.0"}},
       "",
       csv,
       {exp + ":4:1: experiment.steady_state_from_s = -1: must not be negative"}},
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

// A free shift's range sets how far the data may reach past the duration: by upper -
// start (the mirrored range is refused: DataPastDurationBeyondShiftRange above). Data
// before t = 0 meet the state at rest, with any range.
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
  const Experiment narrow = ReadExperimentFile((dir / "late.toml").string());  // range [-0.2, 0.5]
  EXPECT_EQ(narrow.histories[0].warnings.size(), 1u);
}

// A record of a periodic steady state folds every datum into the model's one period
// [from, from + T) (fit/experiment.h ModelTime), so data far past the case's 5 s duration
// are accepted, and nothing is said about data before t = 0. Reference: the fold by hand,
// e.g. t = 2, shift -12.25 with [10.5, 14): 14.25 - 3.5 = 10.75.
TEST(Experiment, SteadyStateFoldsTheDataIntoOnePeriod) {
  const auto dir = ScratchDir("steady_state");
  std::string text = Replace(BaseExperiment(), "/data/cases/ward_rubber_payout.toml", "/data/cases/lindahl_T3.5s.toml");
  text = Replace(text, "name = \"t\"", "name = \"t\"\nsteady_state_period_s = 7.0\nsteady_state_from_s = 10.5");
  WriteText(dir / "exp.toml", text + "time_shift_s = 0.5\n");
  WriteText(dir / "h.csv", "time_s,top_tension_N\n0.1,24.4\n50.3,24.3\n");  // past 28 s, and before 0 by the shift
  const Experiment e = ReadExperimentFile((dir / "exp.toml").string());
  EXPECT_EQ(e.steady_state.period_s, 7.0);
  EXPECT_EQ(e.steady_state.from_s, 10.5);
  EXPECT_EQ(e.spec.numerics.duration_s, 17.5) << "the fit's model runs to the period's end";
  EXPECT_TRUE(e.histories[0].warnings.empty());
  const SteadyState lindahl{3.5, 10.5};
  EXPECT_EQ(ModelTime(SteadyState{}, 2.0, -12.25), 14.25) << "no steady state: t - shift";
  EXPECT_DOUBLE_EQ(ModelTime(lindahl, 2.0, -12.25), 10.75);
  EXPECT_DOUBLE_EQ(ModelTime(lindahl, 0.0, -12.25), 12.25);
  EXPECT_DOUBLE_EQ(ModelTime(lindahl, 3.0, 0.0), 13.5) << "before the period: folded forwards";
  EXPECT_EQ(ModelTime(lindahl, 14.0, 0.0), 10.5) << "the period's end is its start";
  for (double t = -20.0; t < 40.0; t += 0.37) {
    const double m = ModelTime(lindahl, t, -1.3);
    EXPECT_GE(m, 10.5) << t;
    EXPECT_LT(m, 14.0) << t;
    EXPECT_NEAR(std::remainder(m - (t + 1.3), 3.5), 0.0, 1e-12) << t;
  }
}

// Data that a fixed shift (or none) puts before t = 0 are compared with the initial state
// at rest (issue 13: "a fixed shift may also move data into the rest before t = 0"); the
// reader says how many, from which CSV line. The sampler's model there is that state: the
// value at t < 0 equals the value at t = 0, bit for bit.
TEST(Experiment, DataBeforeZeroMeetTheStateAtRestWithAWarning) {
  const auto dir = ScratchDir("before_zero");
  WriteText(dir / "shifted.toml", BaseExperiment() + "time_shift_s = 0.5\n");
  WriteText(dir / "h.csv", "time_s,top_tension_N\n0.1,4.38\n0.3,4.38\n0.7,4.37\n");
  const Experiment e = ReadExperimentFile((dir / "shifted.toml").string());
  const MeasuredHistory& h = e.histories[0];
  ASSERT_EQ(h.time_s.size(), 3u);
  ASSERT_EQ(h.warnings.size(), 1u);
  EXPECT_NE(h.warnings[0].find("2 sample(s) from 0.1 s (" + (dir / "h.csv").string() + ":2) minus time_shift_s = 0.5 s"),
            std::string::npos)
      << h.warnings[0];
  EXPECT_NE(h.warnings[0].find("initial state at rest"), std::string::npos) << h.warnings[0];
  const Coefficients<double> c = {e.spec.cable.EA_N, e.spec.cable.Cn, e.spec.cable.Ct,
                                  e.spec.cable.Cm,   e.spec.sphere.CD, e.spec.sphere.CLm};
  const std::vector<double> v =
      SampleModel(e.spec, c, {{Quantity::kTopTension, -0.4}, {Quantity::kTopTension, 0.0}}).value;
  EXPECT_EQ(v[0], v[1]);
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

}  // namespace experiment_errors_test
}  // namespace cablefit
