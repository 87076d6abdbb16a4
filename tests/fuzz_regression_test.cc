// Regression tests for the reader bugs found while fuzzing (docs/reliability.md,
// "Fuzzing"): each reads a minimised input from tests/data/fuzz_regressions/ the way its
// fuzz target (fuzz/) reads it and expects the InputError the fixed reader gives, naming
// the file, line, column and key. The same inputs are seeds of the fuzz corpora
// (fuzz/corpus/*/regression_*), so the fuzzers start from them too.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "fit/experiment.h"
#include "fit/history_csv.h"
#include "src/case_file.h"
#include "src/error.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace fuzz_regression_test {

const std::string kSourceDir = CABLEFIT_SOURCE_DIR;
const std::string kRegressions = kSourceDir + "/tests/data/fuzz_regressions/";

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The message of the InputError that `read` throws; fails the test if it throws none.
template <typename Read>
std::string InputErrorOf(Read read) {
  try {
    read();
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE((text).find(part), std::string::npos) << "expected \"" << (part) << "\" in\n" << (text)

// fuzz_experiment_file reads its input as if it lay in data/experiments/.
Experiment ParseAsBundledExperiment(const std::string& name) {
  return ParseExperimentText(ReadText(kRegressions + name),
                             kSourceDir + "/data/experiments/" + name);
}

// Found by fuzz_experiment_file: [numerics] step_s overrides the case's step without the
// case reader's check that it does not exceed numerics.duration_s.
TEST(FuzzRegression, ExperimentStepLongerThanCase) {
  const std::string message =
      InputErrorOf([] { ParseAsBundledExperiment("experiment_step_longer_than_case.toml"); });
  EXPECT_CONTAINS(message,
                  "data/experiments/experiment_step_longer_than_case.toml:7:1: numerics.step_s = "
                  "5.004: must not exceed numerics.duration_s = 3 s (the case file is ");
  EXPECT_CONTAINS(message, "data/cases/meggitt_rubber_anchor_last_moordyn.toml)");
}

// Found with the target's invariants (a finite sigma): 1e308 lbf is inf N.
TEST(FuzzRegression, ExperimentSigmaOverflowsInSi) {
  const std::string message =
      InputErrorOf([] { ParseAsBundledExperiment("experiment_sigma_overflow.toml"); });
  EXPECT_CONTAINS(message,
                  "data/experiments/experiment_sigma_overflow.toml:10:1: history[0].sigma = "
                  "1e+308: is inf N once converted from lbf: out of the range of a double");
}

// Found with fuzz_history_csv's invariants (finite values): a cell of 1e308 lbf is finite
// as written but inf in newtons. The file is the fuzz input: its first byte (0x21) asks for
// time_s and top_tension_lbf in the named form, with time_units "s" and value_units "lbf".
TEST(FuzzRegression, HistoryValueOverflowsInSi) {
  const std::string input = ReadText(kRegressions + "history_lbf_overflow.csv");
  ASSERT_FALSE(input.empty());
  ASSERT_EQ(input[0], '\x21');
  HistoryCsvOptions options;
  options.time_column = "time_s";
  options.value_column = "top_tension_lbf";
  options.time_unit = ParseUnit("s");
  options.value_unit = ParseUnit("lbf");
  options.value_dimension = Dimension::kForce;
  const std::string message = InputErrorOf(
      [&] { ParseHistoryCsvText(input.substr(1), "history_lbf_overflow.csv", options); });
  EXPECT_CONTAINS(message,
                  "history_lbf_overflow.csv:3:3: top_tension_lbf = 1e308: is out of the range "
                  "of a double once converted from lbf to N");
}

// Found with fuzz_case_file's invariants (a finite, positive sphere mass): finite inputs
// whose product overflows.
TEST(FuzzRegression, CaseSphereDisplacementOverflows) {
  const std::string path = kRegressions + "case_sphere_displacement_overflow.toml";
  const std::string message = InputErrorOf([&] { ReadCaseFile(path); });
  EXPECT_CONTAINS(message, "case_sphere_displacement_overflow.toml:12:1: sphere.diameter_m = "
                           "1e+200: displaces inf kg of water (at 1000 kg/m^3): out of the "
                           "range of a double");
}

TEST(FuzzRegression, CaseSphereWeightOverflows) {
  const std::string path = kRegressions + "case_sphere_weight_overflow.toml";
  const std::string message = InputErrorOf([&] { ReadCaseFile(path); });
  EXPECT_CONTAINS(message, "case_sphere_weight_overflow.toml:13:1: sphere.mass_kg = 1e+308: "
                           "gives a mass in air of 1e+308 kg and a weight in water of inf N "
                           "(at g = 9.81 m/s^2): out of the range of a double");
}

// Found by fuzz_case_file and fuzz_experiment_file in CI (F6): toml++ 3.3 asserted that a
// table header's key starts with a key character before checking it, and aborted in the
// sanitizer tree instead of reporting the syntax error (src/toml_implementation.cc). The
// other inputs are the ones of the upstream report (marzer/tomlplusplus#301). Without the
// fix this test aborts in the sanitizer tree (no NDEBUG); the Release tree checks the
// messages.
TEST(FuzzRegression, MalformedTableHeaderIsASyntaxError) {
  const std::string path = kRegressions + "case_malformed_table_header.toml";
  const std::string message = InputErrorOf([&] { ReadCaseFile(path); });
  EXPECT_CONTAINS(message, "case_malformed_table_header.toml:4:2: TOML syntax error");
  EXPECT_CONTAINS(message, "saw '%'");
  for (const std::string header : {"[[[1]]]", "[[[a]]]", "[[[]]", "[[=", "[ %x ]"}) {
    const std::string text = "[case]\nname = \"x\"\n" + header + "\n";
    const std::string error = InputErrorOf([&] { ParseCaseText(text, "header.toml"); });
    EXPECT_CONTAINS(error, "header.toml:3:");
    EXPECT_CONTAINS(error, "TOML syntax error");
  }
}

}  // namespace fuzz_regression_test
}  // namespace cablefit
