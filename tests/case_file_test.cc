// Tests of the case-file reader (src/case_file.h, docs/case-format.md): the four case
// files of the paper's experiments give the numbers of the paper and model.md §6, the
// complete example of docs/case-format.md parses, CSV tables are read, and every kind of
// bad input is an InputError whose message names the file, the line, the key and the value.
#include "src/case_file.h"

#include <gtest/gtest.h>

#include <numbers>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "src/enum_names.h"
#include "src/error.h"
#include "src/integrator_common.h"
#include "tests/case_file_text.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace case_file_test {

using namespace case_file_text;

// ---------------------------------------------------------------------------------------
// The paper's four experiments.

CaseSpec ReadDataCase(const std::string& name) {
  return ReadCaseFile(kSourceDir + "/data/cases/" + name + ".toml");
}

void ExpectPaperCommon(const CaseSpec& spec) {
  EXPECT_DOUBLE_EQ(spec.cable.Cn, 1.35);
  EXPECT_DOUBLE_EQ(spec.cable.Cm, 1.0);
  EXPECT_EQ(spec.cable.ct_convention_in_file, CtConvention::kSurfaceArea);
  EXPECT_FALSE(IsGiven(spec.cable.saturated_fibre_density_kg_m3));
  EXPECT_DOUBLE_EQ(spec.sphere.diameter_m, 0.0508);
  EXPECT_DOUBLE_EQ(spec.sphere.CD, 0.5);
  EXPECT_DOUBLE_EQ(spec.sphere.CLm, 0.5);
  EXPECT_DOUBLE_EQ(spec.water.density_kg_m3, 1000.0);
  EXPECT_DOUBLE_EQ(spec.water.gravity_m_s2, 9.81);
  EXPECT_EQ(spec.water.current_m_s, (Vec2{0.0, 0.0}));
  EXPECT_EQ(spec.model.law, ConstitutiveLaw::kPaper);
  EXPECT_EQ(spec.numerics.integrator, IntegratorKind::kRk4);
  EXPECT_DOUBLE_EQ(spec.output.sample_interval_s, 0.01);
  EXPECT_EQ(spec.top.kind, TopMotionKind::kFixed);
  EXPECT_EQ(spec.winch.length_reference, LengthReference::kUnstretched);
  EXPECT_EQ(spec.source_text, ReadText(spec.source_path));
}

void ExpectRubber(const CableSpec& cable) {
  EXPECT_DOUBLE_EQ(cable.diameter_m, 0.00404);
  EXPECT_DOUBLE_EQ(cable.mass_per_length_kg_m, 0.0137);
  EXPECT_DOUBLE_EQ(cable.EA_N, 9.0);
  EXPECT_DOUBLE_EQ(cable.Ct, 0.0);
}

void ExpectNylon(const CableSpec& cable) {
  EXPECT_DOUBLE_EQ(cable.diameter_m, 0.0015);
  EXPECT_DOUBLE_EQ(cable.mass_per_length_kg_m, 0.00118);
  EXPECT_DOUBLE_EQ(cable.EA_N, 1000.0);
  EXPECT_DOUBLE_EQ(cable.Ct, 0.01);
}

TEST(PaperCases, WardRubberPayout) {
  const CaseSpec spec = ReadDataCase("ward_rubber_payout");
  ExpectPaperCommon(spec);
  ExpectRubber(spec.cable);
  EXPECT_EQ(spec.name, "ward_rubber_payout");
  EXPECT_EQ(spec.source_path, kSourceDir + "/data/cases/ward_rubber_payout.toml");
  // model.md §6: 445.4 g in water => M = 0.5140420 kg.
  EXPECT_NEAR(spec.sphere.weight_in_water_N, 4.369374, 1e-12);
  EXPECT_NEAR(spec.sphere.mass_kg, 0.5140420, 5e-8);
  EXPECT_DOUBLE_EQ(spec.winch.initial_length_m, 1.52);
  EXPECT_EQ(spec.winch.kind, WinchKind::kRamp);
  EXPECT_EQ(spec.winch.speed_reference, LengthReference::kUnstretched);
  EXPECT_DOUBLE_EQ(spec.winch.speed_m_s, 0.61);
  EXPECT_DOUBLE_EQ(spec.winch.start_s, 0.0);
  EXPECT_DOUBLE_EQ(spec.winch.rise_time_s, 0.7);
  EXPECT_EQ(spec.winch.shape, RampShape::kCosine);
  EXPECT_EQ(spec.top.position_m, (Vec2{0.0, 0.0}));
  EXPECT_EQ(spec.initial.kind, InitialKind::kStatic);
  EXPECT_EQ(spec.model.compression, Compression::kSmooth);
  EXPECT_DOUBLE_EQ(spec.model.axial_damping_Ns, 0.0);
  EXPECT_EQ(spec.numerics.nodes, 10);
  EXPECT_DOUBLE_EQ(spec.numerics.duration_s, 5.0);
  EXPECT_FALSE(IsGiven(spec.numerics.step_s));
}

TEST(PaperCases, WardNylonReelIn) {
  const CaseSpec spec = ReadDataCase("ward_nylon_reelin");
  ExpectPaperCommon(spec);
  ExpectNylon(spec.cable);
  EXPECT_NEAR(spec.sphere.mass_kg, 0.5140420, 5e-8);
  EXPECT_DOUBLE_EQ(spec.winch.initial_length_m, 16.7);
  EXPECT_EQ(spec.winch.kind, WinchKind::kRamp);
  EXPECT_DOUBLE_EQ(spec.winch.speed_m_s, -0.61);
  EXPECT_DOUBLE_EQ(spec.winch.rise_time_s, 0.7);
  EXPECT_EQ(spec.initial.kind, InitialKind::kStatic);
  EXPECT_EQ(spec.numerics.nodes, 10);
  EXPECT_DOUBLE_EQ(spec.numerics.duration_s, 5.0);
}

TEST(PaperCases, MeggittRubberAnchorLast) {
  const CaseSpec spec = ReadDataCase("meggitt_rubber_anchor_last");
  ExpectPaperCommon(spec);
  ExpectRubber(spec.cable);
  // 0.48 N in water => M = 0.48/9.81 + rho Vs = 0.117572 kg (data/README.md, model.md §6g).
  EXPECT_DOUBLE_EQ(spec.sphere.weight_in_water_N, 0.48);
  EXPECT_NEAR(spec.sphere.mass_kg, 0.117572, 5e-7);
  EXPECT_DOUBLE_EQ(spec.winch.initial_length_m, 1.8);
  EXPECT_EQ(spec.winch.kind, WinchKind::kFixed);
  EXPECT_EQ(spec.top.position_m, (Vec2{0.0, 0.0}));
  EXPECT_EQ(spec.initial.kind, InitialKind::kPinnedStatic);
  EXPECT_EQ(spec.initial.sphere_position_m, (Vec2{1.5, 0.0}));
  EXPECT_EQ(spec.model.compression, Compression::kSmooth);
  EXPECT_DOUBLE_EQ(spec.model.axial_damping_Ns, 0.05);
  EXPECT_EQ(spec.numerics.nodes, 25);
  EXPECT_DOUBLE_EQ(spec.numerics.duration_s, 3.0);
}

TEST(PaperCases, MeggittNylonBuoyRelaxation) {
  const CaseSpec spec = ReadDataCase("meggitt_nylon_buoy_relaxation");
  ExpectPaperCommon(spec);
  ExpectNylon(spec.cable);
  // Net buoyancy 0.54 N => M = 0.0135961 kg (data/README.md).
  EXPECT_DOUBLE_EQ(spec.sphere.weight_in_water_N, -0.54);
  EXPECT_NEAR(spec.sphere.mass_kg, 0.0135961, 5e-8);
  EXPECT_DOUBLE_EQ(spec.winch.initial_length_m, 1.8);
  EXPECT_EQ(spec.winch.kind, WinchKind::kFixed);
  EXPECT_EQ(spec.top.position_m, (Vec2{0.0, -3.0}));
  EXPECT_EQ(spec.initial.kind, InitialKind::kHeldStatic);
  EXPECT_DOUBLE_EQ(spec.initial.sphere_x_m, 0.6);
  EXPECT_EQ(spec.model.compression, Compression::kZero);
  EXPECT_EQ(spec.numerics.nodes, 16);
  EXPECT_DOUBLE_EQ(spec.numerics.duration_s, 8.0);
}

// ---------------------------------------------------------------------------------------
// The complete example of docs/case-format.md.

std::string DocExample() {
  const std::string doc = ReadText(kSourceDir + "/docs/case-format.md");
  const std::size_t section = doc.find("## Complete annotated example");
  const std::string fence = "```toml\n";
  const std::size_t begin = doc.find(fence, section);
  const std::size_t end = doc.find("\n```", begin + fence.size());
  if (section == std::string::npos || begin == std::string::npos || end == std::string::npos) {
    return "";
  }
  return doc.substr(begin + fence.size(), end + 1 - begin - fence.size());
}

TEST(DocExample, ParsesWithEveryKey) {
  const std::string text = DocExample();
  ASSERT_FALSE(text.empty()) << "no ```toml block under '## Complete annotated example'";
  const CaseSpec spec = ParseCaseText(text, "docs/case-format.md");
  EXPECT_EQ(spec.name, "example_rubber_payout");
  EXPECT_EQ(spec.source_text, text);
  EXPECT_DOUBLE_EQ(spec.cable.EA_N, 9.0);
  EXPECT_NEAR(spec.sphere.mass_kg, 0.5140420, 5e-8);
  EXPECT_EQ(spec.top.kind, TopMotionKind::kHarmonic);
  EXPECT_EQ(spec.top.amplitude_m, (Vec2{0.0, 0.02}));
  EXPECT_DOUBLE_EQ(spec.top.period_s, 2.0);
  EXPECT_DOUBLE_EQ(spec.top.phase_rad[0], 0.0);
  EXPECT_DOUBLE_EQ(spec.top.phase_rad[1], 0.0);
  EXPECT_DOUBLE_EQ(spec.top.start_s, 1.0);
  EXPECT_DOUBLE_EQ(spec.model.smooth_strain_scale, 1e-4);
  EXPECT_TRUE(spec.model.rotation_term);
  EXPECT_EQ(spec.model.sphere_node, SphereNode::kWeak);
  EXPECT_DOUBLE_EQ(spec.numerics.step_s, 0.002);
  EXPECT_DOUBLE_EQ(spec.numerics.rtol, 1e-6);
  EXPECT_DOUBLE_EQ(spec.numerics.atol, 1e-9);
}

// ---------------------------------------------------------------------------------------
// Conversions and options.

TEST(CaseFile, AnchoredEndAndSpectralMesh) {
  const std::string text = AddLine(Replace(kBase, kSphereTable, "[anchor]\nposition_m = [0.5, -1.4]\n"),
                                   "numerics", "elements = 4\ndegree = 6");
  const CaseSpec spec = ParseCaseText(text, "anchored.toml");
  EXPECT_EQ(spec.end0, EndKind::kAnchor);
  EXPECT_EQ(spec.anchor.position_m, (Vec2{0.5, -1.4}));
  EXPECT_EQ(spec.numerics.elements, 4);
  EXPECT_EQ(spec.numerics.Degree(), 6);
  EXPECT_EQ(spec.numerics.nodes, 25);
  // A case without the new keys: one element of nodes - 1, a sphere (existing files).
  const CaseSpec plain = ParseCaseText(kBase, "base.toml");
  EXPECT_EQ(plain.end0, EndKind::kSphere);
  EXPECT_EQ(plain.numerics.elements, 1);
  EXPECT_EQ(plain.numerics.Degree(), plain.numerics.nodes - 1);
}

// The mooring line's keys (mooring.md §3-6) in the bundled Lindahl cases.
TEST(PaperCases, LindahlMooringChain) {
  for (const char* name : {"lindahl_T3.5s", "lindahl_T1.25s"}) {
    const CaseSpec spec = ReadDataCase(name);
    EXPECT_EQ(spec.end0, EndKind::kAnchor) << name;
    EXPECT_EQ(spec.anchor.position_m, (Vec2{0.0, 0.0}));
    EXPECT_DOUBLE_EQ(spec.cable.diameter_m, 0.0022);
    // weight_in_water_N_m = 0.699: A_b = (m - w / g) / rho.
    EXPECT_DOUBLE_EQ(spec.cable.displaced_area_m2, (0.0818 - 0.699 / 9.81) / 1000.0);
    EXPECT_EQ(spec.cable.added_mass_area, AddedMassArea::kDiameterDisc);
    EXPECT_EQ(spec.cable.thinning, Thinning::kNone);
    EXPECT_DOUBLE_EQ(spec.cable.Ct, 0.5 / std::numbers::pi);  // on d in the file
    EXPECT_DOUBLE_EQ(spec.water.surface_y_m, 3.0);
    EXPECT_TRUE(spec.seabed.present);
    EXPECT_DOUBLE_EQ(spec.seabed.y_m, 0.0);
    EXPECT_DOUBLE_EQ(spec.seabed.stiffness_Pa_per_m, 3e7);
    EXPECT_DOUBLE_EQ(spec.seabed.friction, 0.3);
    EXPECT_DOUBLE_EQ(spec.seabed.friction_velocity_m_s, 0.05);
    EXPECT_DOUBLE_EQ(spec.model.axial_damping_Ns, 1.0);
    EXPECT_TRUE(spec.model.axial_damping_when_slack);
    EXPECT_FALSE(IsGiven(spec.seabed.smoothing_m));
    EXPECT_EQ(spec.top.kind, TopMotionKind::kHarmonic);
    EXPECT_DOUBLE_EQ(spec.top.phase_rad[0], std::numbers::pi / 2);
    EXPECT_DOUBLE_EQ(spec.top.phase_rad[1], std::numbers::pi);
    EXPECT_DOUBLE_EQ(spec.top.ramp_s, spec.top.period_s);
  }
  // A case without them: no seabed, no surface, the disc's areas, thinning (existing files).
  const CaseSpec plain = ParseCaseText(kBase, "base.toml");
  EXPECT_FALSE(plain.seabed.present);
  EXPECT_FALSE(IsGiven(plain.water.surface_y_m));
  EXPECT_FALSE(IsGiven(plain.cable.displaced_area_m2));
  EXPECT_EQ(plain.cable.thinning, Thinning::kPoisson);
  EXPECT_EQ(plain.cable.added_mass_area, AddedMassArea::kDisplaced);
  EXPECT_EQ(plain.top.ramp_s, 0.0);
  EXPECT_FALSE(plain.model.axial_damping_when_slack);
}

TEST(CaseFile, CtInDiameterConventionIsDividedByPi) {
  const std::string text = AddLine(Replace(kBase, "Ct = 0.0", "Ct = 0.0314159265358979"),
                                   "cable", "Ct_convention = \"diameter\"");
  const CaseSpec spec = ParseCaseText(text, "ct.toml");
  EXPECT_NEAR(spec.cable.Ct, 0.01, 1e-15);
  EXPECT_EQ(spec.cable.ct_convention_in_file, CtConvention::kDiameter);
}

// One spelling table per enum (src/enum_names.h): every integrator the table names reads
// back as its kind, and the name outputs give it (SchemeName) is the one it was read by.
TEST(CaseFile, EveryIntegratorSpellingReadsAsItsKind) {
  std::vector<IntegratorKind> seen;
  for (const auto& [name, kind] : kIntegratorNames) {
    const std::string text = AddLine(kBase, "numerics", "integrator = \"" + std::string(name) + "\"");
    EXPECT_EQ(ParseCaseText(text, "integrator.toml").numerics.integrator, kind) << name;
    EXPECT_EQ(internal::SchemeName(kind), name);
    EXPECT_EQ(ParseName(kIntegratorNames, name), kind);
    EXPECT_EQ(std::count(seen.begin(), seen.end(), kind), 0) << name << " repeats a kind";
    seen.push_back(kind);
  }
  EXPECT_EQ(ParseName(kIntegratorNames, "euler"), std::nullopt);
}

TEST(CaseFile, MassGivesWeightInWater) {
  const CaseSpec spec = ParseCaseText(
      Replace(kBase, "weight_in_water_N = 4.369374", "mass_kg = 0.514042"), "mass.toml");
  EXPECT_DOUBLE_EQ(spec.sphere.mass_kg, 0.514042);
  EXPECT_NEAR(spec.sphere.weight_in_water_N, 4.369374, 1e-5);
}

TEST(CaseFile, NameDefaultsToFileStem) {
  const CaseSpec spec = ParseCaseText(Replace(kBase, "name = \"base\"\n", ""), "dir/my_case.toml");
  EXPECT_EQ(spec.name, "my_case");
}

TEST(CaseFile, StraightInitialAndInlineTopTable) {
  std::string text = AddLine(kBase, "initial",
                             "kind = \"straight\"\nsphere_position_m = [0.6, -1.30185]\n"
                             "tension_N = 0.573");
  text = AddLine(text, "top",
                 "kind = \"table\"\ntable_time_s = [0, 1, 2]\ntable_x_m = [0, 0.1, 0]\n"
                 "table_y_m = [0, 0, 0]");
  const CaseSpec spec = ParseCaseText(text, "straight.toml");
  EXPECT_EQ(spec.initial.kind, InitialKind::kStraight);
  EXPECT_EQ(spec.initial.sphere_position_m, (Vec2{0.6, -1.30185}));
  EXPECT_DOUBLE_EQ(spec.initial.tension_N, 0.573);
  EXPECT_EQ(spec.top.kind, TopMotionKind::kTable);
  EXPECT_EQ(spec.top.table_x_m, (std::vector<double>{0, 0.1, 0}));
  EXPECT_EQ(spec.top.position_m, (Vec2{0.0, 0.0}));
}

// A towed top (top.kind = "ramp"): its keys read; velocity_m_s is required, a shape checked.
TEST(CaseFile, TowedTop) {
  const std::string text = AddLine(kBase, "top",
                                   "kind = \"ramp\"\nposition_m = [0.0, 0.0]\nvelocity_m_s = [0.5, 0.0]\n"
                                   "rise_time_s = 1.5\nshape = \"smoothstep\"\nstart_s = 0.2");
  const CaseSpec spec = ParseCaseText(text, "tow.toml");
  EXPECT_EQ(spec.top.kind, TopMotionKind::kRamp);
  EXPECT_EQ(spec.top.velocity_m_s, (Vec2{0.5, 0.0}));
  EXPECT_EQ(spec.top.rise_time_s, 1.5);
  EXPECT_EQ(spec.top.start_s, 0.2);
  EXPECT_EQ(spec.top.shape, RampShape::kSmoothStep);
  const std::string no_velocity = AddLine(kBase, "top", "kind = \"ramp\"\nrise_time_s = 1.5");
  try {
    ParseCaseText(no_velocity, "tow.toml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing required key top.velocity_m_s for top.kind = \"ramp\""),
              std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// CSV tables.

std::string CsvCase() {
  return Replace(kBase, "kind = \"ramp\"\nspeed_m_s = 0.61\nrise_time_s = 0.7\n",
                 "kind = \"table\"\ntable_csv = \"speed.csv\"\n");
}

TEST(CsvTable, WinchSpeedFromCsv) {
  const auto dir = ScratchDir("csv_ok");
  WriteText(dir / "speed.csv", "# payout ramp\ntime_s,speed_m_s\n0,0\n0.35,0.305\n0.7,0.61\n5,0.61\n");
  WriteText(dir / "case.toml", CsvCase());
  const CaseSpec spec = ReadCaseFile((dir / "case.toml").string());
  EXPECT_EQ(spec.winch.kind, WinchKind::kTable);
  EXPECT_EQ(spec.winch.table_time_s, (std::vector<double>{0, 0.35, 0.7, 5}));
  EXPECT_EQ(spec.winch.table_speed_m_s, (std::vector<double>{0, 0.305, 0.61, 0.61}));
}

TEST(CsvTable, TopMotionFromCsv) {
  const auto dir = ScratchDir("csv_top");
  WriteText(dir / "ship.csv", "time_s,x_m,y_m\n0,0,0\n1,0,-0.1\n2,0,0\n");
  WriteText(dir / "case.toml", AddLine(kBase, "top", "kind = \"table\"\ntable_csv = \"ship.csv\""));
  const CaseSpec spec = ReadCaseFile((dir / "case.toml").string());
  EXPECT_EQ(spec.top.table_y_m, (std::vector<double>{0, -0.1, 0}));
}

TEST(CsvTable, NonIncreasingTimeNamesCsvFileAndLine) {
  const auto dir = ScratchDir("csv_order");
  WriteText(dir / "speed.csv", "time_s,speed_m_s\n0,0\n0.3,0.2\n0.3,0.4\n");
  WriteText(dir / "case.toml", CsvCase());
  try {
    ReadCaseFile((dir / "case.toml").string());
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("speed.csv:4: time_s = 0.3"), std::string::npos) << message;
    EXPECT_NE(message.find("strictly increasing"), std::string::npos) << message;
    EXPECT_NE(message.find("winch.table_csv"), std::string::npos) << message;
  }
}

TEST(CsvTable, BadCsvNamesCaseKeyAndCsvFile) {
  const auto dir = ScratchDir("csv_bad");
  WriteText(dir / "speed.csv", "time_s,velocity\n0,0\n1,1\n");
  const std::string text = CsvCase();
  WriteText(dir / "case.toml", text);
  const std::string where = (dir / "case.toml").string() + ":" +
                            std::to_string(LineOf(text, "table_csv")) + ":";
  try {
    ReadCaseFile((dir / "case.toml").string());
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind(where, 0), 0u) << message;
    EXPECT_NE(message.find("winch.table_csv = \"speed.csv\""), std::string::npos) << message;
    EXPECT_NE(message.find("speed.csv"), std::string::npos) << message;
    EXPECT_NE(message.find("velocity"), std::string::npos) << message;
  }
}

TEST(CsvTable, MissingCsvFile) {
  const auto dir = ScratchDir("csv_missing");
  WriteText(dir / "case.toml", CsvCase());
  try {
    ReadCaseFile((dir / "case.toml").string());
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("no such file"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("speed.csv"), std::string::npos) << error.what();
  }
}

}  // namespace case_file_test
}  // namespace cablefit
