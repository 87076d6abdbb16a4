// The case spec's checks in one place (src/case_checks.h, issue 11): a spec edited in code
// is judged by the rules a case file's reader applies, in the same words; the rules on what
// a file may say that code may go beyond stay the reader's; the numerics' limits hold for
// a case file, an experiment's [numerics] and a spec alike. References: the reader's
// messages (tests/case_file_errors_test.cc pins them against the file) and the rule table.
#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <string>

#include "src/cable_system.h"
#include "src/case_checks.h"
#include "src/case_file.h"
#include "src/error.h"
#include "tests/case_file_text.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace case_checks_test {

using namespace case_file_text;

// The reader's message for `text`, from "<key> = " on (without the file's place).
std::string ReaderSays(const std::string& text, const std::string& key) {
  try {
    ParseCaseText(text, "edit.toml");
  } catch (const InputError& e) {
    const std::string message = e.what();
    const size_t at = message.find(key + " = ");
    return at == std::string::npos ? message : message.substr(at);
  }
  return "no error";
}

TEST(CaseChecks, ASpecEditedInCodeIsJudgedInTheReadersWords) {
  const CaseSpec base = ParseCaseText(kBase, "base.toml");
  struct Edit {
    std::string key, file_from, file_to;
    void (*edit)(CaseSpec*);
  };
  const Edit edits[] = {
      {"cable.EA_N", "EA_N = 9.0", "EA_N = -9", [](CaseSpec* s) { s->cable.EA_N = -9; }},
      {"cable.diameter_m", "diameter_m = 0.00404", "diameter_m = 0", [](CaseSpec* s) { s->cable.diameter_m = 0; }},
      {"winch.initial_length_m", "initial_length_m = 1.52", "initial_length_m = -1.52",
       [](CaseSpec* s) { s->winch.initial_length_m = -1.52; }},
      {"numerics.duration_s", "duration_s = 5.0", "duration_s = 0", [](CaseSpec* s) { s->numerics.duration_s = 0; }},
  };
  for (const Edit& e : edits) {
    CaseSpec spec = base;
    e.edit(&spec);
    const std::optional<SpecProblem> problem = FindValueProblem(spec);
    ASSERT_TRUE(problem) << e.key;
    EXPECT_EQ(problem->keys.front(), e.key);
    EXPECT_EQ(Describe(*problem), ReaderSays(Replace(kBase, e.file_from, e.file_to), e.key)) << e.key;
    // And the model refuses it with the same words, where it came from first.
    try {
      MakeCableSystem(spec);
      ADD_FAILURE() << e.key << ": MakeCableSystem accepted it";
    } catch (const InputError& error) {
      EXPECT_EQ(std::string(error.what()), "base.toml: " + Describe(*problem));
    }
  }
}

TEST(CaseChecks, CodeMayGoBeyondWhatAFileMaySay) {
  CaseSpec spec = ParseCaseText(kBase, "base.toml");
  ASSERT_EQ(spec.winch.kind, WinchKind::kRamp);
  // A constant speed from t = 0 (the exact pay-out tests): a file needs start_s >= 0 and
  // rise_time_s > 0, a spec built in code does not.
  spec.winch.start_s = -1.0;
  spec.winch.rise_time_s = 0.0;
  spec.cable.Ct = -1e-10;  // a fit's central difference across Ct's lower bound
  EXPECT_FALSE(FindValueProblem(spec));
  // Beyond a file's range, never beyond the finite numbers.
  spec.cable.Ct = std::numeric_limits<double>::quiet_NaN();
  const std::optional<SpecProblem> problem = FindValueProblem(spec);
  ASSERT_TRUE(problem);
  EXPECT_EQ(Describe(*problem), "cable.Ct = nan: must be a finite number");
  EXPECT_NE(ReaderSays(Replace(kBase, "rise_time_s = 0.7", "rise_time_s = 0"), "winch.rise_time_s"), "no error");
  EXPECT_NE(ReaderSays(Replace(kBase, "Ct = 0.0", "Ct = -1e-10"), "cable.Ct"), "no error");
}

TEST(CaseChecks, TheNumericsLimitsNameEveryKeyInvolved) {
  CaseSpec spec = ParseCaseText(kBase, "base.toml");
  spec.numerics.step_s = 6.0;  // the run is 5 s
  std::optional<SpecProblem> problem = FindNumericsProblem(spec);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->keys, (std::vector<std::string>{"numerics.step_s", "numerics.duration_s"}));
  EXPECT_EQ(Describe(*problem), "numerics.step_s = 6: must not exceed numerics.duration_s = 5 s");

  spec = ParseCaseText(kBase, "base.toml");
  spec.numerics.elements = 40;
  spec.numerics.degree = 9;
  problem = FindNumericsProblem(spec);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->keys.front(), "numerics.elements");
  EXPECT_EQ(problem->message, "gives 361 nodes (elements x degree + 1): at most 321 are supported");
  // The reader says the same at the key its file gave.
  const std::string text = Replace(kBase, "duration_s = 5.0", "duration_s = 5.0\nelements = 40\ndegree = 9");
  EXPECT_EQ(ReaderSays(text, "numerics.elements"), "numerics.elements = 40: " + problem->message);

  spec = ParseCaseText(kBase, "base.toml");
  spec.output.sample_interval_s = 10.0;
  problem = FindNumericsProblem(spec);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->keys.front(), "output.sample_interval_s");
  EXPECT_FALSE(FindNumericsProblem(ParseCaseText(kBase, "base.toml")));
}

TEST(CaseChecks, EveryNumberHasOneRule) {
  EXPECT_EQ(CaseNumberRange("cable.diameter_m"), ValueRange::kPositive);
  EXPECT_EQ(CaseNumberRange("numerics.safety"), ValueRange::kFraction);
  EXPECT_EQ(CaseNumberRange("cable.Cn"), ValueRange::kNonNegative);
  // A number without a rule is a programming error, not a user's.
  EXPECT_THROW(CaseNumberRange("cable.not_a_key"), std::logic_error);
}

}  // namespace case_checks_test
}  // namespace cablefit
