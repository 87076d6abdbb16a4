// The case-file reader's errors (src/case_file.h, docs/case-format.md): every kind of bad
// case is an InputError whose message names the file, the line, the key and the value
// (the catalogue of BadCases, each an edit of a minimal valid case); a missing, empty or
// unreadable file; and how messages show a value (Excerpt).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "src/case_file.h"
#include "src/enum_names.h"
#include "src/error.h"
#include "src/integrator_common.h"
#include "tests/case_file_text.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace case_file_errors_test {

using namespace case_file_text;

TEST(BaseCase, IsValid) {
  const CaseSpec spec = ParseCaseText(kBase, "base.toml");
  EXPECT_EQ(spec.name, "base");
  EXPECT_EQ(spec.numerics.nodes, 10);  // defaults from case_spec.h
  EXPECT_DOUBLE_EQ(spec.numerics.safety, 0.8);
  EXPECT_DOUBLE_EQ(spec.output.sample_interval_s, 0.01);
  EXPECT_EQ(spec.top.kind, TopMotionKind::kFixed);
  EXPECT_EQ(spec.initial.kind, InitialKind::kStatic);
  EXPECT_EQ(spec.winch.shape, RampShape::kCosine);
  EXPECT_FALSE(IsGiven(spec.model.smooth_strain_scale));  // chosen by the model
  EXPECT_FALSE(IsGiven(spec.numerics.step_s));
}

struct BadCase {
  std::string name;     // also the file name in messages: <name>.toml
  std::string text;
  std::string marker;   // text on the line the message must point at
  std::vector<std::string> needles;  // the key, the value and what is wrong
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.name; }

std::vector<BadCase> BadCases() {
  const std::string base = kBase;
  auto winch_table = [&](const std::string& times, const std::string& speeds) {
    return Replace(base, "kind = \"ramp\"\nspeed_m_s = 0.61\nrise_time_s = 0.7\n",
                   "kind = \"table\"\ntable_time_s = " + times + "\ntable_speed_m_s = " + speeds +
                       "\n");
  };
  return {
      {"negative_ea", Replace(base, "EA_N = 9.0", "EA_N = -9"), "EA_N",
       {"cable.EA_N = -9", "must be a positive number of newtons"}},
      {"string_for_number", Replace(base, "diameter_m = 0.00404", "diameter_m = \"4 mm\""),
       "diameter_m = \"4 mm\"", {"cable.diameter_m = \"4 mm\"", "must be a number, not a string"}},
      {"nan", Replace(base, "Cn = 1.35", "Cn = nan"), "Cn = nan",
       {"cable.Cn = nan", "finite"}},
      {"infinity", Replace(base, "CD = 0.5", "CD = inf"), "CD = inf",
       {"sphere.CD = inf", "finite"}},
      {"zero_sphere_diameter", Replace(base, "diameter_m = 0.0508", "diameter_m = 0"),
       "diameter_m = 0\n", {"sphere.diameter_m = 0", "positive number of metres"}},
      {"negative_drag", Replace(base, "Ct = 0.0", "Ct = -0.01"), "Ct = -0.01",
       {"cable.Ct = -0.01", "must not be negative"}},
      {"negative_added_mass", Replace(base, "CLm = 0.5", "CLm = -0.5"), "CLm",
       {"sphere.CLm = -0.5", "must not be negative"}},
      {"too_few_nodes", AddLine(base, "numerics", "nodes = 2"), "nodes",
       {"numerics.nodes = 2", "integer in [3, 64]"}},
      {"too_many_nodes", AddLine(base, "numerics", "nodes = 65"), "nodes",
       {"numerics.nodes = 65", "integer in [3, 64]"}},
      {"fractional_nodes", AddLine(base, "numerics", "nodes = 10.5"), "nodes",
       {"numerics.nodes = 10.5", "must be an integer"}},
      {"unknown_enum", Replace(base, "kind = \"ramp\"", "kind = \"rmap\""), "kind",
       {"winch.kind = \"rmap\"", "allowed: \"fixed\", \"ramp\", \"table\""}},
      {"enum_not_string", AddLine(base, "model", "law = 1"), "law",
       {"model.law = 1", "must be a string", "\"P\", \"L\""}},
      {"unknown_key", AddLine(base, "cable", "EA = 9"), "EA = 9",
       {"unknown key 'EA' in [cable]", "did you mean 'EA_N'?"}},
      {"unknown_table", AddLine(base, "cabel", "EA_N = 9"), "[cabel]",
       {"unknown table [cabel]", "did you mean 'cable'?"}},
      {"missing_required_key", Replace(base, "EA_N = 9.0\n", ""), "[cable]",
       {"missing required key cable.EA_N"}},
      {"missing_required_table", Replace(base, "[numerics]\nduration_s = 5.0\n", ""), "[case]",
       {"missing required table [numerics]"}},
      {"missing_key_for_ramp", Replace(base, "rise_time_s = 0.7\n", ""), "[winch]",
       {"missing required key winch.rise_time_s", "winch.kind = \"ramp\""}},
      {"missing_key_for_pinned",
       AddLine(base, "initial", "kind = \"pinned_static\""), "[initial]",
       {"missing required key initial.sphere_position_m", "initial.kind = \"pinned_static\""}},
      {"key_unused_by_kind", AddLine(base, "top", "period_s = 2.0"), "period_s",
       {"top.period_s = 2", "not used when top.kind = \"fixed\""}},
      {"zero_rise_time", Replace(base, "rise_time_s = 0.7", "rise_time_s = 0"), "rise_time_s",
       {"winch.rise_time_s = 0", "positive number of seconds"}},
      {"table_not_increasing", winch_table("[0.0, 0.5, 0.3]", "[0.0, 0.3, 0.6]"), "table_time_s",
       {"winch.table_time_s[2] = 0.3", "strictly increasing"}},
      {"table_lengths_differ", winch_table("[0.0, 0.5, 1.0]", "[0.0, 0.6]"), "table_speed_m_s",
       {"winch.table_speed_m_s = [0, 0.6]", "has 2 values but winch.table_time_s has 3"}},
      {"table_one_point", winch_table("[0.0]", "[0.0]"), "table_time_s",
       {"winch.table_time_s = [0]", "at least 2 points"}},
      {"table_late_start_moving", winch_table("[0.5, 1.0]", "[0.3, 0.6]"), "table_speed_m_s",
       {"winch.table_speed_m_s[0] = 0.3", "first speed must be 0"}},
      {"array_wrong_length", AddLine(base, "water", "current_m_s = [0.1, 0.0, 0.0]"),
       "current_m_s", {"water.current_m_s = [0.1, 0, 0]", "2 numbers"}},
      {"array_element_type", AddLine(base, "water", "current_m_s = [0.1, \"x\"]"),
       "current_m_s", {"water.current_m_s[1] = \"x\"", "must be a number"}},
      {"safety_out_of_range", AddLine(base, "numerics", "safety = 1.5"), "safety",
       {"numerics.safety = 1.5", "(0, 1]"}},
      {"rtol_out_of_range", AddLine(base, "numerics", "rtol = 0"), "rtol",
       {"numerics.rtol = 0", "(0, 1)"}},
      {"atol_negative", AddLine(base, "numerics", "atol = -1e-9"), "atol",
       {"numerics.atol = -1e-09", "positive"}},
      {"sample_interval_too_long", AddLine(base, "output", "sample_interval_s = 10"),
       "sample_interval_s", {"output.sample_interval_s = 10", "must not exceed numerics.duration_s"}},
      {"non_positive_sample_interval", AddLine(base, "output", "sample_interval_s = -0.01"),
       "sample_interval_s", {"output.sample_interval_s = -0.01", "positive number of seconds"}},
      {"mass_and_weight", AddLine(base, "sphere", "mass_kg = 0.5"), "weight_in_water_N",
       {"sphere.weight_in_water_N = 4.369374", "not both"}},
      {"impossible_buoy", Replace(base, "weight_in_water_N = 4.369374", "weight_in_water_N = -1"),
       "weight_in_water_N", {"sphere.weight_in_water_N = -1", "mass in air"}},
      {"non_positive_density", AddLine(base, "water", "density_kg_m3 = 0"), "density_kg_m3",
       {"water.density_kg_m3 = 0", "positive number of kilograms per cubic metre"}},
      {"non_positive_gravity", AddLine(base, "water", "gravity_m_s2 = -9.81"), "gravity_m_s2",
       {"water.gravity_m_s2 = -9.81", "positive"}},
      {"non_positive_length", Replace(base, "initial_length_m = 1.52", "initial_length_m = 0"),
       "initial_length_m", {"winch.initial_length_m = 0", "positive number of metres"}},
      {"non_positive_duration", Replace(base, "duration_s = 5.0", "duration_s = -5"),
       "duration_s", {"numerics.duration_s = -5", "positive number of seconds"}},
      {"non_positive_mass_per_length",
       Replace(base, "mass_per_length_kg_m = 0.0137", "mass_per_length_kg_m = 0"),
       "mass_per_length_kg_m", {"cable.mass_per_length_kg_m = 0", "kilograms per metre"}},
      {"bool_expected", AddLine(base, "model", "rotation_term = \"yes\""), "rotation_term",
       {"model.rotation_term = \"yes\"", "true or false"}},
      {"harmonic_phase", AddLine(base, "top",
                                 "kind = \"harmonic\"\namplitude_m = [0, 0.1]\nperiod_s = 2\n"
                                 "phase_deg = 90"),
       "phase_deg", {"top.phase_deg = 90", "0 or 180"}},
      {"section_not_table", Replace(base, "[case]\nname = \"base\"\n", "case = 3\n"), "case = 3",
       {"case = 3", "must be a table [case]"}},
      {"syntax_error", Replace(base, "EA_N = 9.0", "EA_N = = 9"), "EA_N",
       {"TOML syntax error"}},
      {"duplicate_key", AddLine(base, "cable", "Cn = 1.2"), "Cn = 1.35",
       {"TOML syntax error", "Cn"}},
      // The s = 0 end and the mesh (issue 11).
      {"sphere_and_anchor", base + "\n[anchor]\nposition_m = [0, -1]\n", "[anchor]",
       {"[anchor] and [sphere] both given"}},
      {"anchor_without_position", Replace(base, kSphereTable, "[anchor]\n"), "[anchor]",
       {"missing required key anchor.position_m"}},
      {"anchor_pinned_static",
       AddLine(Replace(base, kSphereTable, "[anchor]\nposition_m = [0.5, -1.4]\n"), "initial",
               "kind = \"pinned_static\""),
       "kind = \"pinned_static\"", {"initial.kind", "needs a sphere"}},
      {"anchor_with_sphere_position",
       AddLine(Replace(base, kSphereTable, "[anchor]\nposition_m = [0.5, -1.4]\n"), "initial",
               "kind = \"straight\"\nsphere_position_m = [0.5, -1.4]"),
       "sphere_position_m", {"initial.sphere_position_m", "with an [anchor]"}},
      {"nodes_and_degree", AddLine(base, "numerics", "nodes = 10\ndegree = 4"), "nodes = 10",
       {"numerics.nodes = 10", "not both"}},
      {"elements_zero", AddLine(base, "numerics", "elements = 0"), "elements = 0",
       {"numerics.elements = 0"}},
      {"degree_one", AddLine(base, "numerics", "degree = 1"), "degree = 1", {"numerics.degree = 1"}},
      {"mesh_too_large", AddLine(base, "numerics", "elements = 40\ndegree = 9"), "elements = 40",
       {"numerics.elements = 40", "361 nodes", "at most 321"}},
      // The mooring line's keys (mooring.md §3-6).
      {"seabed_without_floor", AddLine(base, "seabed", "friction = 0.3"), "[seabed]",
       {"missing required key seabed.y_m"}},
      {"seabed_negative_stiffness", AddLine(base, "seabed", "y_m = -2.0\nstiffness_Pa_per_m = -3e9"),
       "stiffness_Pa_per_m", {"seabed.stiffness_Pa_per_m = -3e+09", "positive number of pascals per metre"}},
      {"seabed_negative_friction", AddLine(base, "seabed", "y_m = -2.0\nfriction = -0.3"), "friction = -0.3",
       {"seabed.friction = -0.3"}},
      {"displaced_area_and_weight",
       AddLine(base, "cable", "displaced_area_m2 = 1e-5\nweight_in_water_N_m = 0.699"), "weight_in_water_N_m",
       {"cable.weight_in_water_N_m", "not both"}},
      {"weight_in_water_above_weight_in_air", AddLine(base, "cable", "weight_in_water_N_m = 0.2"),
       "weight_in_water_N_m", {"cable.weight_in_water_N_m = 0.2", "displace no water"}},
      {"thinning_unknown", AddLine(base, "cable", "thinning = \"steel\""), "thinning",
       {"cable.thinning = \"steel\"", "poisson"}},
      {"circle_without_ramp",
       AddLine(base, "top", "kind = \"harmonic\"\namplitude_m = [0.2, 0.2]\nperiod_s = 3.5\nphase_deg = [90, 180]"),
       "phase_deg", {"top.phase_deg", "must be 0 or 180", "ramp_s"}},
  };
}

class BadCaseTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCaseTest, ThrowsInputErrorNamingFileLineKeyAndValue) {
  const BadCase& c = GetParam();
  const std::string file = "tests/bad/" + c.name + ".toml";
  const std::string where = file + ":" + std::to_string(LineOf(c.text, c.marker)) + ":";
  try {
    ParseCaseText(c.text, file);
    FAIL() << "no error for " << c.name << " in\n" << c.text;
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind(where, 0), 0u) << message << "\n(expected to start with " << where
                                           << ")";
    for (const std::string& needle : c.needles) {
      EXPECT_NE(message.find(needle), std::string::npos)
          << "'" << needle << "' not in: " << message;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(CaseFile, BadCaseTest, ::testing::ValuesIn(BadCases()),
                         [](const ::testing::TestParamInfo<BadCase>& info) {
                           return info.param.name;
                         });

// ---------------------------------------------------------------------------------------
// The file itself.

void ExpectFileError(const std::string& path, const std::string& what) {
  try {
    ReadCaseFile(path);
    FAIL() << "no error for " << path;
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind(path, 0), 0u) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST(CaseFileErrors, MissingFile) {
  ExpectFileError(ScratchDir("missing").string() + "/nope.toml", "no such file");
}

TEST(CaseFileErrors, DirectoryGivenAsFile) {
  ExpectFileError(ScratchDir("directory").string(), "is a directory");
}

TEST(CaseFileErrors, EmptyFile) {
  const auto dir = ScratchDir("empty");
  WriteText(dir / "empty.toml", "");
  ExpectFileError((dir / "empty.toml").string(), ":1:1: empty case file");
}

TEST(CaseFileErrors, OnlyComments) {
  const auto dir = ScratchDir("comments");
  WriteText(dir / "comments.toml", "# nothing here\n\n# at all\n");
  ExpectFileError((dir / "comments.toml").string(), ":1:1: case file has no keys");
}

TEST(CaseFileErrors, SyntaxErrorFromFileNamesPath) {
  const auto dir = ScratchDir("syntax");
  WriteText(dir / "bad.toml", std::string(kBase) + "[winch\n");
  const std::string path = (dir / "bad.toml").string();
  std::string line_marker = ":";  // built piecewise: GCC 12's -Wrestrict misfires on "x" + string
  line_marker += std::to_string(LineOf(std::string(kBase) + "[winch\n", "[winch\n"));
  line_marker += ":";
  ExpectFileError(path, line_marker);
}

// Values from an input as messages show them (src/error.h): short ones as written, control
// characters escaped, long ones cut at 60 bytes with their length, never inside a UTF-8
// character. Reference: the rules in Excerpt's comment, by hand.
TEST(Excerpt, ShortensEscapesAndCutsAtACharacterBoundary) {
  EXPECT_EQ(Excerpt("EA_N"), "EA_N");
  EXPECT_EQ(Excerpt("a\nb\tc\r\x01"), "a\\nb\\tc\\r\\x01");
  EXPECT_EQ(Excerpt(std::string(100, 'x')), std::string(60, 'x') + "... (100 bytes)");
  EXPECT_EQ(Excerpt(std::string(60, 'x')), std::string(60, 'x'));
  // U+00E9 is two bytes; the 60-byte cut would fall between them, so it falls before.
  const std::string accented = std::string(59, 'x') + "\xC3\xA9" + std::string(10, 'y');
  EXPECT_EQ(Excerpt(accented), std::string(59, 'x') + "... (71 bytes)");
}

}  // namespace case_file_errors_test
}  // namespace cablefit
