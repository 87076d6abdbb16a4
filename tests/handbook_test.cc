// Tests of the handbook coefficients (reports/handbook.h, ../shared/docs/handbook.md,
// docs/handbook-format.md): the four correlations give the reference values of handbook.md
// and agree with an independent double-precision evaluation; the bundled data/handbook.toml
// reads, cites every entry and covers every coefficient; EvaluateEntry handles constants,
// ranges and correlations (clamped and flagged outside their range); and every kind of bad
// handbook file is an InputError whose message names the file, line, key and problem.
#include "reports/handbook.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "reports/handbook_comparison.h"
#include "reports/report.h"
#include "src/error.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace handbook_test {

const std::string kSourceDir = CABLEFIT_SOURCE_DIR;
const std::string kBundledHandbook = kSourceDir + "/data/handbook.toml";

// handbook.md prints its values rounded to 5 decimals, so the exact value lies within half a
// unit of the last digit, 5e-6, of the printed one. The values are 0.39 - 1.6, so this
// absolute bound is also a relative one of about 1e-5: tight enough to catch a wrong
// exponent or constant, which moves them by 1e-3 or more.
constexpr double kPrintedTolerance = 5e-6;

// ---------------------------------------------------------------------------------------
// The correlations.

TEST(HandbookCorrelations, ReferenceValuesOfHandbookMd) {
  EXPECT_NEAR(SphereDragCliftGauvin(1e4), 0.41672, kPrintedTolerance);
  EXPECT_NEAR(SphereDragMorrison(1e4), 0.39260, kPrintedTolerance);
  // 50.8 mm sphere at 0.5 m/s in water at 20 C.
  EXPECT_NEAR(SphereDragCliftGauvin(2.54e4), 0.46720, kPrintedTolerance);
  EXPECT_NEAR(SphereDragMorrison(2.54e4), 0.39511, kPrintedTolerance);
  EXPECT_NEAR(SphereDragSchillerNaumann(100), 1.09173, kPrintedTolerance);
  EXPECT_NEAR(SphereDragCliftGauvin(100), 1.09379, kPrintedTolerance);
  EXPECT_NEAR(SphereDragMorrison(100), 1.03813, kPrintedTolerance);
  EXPECT_NEAR(CylinderNormalDragWhite(75), 1.56229, kPrintedTolerance);
  EXPECT_NEAR(CylinderNormalDragWhite(150), 1.35422, kPrintedTolerance);  // the paper's 1.35
  EXPECT_NEAR(CylinderNormalDragWhite(300), 1.22314, kPrintedTolerance);
  EXPECT_NEAR(CylinderNormalDragWhite(1000), 1.10000, kPrintedTolerance);
  EXPECT_NEAR(CylinderNormalDragWhite(4000), 1.03969, kPrintedTolerance);
}

// The same formulas evaluated independently in Python (double precision, the formulas of
// handbook.md written literally): agreement to rounding, not just to 5 digits.
TEST(HandbookCorrelations, MatchIndependentDoubleEvaluation) {
  auto expect_close = [](double actual, double expected) {
    EXPECT_NEAR(actual, expected, 1e-13 * expected) << "expected " << expected;
  };
  expect_close(SphereDragSchillerNaumann(100), 1.0917310910948732);
  expect_close(SphereDragCliftGauvin(100), 1.0937857067991494);
  expect_close(SphereDragCliftGauvin(1e4), 0.41671979437738177);
  expect_close(SphereDragCliftGauvin(2.54e4), 0.46720440252755924);
  expect_close(SphereDragMorrison(100), 1.0381252789837834);
  expect_close(SphereDragMorrison(1e4), 0.39260172957727624);
  expect_close(SphereDragMorrison(2.54e4), 0.39511207235964024);
  expect_close(CylinderNormalDragWhite(75), 1.5622884435344995);
  expect_close(CylinderNormalDragWhite(150), 1.3542195230608705);
  expect_close(CylinderNormalDragWhite(300), 1.2231443166940565);
  expect_close(CylinderNormalDragWhite(4000), 1.039685026299205);
}

TEST(HandbookCorrelations, SchillerNaumannSwitchesToNewtonConstantAbove1000) {
  EXPECT_NEAR(SphereDragSchillerNaumann(1000), 24.0 / 1000 * (1 + 0.15 * std::pow(1000.0, 0.687)), 1e-15);
  EXPECT_NEAR(SphereDragSchillerNaumann(1000), 0.43829, kPrintedTolerance);  // not 0.44: a small step
  EXPECT_EQ(SphereDragSchillerNaumann(1000.5), 0.44);
  EXPECT_EQ(SphereDragSchillerNaumann(2.54e4), 0.44);
}

TEST(HandbookCorrelations, StokesLimitAtSmallRe) {
  // Every sphere fit tends to 24/Re; Morrison's drag-crisis term must not become inf/inf.
  for (double re : {1e-3, 1e-30}) {
    EXPECT_NEAR(SphereDragSchillerNaumann(re) * re / 24.0, 1.0, 1e-2) << re;
    EXPECT_NEAR(SphereDragCliftGauvin(re) * re / 24.0, 1.0, 1e-2) << re;
    EXPECT_TRUE(std::isfinite(SphereDragMorrison(re))) << re;
    EXPECT_NEAR(SphereDragMorrison(re) * re / 24.0, 1.0, 1e-2) << re;
  }
}

// A call that must throw an InputError whose message contains each of `parts`.
template <typename Call>
void ExpectInputError(Call call, const std::vector<std::string>& parts) {
  try {
    call();
    ADD_FAILURE() << "no InputError; expected one containing '" << parts.front() << "'";
  } catch (const InputError& error) {
    const std::string message = error.what();
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  }
}

TEST(HandbookCorrelations, RejectReynoldsNumbersOutsideTheirRange) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ExpectInputError([] { SphereDragSchillerNaumann(0.0); }, {"Schiller-Naumann", "Re = 0", "finite positive"});
  ExpectInputError([] { SphereDragCliftGauvin(-1.0); }, {"Clift-Gauvin", "Re = -1", "finite positive"});
  ExpectInputError([&] { SphereDragMorrison(nan); }, {"Morrison", "Re = nan"});
  ExpectInputError([&] { CylinderNormalDragWhite(inf); }, {"White", "Re = inf"});
  ExpectInputError([] { SphereDragCliftGauvin(3.1e5); },
                   {"Clift-Gauvin", "Re = 310000", "outside its range 0 < Re <= 3e+05"});
  ExpectInputError([] { SphereDragMorrison(1.1e6); },
                   {"Morrison", "Re = 1100000", "outside its range 0 < Re <= 1e+06"});
  ExpectInputError([] { CylinderNormalDragWhite(0.5); },
                   {"White", "Re = 0.5", "outside its range 1 <= Re <= 2e+05"});
  ExpectInputError([] { CylinderNormalDragWhite(2.1e5); }, {"White", "outside"});
  // The ends themselves are in range.
  EXPECT_DOUBLE_EQ(CylinderNormalDragWhite(1.0), 11.0);
  EXPECT_NO_THROW(CylinderNormalDragWhite(2e5));
  EXPECT_NO_THROW(SphereDragCliftGauvin(3e5));
  EXPECT_NO_THROW(SphereDragMorrison(1e6));
}

// ---------------------------------------------------------------------------------------
// The bundled data/handbook.toml.

const HandbookEntry& FindEntry(const Handbook& handbook, const std::string& id) {
  for (const HandbookEntry& entry : handbook.entries) {
    if (entry.id == id) return entry;
  }
  ADD_FAILURE() << "no entry '" << id << "' in " << handbook.path;
  static const HandbookEntry kNone;
  return kNone;
}

TEST(HandbookFile, BundledFileReadsAndCitesEveryEntry) {
  const Handbook handbook = ReadHandbook(kBundledHandbook);
  EXPECT_EQ(handbook.path, kBundledHandbook);
  EXPECT_DOUBLE_EQ(handbook.kinematic_viscosity_m2_s, 1.00e-6);
  EXPECT_DOUBLE_EQ(handbook.water_temperature_C, 20.0);
  ASSERT_FALSE(handbook.entries.empty());
  std::set<std::string> ids;
  for (const HandbookEntry& entry : handbook.entries) {
    EXPECT_FALSE(entry.citation.empty()) << entry.id;
    EXPECT_FALSE(entry.name.empty()) << entry.id;
    EXPECT_TRUE(ids.insert(entry.id).second) << "duplicate " << entry.id;
    // The round cables' Ct are all per surface; the chains' are given per d, as their
    // sources give them (OrcaFlex's axial drag diameter d/pi, Moody's 0.5 per d).
    if (entry.coefficient == HandbookCoefficient::kCt) {
      EXPECT_EQ(entry.convention, entry.construction == "round" ? "surface_area" : "diameter") << entry.id;
    } else {
      EXPECT_EQ(entry.convention, "") << entry.id;
    }
    EXPECT_EQ(entry.construction.empty(), entry.body == "sphere") << entry.id;
    EXPECT_EQ(entry.added_mass_area.empty(), entry.coefficient != HandbookCoefficient::kCm) << entry.id;
  }
  // Each chain's Cn, Ct and Cm, and Moody's hand values for Lindahl's chain.
  for (const char* id : {"orcaflex_studless_cn", "orcaflex_studless_ct", "orcaflex_studless_cm", "orcaflex_studlink_cn",
                         "orcaflex_studlink_ct", "orcaflex_studlink_cm", "moody_lindahl_cn", "moody_lindahl_ct",
                         "moody_lindahl_cm"})
    EXPECT_NE(FindEntry(handbook, id).construction, "round") << id;
  EXPECT_EQ(FindEntry(handbook, "moody_lindahl_cm").added_mass_area, "diameter");
  EXPECT_EQ(FindEntry(handbook, "orcaflex_studless_cm").added_mass_area, "displaced");
  for (HandbookCoefficient c : {HandbookCoefficient::kCn, HandbookCoefficient::kCt, HandbookCoefficient::kCm,
                                HandbookCoefficient::kCD, HandbookCoefficient::kCLm}) {
    EXPECT_FALSE(EntriesFor(handbook, c).empty()) << HandbookCoefficientName(c);
  }
}

TEST(HandbookFile, BundledEntriesAreThoseOfHandbookMd) {
  const Handbook handbook = ReadHandbook(kBundledHandbook);
  struct Correlation {
    std::string id, correlation;
    HandbookCoefficient coefficient;
    double re_min, re_max;
  };
  for (const Correlation& expected :
       {Correlation{"schiller_naumann", "schiller_naumann", HandbookCoefficient::kCD, 0, 2e5},
        Correlation{"clift_gauvin", "clift_gauvin", HandbookCoefficient::kCD, 0, 3e5},
        Correlation{"morrison", "morrison", HandbookCoefficient::kCD, 0, 1e6},
        Correlation{"white_cylinder", "white_cylinder", HandbookCoefficient::kCn, 1, 2e5}}) {
    const HandbookEntry& entry = FindEntry(handbook, expected.id);
    EXPECT_EQ(entry.kind, "correlation") << expected.id;
    EXPECT_EQ(entry.correlation, expected.correlation) << expected.id;
    EXPECT_EQ(entry.coefficient, expected.coefficient) << expected.id;
    EXPECT_EQ(entry.re_min, expected.re_min) << expected.id;
    EXPECT_EQ(entry.re_max, expected.re_max) << expected.id;
  }
  const HandbookEntry& ct = FindEntry(handbook, "choo_casarella_ct");
  EXPECT_EQ(ct.kind, "range");
  EXPECT_EQ(ct.low, 0.01);
  EXPECT_EQ(ct.high, 0.03);
  EXPECT_NE(ct.citation.find("Choo"), std::string::npos);
  struct Constant {
    std::string id;
    HandbookCoefficient coefficient;
    std::string body;
    double value;
  };
  for (const Constant& expected : {Constant{"dnv_cylinder_cm", HandbookCoefficient::kCm, "cable", 1.0},
                                   Constant{"dnv_sphere_clm", HandbookCoefficient::kCLm, "sphere", 0.5},
                                   Constant{"paper_cn", HandbookCoefficient::kCn, "cable", 1.35},
                                   Constant{"paper_ct_nylon", HandbookCoefficient::kCt, "cable", 0.01},
                                   Constant{"paper_cm", HandbookCoefficient::kCm, "cable", 1.0},
                                   Constant{"paper_clm", HandbookCoefficient::kCLm, "sphere", 0.5},
                                   Constant{"paper_cd", HandbookCoefficient::kCD, "sphere", 0.5}}) {
    const HandbookEntry& entry = FindEntry(handbook, expected.id);
    EXPECT_EQ(entry.kind, "constant") << expected.id;
    EXPECT_EQ(entry.coefficient, expected.coefficient) << expected.id;
    EXPECT_EQ(entry.body, expected.body) << expected.id;
    EXPECT_EQ(entry.value, expected.value) << expected.id;
  }
  EXPECT_NE(FindEntry(handbook, "dnv_sphere_clm").citation.find("DNV-RP-C205"), std::string::npos);
  EXPECT_NE(FindEntry(handbook, "paper_cd").citation.find("AIAA 82-4185"), std::string::npos);
}

TEST(HandbookFile, BundledValuesAtTheExperimentsReynoldsNumbers) {
  const Handbook handbook = ReadHandbook(kBundledHandbook);
  // Nylon 1.5 mm at 0.1 m/s: Re = 150.
  const HandbookValue cn = EvaluateEntry(FindEntry(handbook, "white_cylinder"), 0.1 * 0.0015 / 1e-6);
  EXPECT_NEAR(cn.value, 1.35422, kPrintedTolerance);
  EXPECT_FALSE(cn.outside_range);
  // Sphere 50.8 mm at 0.5 m/s: Re = 2.54e4, inside Clift-Gauvin's range and in
  // Schiller-Naumann's Newton regime (0.44 above Re = 1000, handbook.md's "then constant").
  const double sphere_re = 0.5 * 0.0508 / handbook.kinematic_viscosity_m2_s;
  const HandbookValue clift = EvaluateEntry(FindEntry(handbook, "clift_gauvin"), sphere_re);
  EXPECT_NEAR(clift.value, 0.46720, kPrintedTolerance);
  EXPECT_FALSE(clift.outside_range);
  const HandbookValue schiller = EvaluateEntry(FindEntry(handbook, "schiller_naumann"), sphere_re);
  EXPECT_FALSE(schiller.outside_range);
  EXPECT_DOUBLE_EQ(schiller.value, 0.44);
  EXPECT_DOUBLE_EQ(schiller.reynolds, sphere_re);
}

// ---------------------------------------------------------------------------------------
// EvaluateEntry and EntriesFor on entries built in code.

HandbookEntry CorrelationEntry(const std::string& correlation, double re_min, double re_max) {
  HandbookEntry entry;
  entry.id = "test_" + correlation;
  entry.kind = "correlation";
  entry.correlation = correlation;
  entry.re_min = re_min;
  entry.re_max = re_max;
  return entry;
}

TEST(HandbookEvaluate, ConstantIsItsValueAtAnyRe) {
  HandbookEntry entry;
  entry.id = "c";
  entry.kind = "constant";
  entry.value = 0.75;
  const HandbookValue v = EvaluateEntry(entry, 123.0);
  EXPECT_EQ(v.entry, &entry);
  EXPECT_EQ(v.reynolds, 123.0);
  EXPECT_EQ(v.value, 0.75);
  EXPECT_FALSE(v.outside_range);
}

TEST(HandbookEvaluate, RangeIsItsMidpoint) {
  HandbookEntry entry;
  entry.id = "r";
  entry.kind = "range";
  entry.low = 0.01;
  entry.high = 0.03;
  const HandbookValue v = EvaluateEntry(entry, 5e3);
  EXPECT_DOUBLE_EQ(v.value, 0.02);
  EXPECT_FALSE(v.outside_range);
}

TEST(HandbookEvaluate, CorrelationInsideAndOutsideItsRange) {
  const HandbookEntry entry = CorrelationEntry("white_cylinder", 10.0, 1e4);
  const HandbookValue inside = EvaluateEntry(entry, 150.0);
  EXPECT_DOUBLE_EQ(inside.value, CylinderNormalDragWhite(150.0));
  EXPECT_FALSE(inside.outside_range);
  const HandbookValue at_end = EvaluateEntry(entry, 1e4);  // the ends are inside
  EXPECT_FALSE(at_end.outside_range);
  // Outside, the value is read at the nearer end and flagged; reynolds stays as asked.
  const HandbookValue below = EvaluateEntry(entry, 2.0);
  EXPECT_TRUE(below.outside_range);
  EXPECT_DOUBLE_EQ(below.value, CylinderNormalDragWhite(10.0));
  EXPECT_EQ(below.reynolds, 2.0);
  const HandbookValue above = EvaluateEntry(entry, 5e4);
  EXPECT_TRUE(above.outside_range);
  EXPECT_DOUBLE_EQ(above.value, CylinderNormalDragWhite(1e4));
  // Each correlation id reaches its own function.
  EXPECT_DOUBLE_EQ(EvaluateEntry(CorrelationEntry("schiller_naumann", 0, 800), 100).value,
                   SphereDragSchillerNaumann(100));
  EXPECT_DOUBLE_EQ(EvaluateEntry(CorrelationEntry("clift_gauvin", 0, 3e5), 1e4).value,
                   SphereDragCliftGauvin(1e4));
  EXPECT_DOUBLE_EQ(EvaluateEntry(CorrelationEntry("morrison", 0, 1e6), 1e4).value, SphereDragMorrison(1e4));
}

TEST(HandbookEvaluate, RejectsBadReAndUnknownIds) {
  const HandbookEntry white = CorrelationEntry("white_cylinder", 1.0, 2e5);
  ExpectInputError([&] { EvaluateEntry(white, 0.0); }, {"test_white_cylinder", "Re = 0"});
  ExpectInputError([&] { EvaluateEntry(white, std::numeric_limits<double>::quiet_NaN()); }, {"Re = nan"});
  ExpectInputError([] { EvaluateEntry(CorrelationEntry("stokes", 0, 1), 0.5); },
                   {"unknown correlation \"stokes\""});
  HandbookEntry odd;
  odd.id = "odd";
  odd.kind = "table";
  ExpectInputError([&] { EvaluateEntry(odd, 1.0); }, {"odd", "unknown kind \"table\""});
}

TEST(HandbookEvaluate, EntriesForKeepsFileOrderAndNamesCoefficients) {
  const Handbook handbook = ReadHandbook(kBundledHandbook);
  const std::vector<const HandbookEntry*> cd = EntriesFor(handbook, HandbookCoefficient::kCD);
  ASSERT_EQ(cd.size(), 4u);
  EXPECT_EQ(cd[0]->id, "schiller_naumann");
  EXPECT_EQ(cd[1]->id, "clift_gauvin");
  EXPECT_EQ(cd[2]->id, "morrison");
  EXPECT_EQ(cd[3]->id, "paper_cd");
  for (const HandbookEntry* entry : cd) EXPECT_EQ(entry->body, "sphere");
  EXPECT_STREQ(HandbookCoefficientName(HandbookCoefficient::kCn), "Cn");
  EXPECT_STREQ(HandbookCoefficientName(HandbookCoefficient::kCt), "Ct");
  EXPECT_STREQ(HandbookCoefficientName(HandbookCoefficient::kCm), "Cm");
  EXPECT_STREQ(HandbookCoefficientName(HandbookCoefficient::kCD), "CD");
  EXPECT_STREQ(HandbookCoefficientName(HandbookCoefficient::kCLm), "CLm");
}

// ---------------------------------------------------------------------------------------
// Bad handbook files, written to a scratch directory.

// [water] takes lines 1-3, so the first entry's header is line 5 and its keys follow.
const std::string kWater = "[water]\nkinematic_viscosity_m2_s = 1.0e-6\ntemperature_C = 20.0\n\n";

// A valid constant entry; `extra` lines are appended to it.
std::string ConstantEntry(const std::string& extra = "") {
  return "[[entry]]\nid = \"paper_cd\"\ncoefficient = \"CD\"\nbody = \"sphere\"\nname = \"Sphere drag\"\n"
         "citation = \"Migliore and McReynolds, AIAA 82-4185 (1982)\"\nkind = \"constant\"\nvalue = 0.5\n" +
         extra;
}

// A correlation entry with the given correlation id and range lines.
std::string CorrelationText(const std::string& correlation, const std::string& range) {
  return "[[entry]]\nid = \"cylinder\"\ncoefficient = \"Cn\"\nbody = \"cable\"\nname = \"White\"\n"
         "citation = \"F. M. White, Viscous Fluid Flow\"\nkind = \"correlation\"\ncorrelation = \"" +
         correlation + "\"\n" + range;
}

std::string RangeText(const std::string& bounds,
                      const std::string& convention = "convention = \"surface_area\"\n") {
  return "[[entry]]\nid = \"ct\"\ncoefficient = \"Ct\"\nbody = \"cable\"\nname = \"Ct\"\n"
         "citation = \"Choo and Casarella, J. Hydronautics 5(4) (1971)\"\nkind = \"range\"\n" +
         bounds + convention;
}

class BadHandbookFile : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test and process: ctest runs the tests of this file in parallel.
    directory_ = std::filesystem::path(::testing::TempDir()) /
                 ("cablefit_handbook_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                  "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(directory_);
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }

  // Writes `text` to <name>.toml and expects ReadHandbook to fail with all of `parts`, the
  // first of which is the place "<name>.toml:<line>:<column>" (the path's tail).
  void ExpectFails(const std::string& name, const std::string& text, const std::vector<std::string>& parts) {
    const std::string path = (directory_ / (name + ".toml")).string();
    {
      std::ofstream out(path, std::ios::binary);
      out << text;
    }
    SCOPED_TRACE(name);
    ExpectInputError([&] { ReadHandbook(path); }, parts);
  }

  std::filesystem::path directory_;
};

TEST_F(BadHandbookFile, MissingCitation) {
  std::string text = ConstantEntry();
  text.erase(text.find("citation"), text.find("kind") - text.find("citation"));
  ExpectFails("no_citation", kWater + text,
              {"no_citation.toml:5:1", "missing required key entry[0].citation", "cite its source"});
}

TEST_F(BadHandbookFile, EmptyCitation) {
  std::string text = ConstantEntry();
  text.replace(text.find("Migliore"), std::string("Migliore and McReynolds, AIAA 82-4185 (1982)").size(), "");
  ExpectFails("empty_citation", kWater + text,
              {"empty_citation.toml:10:1", "entry[0].citation = \"\"", "must not be empty"});
}

TEST_F(BadHandbookFile, UnknownKeyWithSuggestion) {
  ExpectFails("unknown_key", kWater + ConstantEntry("notes = \"x\"\n"),
              {"unknown_key.toml:13:1", "unknown key 'notes' in [entry[0]]", "did you mean 'note'?"});
  ExpectFails("misspelt_citation", kWater + ConstantEntry("citaton = \"x\"\n"),
              {"unknown key 'citaton'", "did you mean 'citation'?"});
}

TEST_F(BadHandbookFile, UnknownCorrelationId) {
  ExpectFails("unknown_correlation",
              kWater + CorrelationText("white_cylindre", "re_min = 1.0\nre_max = 2e5\n"),
              {"unknown_correlation.toml:12:1", "entry[0].correlation = \"white_cylindre\"", "unknown value",
               "did you mean 'white_cylinder'?"});
}

TEST_F(BadHandbookFile, CorrelationForAnotherCoefficient) {
  ExpectFails("wrong_correlation", kWater + CorrelationText("morrison", "re_min = 1.0\nre_max = 2e5\n"),
              {"entry[0].correlation = \"morrison\"", "is a correlation for CD, not for Cn"});
}

TEST_F(BadHandbookFile, ReMinNotBelowReMax) {
  ExpectFails("re_equal", kWater + CorrelationText("white_cylinder", "re_min = 100.0\nre_max = 100\n"),
              {"re_equal.toml:14:1", "entry[0].re_max = 100", "must be greater than entry[0].re_min = 100"});
  ExpectFails("re_reversed", kWater + CorrelationText("white_cylinder", "re_min = 1e4\nre_max = 10.0\n"),
              {"entry[0].re_max = 10", "must be greater than entry[0].re_min = 10000"});
}

TEST_F(BadHandbookFile, RangeOutsideTheCorrelationsDomain) {
  ExpectFails("re_too_high", kWater + CorrelationText("white_cylinder", "re_min = 1.0\nre_max = 1e6\n"),
              {"re_too_high.toml:14:1", "entry[0].re_max = 1e+06",
               "above the highest Re of White cylinder normal drag, 2e+05"});
  ExpectFails("re_too_low", kWater + CorrelationText("white_cylinder", "re_min = 0.1\nre_max = 1e3\n"),
              {"entry[0].re_min = 0.1", "below the lowest Re"});
}

TEST_F(BadHandbookFile, MissingReRange) {
  ExpectFails("no_re_max", kWater + CorrelationText("white_cylinder", "re_min = 1.0\n"),
              {"missing required key entry[0].re_max for entry[0].kind = \"correlation\""});
}

TEST_F(BadHandbookFile, LowAboveHigh) {
  ExpectFails("low_above_high", kWater + RangeText("low = 0.03\nhigh = 0.01\n"),
              {"low_above_high.toml:12:1", "entry[0].low = 0.03", "must not exceed entry[0].high = 0.01"});
}

TEST_F(BadHandbookFile, NegativeAndNonFiniteValues) {
  std::string negative = ConstantEntry();
  negative.replace(negative.find("value = 0.5"), 11, "value = -0.5");
  ExpectFails("negative_value", kWater + negative,
              {"negative_value.toml:12:1", "entry[0].value = -0.5", "must not be negative"});
  std::string not_a_number = ConstantEntry();
  not_a_number.replace(not_a_number.find("value = 0.5"), 11, "value = nan");
  ExpectFails("nan_value", kWater + not_a_number, {"entry[0].value = nan", "must be a finite number"});
  ExpectFails("negative_low", kWater + RangeText("low = -0.01\nhigh = 0.01\n"),
              {"entry[0].low = -0.01", "must not be negative"});
}

TEST_F(BadHandbookFile, WrongType) {
  std::string text = ConstantEntry();
  text.replace(text.find("value = 0.5"), 11, "value = \"0.5\"");
  ExpectFails("string_value", kWater + text,
              {"string_value.toml:12:1", "entry[0].value = \"0.5\"", "must be a number, not a string"});
  ExpectFails("number_citation",
              kWater +
                  "[[entry]]\nid = \"x\"\ncoefficient = \"CD\"\nbody = \"sphere\"\n"
                  "name = \"x\"\ncitation = 1982\nkind = \"constant\"\nvalue = 0.5\n",
              {"entry[0].citation = 1982", "must be a string, not an integer"});
}

TEST_F(BadHandbookFile, UnknownCoefficient) {
  std::string text = ConstantEntry();
  text.replace(text.find("\"CD\""), 4, "\"Cd\"");
  ExpectFails("unknown_coefficient", kWater + text,
              {"unknown_coefficient.toml:7:1", "entry[0].coefficient = \"Cd\"", "unknown value",
               "did you mean 'CD'?"});
  std::string drag = ConstantEntry();
  drag.replace(drag.find("\"CD\""), 4, "\"drag\"");
  ExpectFails("no_coefficient", kWater + drag,
              {"entry[0].coefficient = \"drag\"", "\"Cn\", \"Ct\", \"Cm\", \"CD\", \"CLm\""});
}

TEST_F(BadHandbookFile, BodyOfAnotherCoefficient) {
  std::string text = ConstantEntry();
  text.replace(text.find("\"sphere\""), 8, "\"cable\"");
  ExpectFails("wrong_body", kWater + text,
              {"wrong_body.toml:8:1", "entry[0].body = \"cable\"", "CD is a coefficient of the sphere"});
}

TEST_F(BadHandbookFile, UnknownKind) {
  std::string text = ConstantEntry();
  text.replace(text.find("\"constant\""), 10, "\"constnat\"");
  ExpectFails("unknown_kind", kWater + text, {"entry[0].kind = \"constnat\"", "did you mean 'constant'?"});
}

TEST_F(BadHandbookFile, KeyOfAnotherKind) {
  ExpectFails("value_in_correlation",
              kWater + CorrelationText("white_cylinder", "re_min = 1.0\nre_max = 2e5\nvalue = 1.2\n"),
              {"value_in_correlation.toml:15:1", "entry[0].value = 1.2",
               "not used for entry[0].kind = \"correlation\""});
}

TEST_F(BadHandbookFile, CtConvention) {
  ExpectFails("ct_without_convention", kWater + RangeText("low = 0.01\nhigh = 0.03\n", ""),
              {"missing required key entry[0].convention", "\"surface_area\", \"diameter\""});
  ExpectFails("ct_bad_convention", kWater + RangeText("low = 0.01\nhigh = 0.03\n", "convention = \"area\"\n"),
              {"entry[0].convention = \"area\"", "unknown value"});
  ExpectFails("cd_with_convention", kWater + ConstantEntry("convention = \"surface_area\"\n"),
              {"entry[0].convention = \"surface_area\"", "only Ct entries have a convention"});
}

// construction and added_mass_area: spelled from their tables, and only where they mean
// something (a sphere is not a chain; only a Cm is on an area).
TEST_F(BadHandbookFile, ConstructionAndAddedMassArea) {
  ExpectFails("cd_with_construction", kWater + ConstantEntry("construction = \"studless_chain\"\n"),
              {"entry[0].construction = \"studless_chain\"", "only cable entries have a construction"});
  ExpectFails("bad_construction", kWater + RangeText("low = 0.01\nhigh = 0.03\n", "convention = \"diameter\"\nconstruction = \"chain\"\n"),
              {"entry[0].construction = \"chain\"", "\"round\", \"studless_chain\", \"studlink_chain\""});
  ExpectFails("ct_with_added_mass_area",
              kWater + RangeText("low = 0.01\nhigh = 0.03\n", "convention = \"diameter\"\nadded_mass_area = \"diameter\"\n"),
              {"entry[0].added_mass_area = \"diameter\"", "only Cm entries have an added-mass area"});
}

// An entry found for one test cable (cable_diameter_m) is compared with that cable only:
// the paper's nylon Ct beside the 1.5 mm nylon line, its rubber Ct beside the 4.04 mm rubber
// line, neither beside the other (reference: the entries' own diameters in the file).
TEST(HandbookFile, EntriesForOneCableStayWithIt) {
  const Handbook handbook = ReadHandbook(kBundledHandbook);
  auto sources = [&](double diameter_m) {
    CableConventions cable;
    cable.diameter_m = diameter_m;
    std::set<std::string> names;
    for (const HandbookComparison& c : CompareWithHandbook(handbook, "Ct", {}, cable)) names.insert(c.source);
    return names;
  };
  const std::set<std::string> nylon = sources(0.0015), rubber = sources(0.00404);
  EXPECT_TRUE(nylon.count("Nylon cable tangential drag found by the paper"));
  EXPECT_FALSE(nylon.count("Rubber cable tangential drag assumed by the paper"));
  EXPECT_TRUE(rubber.count("Rubber cable tangential drag assumed by the paper"));
  EXPECT_FALSE(rubber.count("Nylon cable tangential drag found by the paper"));
  EXPECT_FALSE(sources(0.01).count("Nylon cable tangential drag found by the paper"));
}

TEST_F(BadHandbookFile, DuplicateAndMalformedIds) {
  ExpectFails("duplicate_id", kWater + ConstantEntry() + "\n" + ConstantEntry(),
              {"duplicate_id.toml:15:1", "entry[1].id = \"paper_cd\"", "duplicate id (first at",
               "duplicate_id.toml:6:1"});
  std::string text = ConstantEntry();
  text.replace(text.find("paper_cd"), 8, "Paper CD");
  ExpectFails("bad_id", kWater + text, {"entry[0].id = \"Paper CD\"", "lower-case letters"});
}

TEST_F(BadHandbookFile, WaterTable) {
  ExpectFails("no_water", ConstantEntry(), {"no_water.toml:1:1", "missing required table [water]"});
  ExpectFails("no_temperature", "[water]\nkinematic_viscosity_m2_s = 1.0e-6\n\n" + ConstantEntry(),
              {"missing required key water.temperature_C"});
  ExpectFails("viscosity_in_mm2_s",
              "[water]\nkinematic_viscosity_m2_s = 1.0\ntemperature_C = 20.0\n\n" + ConstantEntry(),
              {"viscosity_in_mm2_s.toml:2:1", "water.kinematic_viscosity_m2_s = 1", "must be in m^2/s"});
  ExpectFails("unknown_water_key",
              "[water]\nkinematic_viscosity = 1.0e-6\ntemperature_C = 20.0\n\n" + ConstantEntry(),
              {"unknown key 'kinematic_viscosity' in [water]", "did you mean 'kinematic_viscosity_m2_s'?"});
}

TEST_F(BadHandbookFile, WholeFileProblems) {
  ExpectFails("empty", "  \n", {"empty.toml:1:1", "empty handbook file"});
  ExpectFails("no_entries", kWater, {"no_entries.toml:1:1", "no [[entry]]"});
  ExpectFails("entry_not_array", kWater + "[entry]\nid = \"x\"\n",
              {"entry_not_array.toml:5:1", "entry = {...}", "must be an array of tables"});
  ExpectFails("unknown_table", kWater + "[entrys]\nid = \"x\"\n",
              {"unknown_table.toml:5:2", "unknown table [entrys]", "did you mean 'entry'?"});
  ExpectFails("syntax", kWater + "[[entry]]\nid = \n", {"syntax.toml:6:", "TOML syntax error"});
  ExpectInputError([] { ReadHandbook("/nonexistent/handbook.toml"); },
                   {"/nonexistent/handbook.toml", "no such file"});
}

}  // namespace handbook_test
}  // namespace cablefit
