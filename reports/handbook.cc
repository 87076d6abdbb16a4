// Handbook hydrodynamic coefficients (reports/handbook.h, ../shared/docs/handbook.md,
// docs/handbook-format.md): the correlations an engineer would read off at a Reynolds
// number Re = |u| d / nu, and the reader of data/handbook.toml that lists them with their
// sources.
//
//   Schiller-Naumann (sphere CD):  24/Re (1 + 0.15 Re^0.687)             Re <= 1000,
//                                  0.44                                  Re >  1000;
//   Clift-Gauvin (sphere CD):      24/Re (1 + 0.15 Re^0.687) + 0.42 / (1 + 4.25e4 Re^-1.16),
//                                  0 < Re <= 3e5;
//   Morrison 2013 (sphere CD):     24/Re + 2.6 (Re/5) / (1 + (Re/5)^1.52)
//                                  + 0.411 (Re/2.63e5)^-7.94 / (1 + (Re/2.63e5)^-8)
//                                  + 0.25 (Re/1e6) / (1 + Re/1e6),        0 < Re <= 1e6;
//   White (cylinder normal Cn):    1 + 10 Re^(-2/3),                      1 <= Re <= 2e5.
//
// The ranges are closed so that an entry may use the stated end itself (handbook.md gives
// them as open bounds). Everything a user can get wrong is an InputError (src/error.h).
#include "reports/handbook.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "src/enum_names.h"
#include "src/error.h"
#include "src/toml_section.h"

namespace cablefit {
namespace {

using Range = TomlSection::Range;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// The correlations and where each may be evaluated.

enum class Correlation { kSchillerNaumann, kCliftGauvin, kMorrison, kWhiteCylinder };

struct CorrelationInfo {
  std::string_view name;  // for messages
  HandbookCoefficient coefficient;
  double re_min, re_max;  // closed domain; re_min = 0 means "any Re > 0"
  double (*function)(double);
};

// The ids of the file, in the order of handbook.md (and of the enum).
const std::initializer_list<std::pair<std::string_view, Correlation>> kCorrelationIds = {
    {"schiller_naumann", Correlation::kSchillerNaumann},
    {"clift_gauvin", Correlation::kCliftGauvin},
    {"morrison", Correlation::kMorrison},
    {"white_cylinder", Correlation::kWhiteCylinder}};

const CorrelationInfo& InfoOf(Correlation correlation);

// Throws unless 0 < Re (finite) and re_min <= Re <= re_max of `correlation`.
void CheckReynolds(Correlation correlation, double reynolds) {
  const CorrelationInfo& info = InfoOf(correlation);
  const std::string what = std::string(info.name) + ": Re = " + FormatDouble(reynolds);
  if (!std::isfinite(reynolds) || !(reynolds > 0)) {
    throw InputError(what + ": the Reynolds number must be a finite positive number");
  }
  if (reynolds < info.re_min || reynolds > info.re_max) {
    const std::string low = info.re_min > 0 ? FormatDouble(info.re_min) + " <= " : "0 < ";
    throw InputError(what + " is outside its range " + low + "Re <= " + FormatDouble(info.re_max));
  }
}

// The Stokes drag with Schiller and Naumann's inertial correction, shared by two fits.
double SchillerNaumannFormula(double reynolds) {
  return 24.0 / reynolds * (1.0 + 0.15 * std::pow(reynolds, 0.687));
}

double SchillerNaumannUnchecked(double reynolds) {
  // The usual switch to Newton's-regime constant; the formula gives 0.438 at Re = 1000.
  return reynolds <= 1000.0 ? SchillerNaumannFormula(reynolds) : 0.44;
}

double CliftGauvinUnchecked(double reynolds) {
  return SchillerNaumannFormula(reynolds) + 0.42 / (1.0 + 4.25e4 * std::pow(reynolds, -1.16));
}

double MorrisonUnchecked(double reynolds) {
  const double x = reynolds / 2.63e5;
  const double y = reynolds / 1.0e6;
  // x^-7.94 / (1 + x^-8) written as x^0.06 / (x^8 + 1): the same number, without the
  // inf/inf that x^-8 gives for very small Re.
  const double crisis = 0.411 * std::pow(x, 0.06) / (std::pow(x, 8.0) + 1.0);
  return 24.0 / reynolds + 2.6 * (reynolds / 5.0) / (1.0 + std::pow(reynolds / 5.0, 1.52)) + crisis +
         0.25 * y / (1.0 + y);
}

double WhiteCylinderUnchecked(double reynolds) { return 1.0 + 10.0 * std::pow(reynolds, -2.0 / 3.0); }

const CorrelationInfo& InfoOf(Correlation correlation) {
  // Domains as handbook.md states them. Schiller-Naumann's fit is for Re < 800, but the
  // function is the usual piecewise form with the constant 0.44 above Re = 1000 and no
  // upper end; an entry's re_max says where the file trusts it.
  static const CorrelationInfo kInfo[] = {
      {"Schiller-Naumann sphere drag", HandbookCoefficient::kCD, 0.0, kInfinity, SchillerNaumannUnchecked},
      {"Clift-Gauvin sphere drag", HandbookCoefficient::kCD, 0.0, 3.0e5, CliftGauvinUnchecked},
      {"Morrison sphere drag", HandbookCoefficient::kCD, 0.0, 1.0e6, MorrisonUnchecked},
      {"White cylinder normal drag", HandbookCoefficient::kCn, 1.0, 2.0e5, WhiteCylinderUnchecked}};
  return kInfo[static_cast<int>(correlation)];
}

double Evaluate(Correlation correlation, double reynolds) {
  CheckReynolds(correlation, reynolds);
  return InfoOf(correlation).function(reynolds);
}

// The correlation an id names, or nullopt.
std::optional<Correlation> FindCorrelation(std::string_view id) {
  for (const auto& [spelling, correlation] : kCorrelationIds) {
    if (spelling == id) return correlation;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------
// Reading data/handbook.toml.

const std::initializer_list<std::pair<std::string_view, HandbookCoefficient>> kCoefficients = {
    {"Cn", HandbookCoefficient::kCn},
    {"Ct", HandbookCoefficient::kCt},
    {"Cm", HandbookCoefficient::kCm},
    {"CD", HandbookCoefficient::kCD},
    {"CLm", HandbookCoefficient::kCLm}};

const std::vector<std::string_view> kEntryKeys = {"id",   "coefficient", "body",       "name",   "citation",
                                                  "kind", "correlation", "re_min",     "re_max", "value",
                                                  "low",  "high",        "convention", "note",
                                                  "construction", "added_mass_area", "cable_diameter_m"};

// The body a coefficient belongs to, as in the case files: the cable has Cn, Ct and Cm,
// the sphere CD and CLm (so a sphere's added mass is CLm, never Cm).
std::string_view BodyOf(HandbookCoefficient coefficient) {
  switch (coefficient) {
    case HandbookCoefficient::kCn:
    case HandbookCoefficient::kCt:
    case HandbookCoefficient::kCm:
      return "cable";
    case HandbookCoefficient::kCD:
    case HandbookCoefficient::kCLm:
      return "sphere";
  }
  return "";
}

// Lower-case letters, digits and '_', starting with a letter: ids end up in report keys.
bool IsIdentifier(const std::string& id) {
  if (id.empty() || !(id[0] >= 'a' && id[0] <= 'z')) return false;
  return std::all_of(id.begin(), id.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

void ReadWater(const std::string& path, const toml::table& root, Handbook* handbook) {
  const TomlSection s = OpenSection(path, root, "water", true, {"kinematic_viscosity_m2_s", "temperature_C"});
  // Both are required: the handbook values depend on nu, and nu on the temperature.
  handbook->kinematic_viscosity_m2_s = s.RequiredNumber("kinematic_viscosity_m2_s", Range::kPositive);
  // Water is 1.8e-6 m^2/s at 0 C and 0.3e-6 at 90 C; 1.0 is the usual slip of mm^2/s.
  if (handbook->kinematic_viscosity_m2_s < 1.0e-7 || handbook->kinematic_viscosity_m2_s > 1.0e-5) {
    s.Fail("kinematic_viscosity_m2_s",
           "must be in m^2/s, between 1e-7 and 1e-5 (water: 1.00e-6 at 20 C, 1.31e-6 at 10 C)");
  }
  handbook->water_temperature_C = s.RequiredNumber("temperature_C", Range::kFinite);
  if (handbook->water_temperature_C < -2.0 || handbook->water_temperature_C > 100.0) {
    s.Fail("temperature_C", "must be a liquid-water temperature in degrees Celsius, -2 to 100");
  }
}

HandbookEntry ReadEntry(const std::string& path, const toml::table& table, std::size_t index) {
  const std::string name = "entry[" + std::to_string(index) + "]";
  const TomlSection s(path, name, &table, kEntryKeys);  // rejects unknown keys
  HandbookEntry entry;
  entry.id = s.RequiredString("id");
  if (!IsIdentifier(entry.id)) {
    s.Fail("id", "must be lower-case letters, digits and '_', starting with a letter");
  }
  entry.coefficient =
      s.Enum<HandbookCoefficient>("coefficient", kCoefficients, "", {.required = true, .suggest = true});
  const std::string_view expected_body = BodyOf(entry.coefficient);
  entry.body = s.Enum<std::string_view>("body", {{"sphere", "sphere"}, {"cable", "cable"}}, "",
                                        {.required = true, .suggest = true});
  if (entry.body != expected_body) {
    s.Fail("body", std::string(HandbookCoefficientName(entry.coefficient)) + " is a coefficient of the " +
                       std::string(expected_body) + ", so body must be \"" + std::string(expected_body) +
                       "\"");
  }
  entry.name = s.RequiredString("name");
  entry.citation = s.RequiredString("citation", "(every entry must cite its source)");
  std::string kind;
  s.Enum<int>("kind", {{"correlation", 0}, {"constant", 1}, {"range", 2}}, "",
              {.required = true, .suggest = true, .chosen = &kind});
  entry.kind = kind;
  const std::string condition = "for " + name + ".kind = \"" + kind + "\"";

  if (kind == "correlation") {
    std::string correlation_id;
    const Correlation correlation = s.Enum<Correlation>(
        "correlation", kCorrelationIds, "", {.required = true, .suggest = true, .chosen = &correlation_id});
    entry.correlation = correlation_id;
    const CorrelationInfo& info = InfoOf(correlation);
    if (info.coefficient != entry.coefficient) {
      s.Fail("correlation", "is a correlation for " + std::string(HandbookCoefficientName(info.coefficient)) +
                                ", not for " + HandbookCoefficientName(entry.coefficient));
    }
    entry.re_min = s.RequiredNumber("re_min", Range::kNonNegative, condition);
    entry.re_max = s.RequiredNumber("re_max", Range::kPositive, condition);
    if (!(entry.re_min < entry.re_max)) {
      s.Fail("re_max", "must be greater than " + s.Label("re_min") + " = " + FormatDouble(entry.re_min));
    }
    // EvaluateEntry clamps Re to [re_min, re_max]; the correlation must be defined there.
    if (entry.re_min < info.re_min) {
      s.Fail("re_min",
             "is below the lowest Re of " + std::string(info.name) + ", " + FormatDouble(info.re_min));
    }
    if (entry.re_max > info.re_max) {
      s.Fail("re_max",
             "is above the highest Re of " + std::string(info.name) + ", " + FormatDouble(info.re_max));
    }
  } else if (kind == "constant") {
    entry.value = s.RequiredNumber("value", Range::kNonNegative, condition);
  } else {
    entry.low = s.RequiredNumber("low", Range::kNonNegative, condition);
    entry.high = s.RequiredNumber("high", Range::kNonNegative, condition);
    if (entry.low > entry.high) {
      s.Fail("low", "must not exceed " + s.Label("high") + " = " + FormatDouble(entry.high));
    }
  }

  // Ct differs by a factor pi between the two conventions, so every Ct states its own.
  if (entry.coefficient == HandbookCoefficient::kCt) {
    entry.convention = NameOf(kCtConventionNames, s.Enum("convention", kCtConventionNames, "",
                                                         {.required = true, .suggest = true}));
  } else if (s.Has("convention")) {
    s.Fail("convention", "only Ct entries have a convention (force per pi d or per d)");
  }
  // A cable entry holds for one construction: a chain's drag is not a cylinder's.
  if (entry.body == "cable") {
    entry.construction = NameOf(kCableConstructionNames, s.Enum("construction", kCableConstructionNames, "round"));
  } else if (s.Has("construction")) {
    s.Fail("construction", "only cable entries have a construction (round, studless_chain, studlink_chain)");
  }
  // A value found for one test cable holds for that cable, not for every round one.
  if (s.Has("cable_diameter_m")) {
    if (entry.body != "cable") s.Fail("cable_diameter_m", "only cable entries are for one cable");
    entry.cable_diameter_m = s.RequiredNumber("cable_diameter_m", Range::kPositive);
  }
  // Cm on which area: a chain's displaced (steel) area and the disc of its diameter differ.
  if (entry.coefficient == HandbookCoefficient::kCm) {
    entry.added_mass_area = NameOf(kAddedMassAreaNames, s.Enum("added_mass_area", kAddedMassAreaNames, "displaced"));
  } else if (s.Has("added_mass_area")) {
    s.Fail("added_mass_area", "only Cm entries have an added-mass area (displaced or diameter)");
  }
  entry.note = s.String("note", "");
  s.RejectUnused(condition);  // e.g. a value given to a correlation
  return entry;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Public functions.

double SphereDragSchillerNaumann(double reynolds) {
  return Evaluate(Correlation::kSchillerNaumann, reynolds);
}
double SphereDragCliftGauvin(double reynolds) { return Evaluate(Correlation::kCliftGauvin, reynolds); }
double SphereDragMorrison(double reynolds) { return Evaluate(Correlation::kMorrison, reynolds); }
double CylinderNormalDragWhite(double reynolds) { return Evaluate(Correlation::kWhiteCylinder, reynolds); }

const char* HandbookCoefficientName(HandbookCoefficient c) {
  switch (c) {
    case HandbookCoefficient::kCn:
      return "Cn";
    case HandbookCoefficient::kCt:
      return "Ct";
    case HandbookCoefficient::kCm:
      return "Cm";
    case HandbookCoefficient::kCD:
      return "CD";
    case HandbookCoefficient::kCLm:
      return "CLm";
  }
  return "?";
}

Handbook ReadHandbook(const std::string& path) {
  const std::string text = ReadInputFile(path, "handbook file");
  if (IsBlank(text)) throw InputError(path + ":1:1: empty handbook file");
  const toml::table root = ParseToml(text, path);
  RejectUnknownTables(path, root, {"water", "entry"});

  Handbook handbook;
  handbook.path = path;
  ReadWater(path, root, &handbook);

  const toml::node* entries = root.get("entry");
  if (entries == nullptr) throw InputError(path + ":1:1: no [[entry]]: a handbook needs at least one entry");
  const toml::array* array = entries->as_array();
  if (array == nullptr || !array->is_array_of_tables() || array->empty()) {
    throw InputError(Position(path, entries->source().begin) + ": entry = " + Render(*entries) +
                     ": must be an array of tables, [[entry]]");
  }
  std::map<std::string, std::string> first_position;  // id -> where it was given
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::table& table = *(*array)[i].as_table();
    HandbookEntry entry = ReadEntry(path, table, i);
    const TomlSection s(path, "entry[" + std::to_string(i) + "]", &table, kEntryKeys);  // for the place of id
    if (const auto it = first_position.find(entry.id); it != first_position.end()) {
      s.Fail("id", "duplicate id (first at " + it->second + ")");
    }
    first_position.emplace(entry.id, s.At("id"));
    handbook.entries.push_back(std::move(entry));
  }
  return handbook;
}

HandbookValue EvaluateEntry(const HandbookEntry& entry, double reynolds) {
  HandbookValue result;
  result.entry = &entry;
  result.reynolds = reynolds;
  if (entry.kind == "constant") {
    result.value = entry.value;  // independent of Re
  } else if (entry.kind == "range") {
    result.value = 0.5 * (entry.low + entry.high);
  } else if (entry.kind == "correlation") {
    const std::optional<Correlation> correlation = FindCorrelation(entry.correlation);
    if (!correlation) {
      throw InputError("handbook entry '" + entry.id + "': unknown correlation \"" + entry.correlation +
                       "\"");
    }
    if (!std::isfinite(reynolds) || !(reynolds > 0)) {
      throw InputError("handbook entry '" + entry.id + "': Re = " + FormatDouble(reynolds) +
                       ": the Reynolds number must be a finite positive number");
    }
    // Outside its range a correlation is read at the nearer end, and the value says so.
    const double clamped = std::clamp(reynolds, entry.re_min, std::max(entry.re_min, entry.re_max));
    result.outside_range = clamped != reynolds;
    result.value = Evaluate(*correlation, clamped);
  } else {
    throw InputError("handbook entry '" + entry.id + "': unknown kind \"" + entry.kind + "\"");
  }
  return result;
}

std::vector<const HandbookEntry*> EntriesFor(const Handbook& handbook, HandbookCoefficient coefficient) {
  std::vector<const HandbookEntry*> found;
  for (const HandbookEntry& entry : handbook.entries) {
    if (entry.coefficient == coefficient) found.push_back(&entry);
  }
  return found;
}

}  // namespace cablefit
