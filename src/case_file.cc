// Reads a TOML case file (docs/case-format.md) into a validated CaseSpec.
//
// The reader is strict by design (docs/style.md, habit 6): an unknown key, a key that the
// chosen kind does not use, a value of the wrong type, NaN/inf or an out-of-range number is
// an InputError, never a warning or a silent default. Every message has the form
//   <file>:<line>:<column>: <table>.<key> = <value>: <what is wrong>
// so that an editor can jump to it. Tabulated schedules may come from a CSV file
// (fast-cpp-csv-parser); its errors name the CSV file and line as well. Each number's
// range and the numerics' limits are src/case_checks.h's, the rules every producer of a
// spec applies; this file applies them at the key's line.
#include "src/case_file.h"

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#define CSV_IO_NO_THREAD  // the tables are tiny; no reader thread
// csv.h copies file names with strncpy into a fixed buffer, which GCC flags; the
// truncation is its documented behaviour, not ours to fix in a system header.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-truncation"
#include <libfccp/csv.h>
#pragma GCC diagnostic pop
#include <toml++/toml.h>

#include "src/case_checks.h"
#include "src/collocation.h"
#include "src/enum_names.h"
#include "src/error.h"
#include "src/input_limits.h"
#include "src/sha256.h"
#include "src/spectral_mesh.h"
#include "src/toml_section.h"

namespace cablefit {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Range = TomlSection::Range;

// A number of the case file, in the range src/case_checks.h gives its key.
double Required(const TomlSection& s, std::string_view key, const std::string& condition = "") {
  return s.RequiredNumber(key, CaseNumberRange(s.Label(key)), condition);
}
double Optional(const TomlSection& s, std::string_view key, double fallback) {
  return s.OptionalNumber(key, CaseNumberRange(s.Label(key)), fallback);
}

// Where the case file is: its name for messages, its directory for CSV paths.
struct Context {
  std::string file;                 // as given: used in every message
  std::filesystem::path directory;  // anchors relative CSV paths
  std::vector<InputDigest>* inputs; // every CSV table read is added, with its digest
};

// ---------------------------------------------------------------------------------------
// Tabulated schedules: inline arrays or a CSV file.

struct Table {
  std::vector<double> time_s;
  std::vector<std::vector<double>> columns;  // one per value column
};

template <std::size_t kColumns>
using CsvReader = io::CSVReader<kColumns, io::trim_chars<' ', '\t'>, io::no_quote_escape<','>,
                                io::throw_on_overflow, io::single_line_comment<'#'>>;

template <std::size_t kColumns, typename... Names>
Table ReadCsvTable(const TomlSection& section, std::string_view key, const Context& context,
                   Names... names) {
  const std::string relative = section.String(key, "");
  if (relative.empty()) section.Fail(key, "must name a CSV file");
  const std::filesystem::path path = context.directory / relative;
  const std::string shown = path.lexically_normal().string();
  switch (const FileCheck check = CheckInputFile(path, kMaxCsvFileBytes); check.problem) {
    case FileProblem::kDirectory: section.Fail(key, shown + " is a directory");
    case FileProblem::kMissing: section.Fail(key, "no such file " + shown);
    case FileProblem::kTooLarge:
      section.Fail(key, shown + " has " + std::to_string(check.bytes) + " bytes, more than the " +
                            std::to_string(kMaxCsvFileBytes >> 20) + " MiB a table may have");
    case FileProblem::kNone: break;
  }

  // Cells are read as text and converted with std::from_chars: the CSV library's own
  // float parser is not correctly rounded (it reads "0.35" one ulp off).
  const std::string origin = " (table of " + section.Label(key) + " in " + context.file + ")";
  const std::array<std::string_view, kColumns> column_names = {names...};
  auto fail_cell = [&](unsigned line, std::size_t c, const std::string& value,
                       const std::string& what) {
    throw InputError(shown + ":" + std::to_string(line) + ": " + std::string(column_names[c]) +
                     " = " + Excerpt(value) + ": " + what + origin);
  };
  Table table;
  table.columns.resize(kColumns - 1);
  try {
    CsvReader<kColumns> reader(shown);
    reader.read_header(io::ignore_no_column, names...);
    std::array<std::string, kColumns> cells;
    while (std::apply([&reader](auto&... v) { return reader.read_row(v...); }, cells)) {
      const unsigned line = reader.get_file_line();
      std::array<double, kColumns> row{};
      for (std::size_t c = 0; c < kColumns; ++c) {
        const std::string& cell = cells[c];
        const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), row[c]);
        if (ec != std::errc() || end != cell.data() + cell.size() || cell.empty()) {
          fail_cell(line, c, "\"" + cell + "\"", "must be a number");
        }
        if (!std::isfinite(row[c])) fail_cell(line, c, cell, "must be a finite number");
      }
      if (!table.time_s.empty() && !(row[0] > table.time_s.back())) {
        fail_cell(line, 0, cells[0],
                  "times must be strictly increasing (previous " +
                      FormatDouble(table.time_s.back()) + ")");
      }
      table.time_s.push_back(row[0]);
      for (std::size_t c = 1; c < kColumns; ++c) table.columns[c - 1].push_back(row[c]);
    }
  } catch (const io::error::base& error) {
    section.Fail(key, error.what());
  }
  if (table.time_s.size() < 2) {
    section.Fail(key, shown + " has " + std::to_string(table.time_s.size()) +
                          " data rows; a table needs at least 2");
  }
  if (context.inputs != nullptr) context.inputs->push_back({"table", shown, Sha256File(path.string())});
  return table;
}

// Inline table: `time_key` and `value_keys` are arrays of equal length >= 2.
Table ReadInlineTable(const TomlSection& section, std::string_view time_key,
                      std::initializer_list<std::string_view> value_keys,
                      const std::string& condition) {
  Table table;
  if (!section.Has(time_key)) section.FailMissing(time_key, condition);
  table.time_s = section.Numbers(time_key, Range::kFinite);
  if (table.time_s.size() < 2) {
    section.Fail(time_key, "a table needs at least 2 points, not " +
                               std::to_string(table.time_s.size()));
  }
  for (std::size_t i = 1; i < table.time_s.size(); ++i) {
    if (!(table.time_s[i] > table.time_s[i - 1])) {
      section.FailElement(time_key, i,
                          "times must be strictly increasing (previous " +
                              FormatDouble(table.time_s[i - 1]) + ")");
    }
  }
  for (std::string_view key : value_keys) {
    if (!section.Has(key)) section.FailMissing(key, condition);
    std::vector<double> values = section.Numbers(key, Range::kFinite);
    if (values.size() != table.time_s.size()) {
      section.Fail(key, "has " + std::to_string(values.size()) + " values but " +
                            section.Label(time_key) + " has " +
                            std::to_string(table.time_s.size()));
    }
    table.columns.push_back(std::move(values));
  }
  return table;
}

// Either the inline arrays or `table_csv`, never both.
template <std::size_t kColumns, typename... Names>
Table ReadScheduleTable(const TomlSection& section, const Context& context,
                        const std::string& condition,
                        std::initializer_list<std::string_view> value_keys, Names... csv_names) {
  if (section.Has("table_csv")) {
    if (section.Has("table_time_s")) {
      section.Fail("table_csv", "give either table_csv or the table_* arrays, not both");
    }
    return ReadCsvTable<kColumns>(section, "table_csv", context, csv_names...);
  }
  if (!section.Has("table_time_s")) {
    section.FailMissing("table_time_s", "(or " + section.Label("table_csv") + ") " + condition);
  }
  return ReadInlineTable(section, "table_time_s", value_keys, condition);
}

// ---------------------------------------------------------------------------------------
// The sections, in the order their values are needed (water before sphere).

std::string Stem(const std::string& source_name) {
  const std::string stem = std::filesystem::path(source_name).stem().string();
  return stem.empty() ? source_name : stem;
}

void ReadCase(const Context& context, const toml::table& root, CaseSpec* spec) {
  const TomlSection s = OpenSection(context.file, root, "case", false, {"name", "description"});
  spec->name = s.String("name", Stem(context.file));
  if (spec->name.empty()) s.Fail("name", "must not be empty");
  spec->description = s.String("description", "");
}

void ReadWater(const Context& context, const toml::table& root, WaterSpec* water) {
  const TomlSection s = OpenSection(context.file, root, "water", false,
                   {"density_kg_m3", "gravity_m_s2", "current_m_s", "surface_y_m"});
  water->density_kg_m3 = Optional(s, "density_kg_m3", 1000.0);
  water->gravity_m_s2 = Optional(s, "gravity_m_s2", 9.81);
  water->current_m_s = s.Pair("current_m_s", {0.0, 0.0});
  water->surface_y_m = Optional(s, "surface_y_m", kNotGiven);
}

void ReadSeabed(const Context& context, const toml::table& root, SeabedSpec* seabed) {
  if (root.get("seabed") == nullptr) return;
  const TomlSection s = OpenSection(context.file, root, "seabed", true,
                                    {"y_m", "stiffness_Pa_per_m", "damping_ratio", "friction",
                                     "friction_velocity_m_s", "smoothing_m"});
  seabed->present = true;
  seabed->y_m = Required(s, "y_m");
  seabed->stiffness_Pa_per_m = Optional(s, "stiffness_Pa_per_m", 3e9);
  seabed->damping_ratio = Optional(s, "damping_ratio", 1.0);
  seabed->friction = Optional(s, "friction", 0.0);
  seabed->friction_velocity_m_s = Optional(s, "friction_velocity_m_s", 0.01);
  seabed->smoothing_m = Optional(s, "smoothing_m", kNotGiven);
}

void ReadCable(const Context& context, const toml::table& root, const WaterSpec& water, CableSpec* cable) {
  const TomlSection s = OpenSection(context.file, root, "cable", true,
                   {"diameter_m", "mass_per_length_kg_m", "saturated_fibre_density_kg_m3", "EA_N",
                    "Cn", "Ct", "Ct_convention", "Cm", "displaced_area_m2", "weight_in_water_N_m",
                    "added_mass_area", "thinning", "construction"});
  cable->diameter_m = Required(s, "diameter_m");
  cable->mass_per_length_kg_m = Required(s, "mass_per_length_kg_m");
  cable->saturated_fibre_density_kg_m3 =
      Optional(s, "saturated_fibre_density_kg_m3", kNotGiven);
  if (IsGiven(cable->saturated_fibre_density_kg_m3)) {
    // The fibres must fit in the cable's envelope for the saturated mass to make sense.
    const double area = kPi * cable->diameter_m * cable->diameter_m / 4.0;
    const double fibre_area = cable->mass_per_length_kg_m / cable->saturated_fibre_density_kg_m3;
    if (fibre_area > area) {
      s.Fail("saturated_fibre_density_kg_m3",
             "the fibres (" + FormatDouble(fibre_area) + " m^2 per metre) would not fit in the " +
                 "cable's cross-section (" + FormatDouble(area) + " m^2)");
    }
  }
  cable->EA_N = Required(s, "EA_N");
  cable->Cn = Required(s, "Cn");
  const double ct = Required(s, "Ct");
  cable->ct_convention_in_file = s.Enum("Ct_convention", kCtConventionNames, "surface_area");
  // CaseSpec keeps the surface-area convention, 1/2 rho Ct pi d |u_t| u_t.
  cable->Ct = cable->ct_convention_in_file == CtConvention::kDiameter ? ct / kPi : ct;
  cable->Cm = Required(s, "Cm");
  // A cross-section whose displaced area is not the disc of its diameter (a chain,
  // mooring.md §3): the area itself, or the weight in water it gives.
  if (s.Has("displaced_area_m2") && s.Has("weight_in_water_N_m"))
    s.Fail("weight_in_water_N_m", "give either cable.displaced_area_m2 or cable.weight_in_water_N_m, not both");
  if (s.Has("displaced_area_m2") && IsGiven(cable->saturated_fibre_density_kg_m3))
    s.Fail("displaced_area_m2", "a saturated braid displaces its envelope, the disc of diameter_m: "
                                "give cable.displaced_area_m2 or cable.saturated_fibre_density_kg_m3, not both");
  if (s.Has("displaced_area_m2")) {
    cable->displaced_area_m2 = Required(s, "displaced_area_m2");
  } else if (s.Has("weight_in_water_N_m")) {
    if (IsGiven(cable->saturated_fibre_density_kg_m3))
      s.Fail("weight_in_water_N_m", "give cable.weight_in_water_N_m or cable.saturated_fibre_density_kg_m3, not both");
    const double w = Required(s, "weight_in_water_N_m");
    // (m - rho A_b) g = w; the water's density and g are read before the cable.
    const double area = (cable->mass_per_length_kg_m - w / water.gravity_m_s2) / water.density_kg_m3;
    if (!(area > 0))
      s.Fail("weight_in_water_N_m", "is at least the weight in air, " +
                                        FormatNumber(cable->mass_per_length_kg_m * water.gravity_m_s2) +
                                        " N/m: the line would displace no water");
    cable->displaced_area_m2 = area;
  }
  cable->added_mass_area = s.Enum("added_mass_area", kAddedMassAreaNames, "displaced");
  cable->thinning = s.Enum<Thinning>("thinning", {{"poisson", Thinning::kPoisson}, {"none", Thinning::kNone}},
                                     "poisson");
  cable->construction = s.Enum("construction", kCableConstructionNames, "round");
}

void ReadSphere(const Context& context, const toml::table& root, const WaterSpec& water,
                SphereSpec* sphere) {
  const TomlSection s = OpenSection(context.file, root, "sphere", true,
                   {"diameter_m", "mass_kg", "weight_in_water_N", "CD", "CLm"});
  sphere->diameter_m = Required(s, "diameter_m");
  const double radius = sphere->diameter_m / 2.0;
  const double displaced_kg = water.density_kg_m3 * 4.0 / 3.0 * kPi * radius * radius * radius;
  if (!std::isfinite(displaced_kg)) {  // finite inputs whose product overflows: 1e200 m
    s.Fail("diameter_m", "displaces " + FormatDouble(displaced_kg) + " kg of water (at " +
                             FormatDouble(water.density_kg_m3) +
                             " kg/m^3): out of the range of a double");
  }
  const double g = water.gravity_m_s2;
  if (s.Has("mass_kg") && s.Has("weight_in_water_N")) {
    s.Fail("weight_in_water_N", "give either sphere.mass_kg or sphere.weight_in_water_N, not both");
  }
  if (s.Has("mass_kg")) {
    sphere->mass_kg = Required(s, "mass_kg");
    sphere->weight_in_water_N = (sphere->mass_kg - displaced_kg) * g;
  } else if (s.Has("weight_in_water_N")) {
    sphere->weight_in_water_N = Required(s, "weight_in_water_N");
    sphere->mass_kg = sphere->weight_in_water_N / g + displaced_kg;
    if (!(sphere->mass_kg > 0)) {
      s.Fail("weight_in_water_N", "gives a mass in air of " + FormatDouble(sphere->mass_kg) +
                                      " kg (W/g + rho Vs); a buoy cannot be lighter than " +
                                      FormatDouble(-displaced_kg * g) + " N in water");
    }
  } else {
    s.FailMissing("mass_kg", "(or sphere.weight_in_water_N)");
  }
  if (!std::isfinite(sphere->mass_kg) || !std::isfinite(sphere->weight_in_water_N)) {
    s.Fail(s.Has("mass_kg") ? "mass_kg" : "weight_in_water_N",
           "gives a mass in air of " + FormatDouble(sphere->mass_kg) +
               " kg and a weight in water of " + FormatDouble(sphere->weight_in_water_N) +
               " N (at g = " + FormatDouble(g) + " m/s^2): out of the range of a double");
  }
  sphere->CD = Required(s, "CD");
  sphere->CLm = Required(s, "CLm");
}

// The s = 0 end: [sphere] (a body) or [anchor] (a fixed point), exactly one of them.
void ReadEnd0(const Context& context, const toml::table& root, CaseSpec* spec) {
  const toml::node* sphere = root.get("sphere");
  const toml::node* anchor = root.get("anchor");
  if (sphere != nullptr && anchor != nullptr) {
    throw InputError(Position(context.file, anchor->source().begin) +
                     ": [anchor] and [sphere] both given: the s = 0 end is one or the other");
  }
  if (anchor == nullptr) {
    spec->end0 = EndKind::kSphere;
    ReadSphere(context, root, spec->water, &spec->sphere);
    return;
  }
  spec->end0 = EndKind::kAnchor;
  const TomlSection s = OpenSection(context.file, root, "anchor", true, {"position_m"});
  if (!s.Has("position_m")) s.FailMissing("position_m", "(the anchor's fixed point [x, y] in m)");
  spec->anchor.position_m = s.Pair("position_m", {kNotGiven, kNotGiven});
}

// "<file>:<line>:<col>: <table>.<key>" of the key that sets a winch's or top's motion: its
// table, else its kind, else the table's header.
std::string MotionSourceKey(const TomlSection& s) {
  for (std::string_view key : {"table_csv", "table_time_s", "kind"})
    if (s.Has(key)) return s.At(key) + ": " + s.Label(key);
  return s.Here() + ": " + s.Label("kind");
}

void ReadWinch(const Context& context, const toml::table& root, WinchSpec* winch) {
  const TomlSection s = OpenSection(context.file, root, "winch", true,
                   {"initial_length_m", "length_reference", "speed_reference", "kind", "speed_m_s",
                    "start_s", "rise_time_s", "shape", "table_time_s", "table_speed_m_s",
                    "table_csv"});
  winch->initial_length_m = Required(s, "initial_length_m");
  const std::initializer_list<std::pair<std::string_view, LengthReference>> references = {
      {"unstretched", LengthReference::kUnstretched}, {"stretched", LengthReference::kStretched}};
  winch->length_reference = s.Enum<LengthReference>("length_reference", references, "unstretched");
  std::string kind;
  winch->kind = s.Enum<WinchKind>(
      "kind", {{"fixed", WinchKind::kFixed}, {"ramp", WinchKind::kRamp}, {"table", WinchKind::kTable}},
      "fixed", {.chosen = &kind});
  const std::string condition = "for winch.kind = \"" + kind + "\"";
  // Accepted for every kind: it states a convention of the winch, like length_reference.
  winch->speed_reference = s.Enum<LengthReference>("speed_reference", references, "unstretched");
  if (winch->kind == WinchKind::kRamp) {
    winch->speed_m_s = Required(s, "speed_m_s", condition);
    winch->start_s = Optional(s, "start_s", 0.0);
    winch->rise_time_s = Required(s, "rise_time_s", condition);
    winch->shape = s.Enum("shape", kRampShapeNames, "cosine");
  } else if (winch->kind == WinchKind::kTable) {
    Table table = ReadScheduleTable<2>(s, context, condition, {"table_speed_m_s"}, "time_s",
                                       "speed_m_s");
    // Before the first sample the winch is at rest, so a late table must start from rest.
    if (table.time_s[0] > 0 && table.columns[0][0] != 0) {
      const std::string what = "the first speed must be 0 when the table starts after t = 0 (" +
                               FormatDouble(table.time_s[0]) + " s)";
      if (s.Has("table_csv")) s.Fail("table_csv", what);
      s.FailElement("table_speed_m_s", 0, what);
    }
    winch->table_time_s = std::move(table.time_s);
    winch->table_speed_m_s = std::move(table.columns[0]);
  }
  winch->source_key = MotionSourceKey(s);
  s.RejectUnused("when winch.kind = \"" + kind + "\"");
}

void ReadTop(const Context& context, const toml::table& root, TopMotionSpec* top) {
  const TomlSection s = OpenSection(context.file, root, "top", false,
                   {"kind", "position_m", "amplitude_m", "period_s", "phase_deg", "ramp_s", "start_s",
                    "velocity_m_s", "rise_time_s", "shape", "table_time_s", "table_x_m", "table_y_m", "table_csv"});
  std::string kind;
  top->kind = s.Enum<TopMotionKind>("kind",
                                    {{"fixed", TopMotionKind::kFixed},
                                     {"harmonic", TopMotionKind::kHarmonic},
                                     {"ramp", TopMotionKind::kRamp},
                                     {"table", TopMotionKind::kTable}},
                                    "fixed", {.chosen = &kind});
  const std::string condition = "for top.kind = \"" + kind + "\"";
  if (top->kind != TopMotionKind::kTable) top->position_m = s.Pair("position_m", {0.0, 0.0});
  if (top->kind == TopMotionKind::kHarmonic) {
    if (!s.Has("amplitude_m")) s.FailMissing("amplitude_m", condition);
    top->amplitude_m = s.Pair("amplitude_m", {0.0, 0.0});
    top->period_s = Required(s, "period_s", condition);
    top->ramp_s = Optional(s, "ramp_s", 0.0);
    // One phase for both axes, or [x, y] (a circle: [90, 180] is x = cos, y = -sin).
    const toml::node* phase = s.Node("phase_deg");
    Vec2 phase_deg = {0.0, 0.0};
    if (phase != nullptr && phase->is_array()) {
      phase_deg = s.Pair("phase_deg", {0.0, 0.0});
    } else {
      const double both = Optional(s, "phase_deg", 0.0);
      phase_deg = {both, both};
    }
    // Without a ramp U(t) must be continuous at start_s, where the motion takes over from rest.
    for (double p : phase_deg)
      if (top->ramp_s == 0.0 && p != 0.0 && p != 180.0)
        s.Fail("phase_deg", "must be 0 or 180 so that the motion starts from its mean position (or give "
                            "top.ramp_s, which starts any phase smoothly)");
    top->phase_rad = {phase_deg[0] * kPi / 180.0, phase_deg[1] * kPi / 180.0};
    top->start_s = Optional(s, "start_s", 0.0);
  } else if (top->kind == TopMotionKind::kRamp) {
    // A tow from rest at position_m: the velocity rises to velocity_m_s as the winch's does.
    if (!s.Has("velocity_m_s")) s.FailMissing("velocity_m_s", condition);
    top->velocity_m_s = s.Pair("velocity_m_s", {0.0, 0.0});
    top->rise_time_s = Required(s, "rise_time_s", condition);
    top->start_s = Optional(s, "start_s", 0.0);
    top->shape = s.Enum("shape", kRampShapeNames, "cosine");
  } else if (top->kind == TopMotionKind::kTable) {
    Table table = ReadScheduleTable<3>(s, context, condition, {"table_x_m", "table_y_m"},
                                       "time_s", "x_m", "y_m");
    top->table_time_s = std::move(table.time_s);
    top->table_x_m = std::move(table.columns[0]);
    top->table_y_m = std::move(table.columns[1]);
    top->position_m = {top->table_x_m[0], top->table_y_m[0]};  // at rest before the table
  }
  top->source_key = MotionSourceKey(s);
  s.RejectUnused("when top.kind = \"" + kind + "\"");
}

void ReadInitial(const Context& context, const toml::table& root, const Vec2& top_position,
                 const CaseSpec& spec, InitialSpec* initial) {
  const TomlSection s = OpenSection(context.file, root, "initial", false,
                   {"kind", "sphere_position_m", "sphere_x_m", "tension_N"});
  std::string kind;
  initial->kind = s.Enum("kind", kInitialKindNames, "static", {.chosen = &kind});
  const std::string condition = "for initial.kind = \"" + kind + "\"";
  if (spec.end0 == EndKind::kAnchor) {
    // The anchor fixes the end: a static line hangs from it, a straight one runs to it.
    if (initial->kind == InitialKind::kPinnedStatic || initial->kind == InitialKind::kHeldStatic)
      s.Fail("kind", "needs a sphere at s = 0, but this case has an [anchor] (use \"static\" or \"straight\")");
    if (spec.anchor.position_m == top_position)
      throw InputError(context.file + ": anchor.position_m coincides with the top's initial position");
    s.RejectUnused("with an [anchor] (its position_m fixes the end; the stretch follows from the distance)");
    return;
  }
  if (initial->kind == InitialKind::kPinnedStatic || initial->kind == InitialKind::kStraight) {
    if (!s.Has("sphere_position_m")) s.FailMissing("sphere_position_m", condition);
    initial->sphere_position_m = s.Pair("sphere_position_m", {kNotGiven, kNotGiven});
    if (initial->sphere_position_m == top_position) {
      s.Fail("sphere_position_m", "coincides with the top's initial position");
    }
  }
  if (initial->kind == InitialKind::kHeldStatic) {
    initial->sphere_x_m = Required(s, "sphere_x_m", condition);
  }
  if (initial->kind == InitialKind::kStraight) {
    initial->tension_N = Optional(s, "tension_N", kNotGiven);
  }
  s.RejectUnused("when initial.kind = \"" + kind + "\"");
}

void ReadModel(const Context& context, const toml::table& root, ModelOptions* model) {
  const TomlSection s = OpenSection(context.file, root, "model", false,
                   {"law", "compression", "smooth_strain_scale", "axial_damping_Ns",
                    "axial_damping_when_slack", "rotation_term", "sphere_node"});
  model->law = s.Enum<ConstitutiveLaw>(
      "law", {{"P", ConstitutiveLaw::kPaper}, {"L", ConstitutiveLaw::kLinear}}, "P");
  std::string compression;
  model->compression = s.Enum<Compression>("compression",
                                           {{"smooth", Compression::kSmooth},
                                            {"zero", Compression::kZero},
                                            {"allow", Compression::kAllow}},
                                           "smooth", {.chosen = &compression});
  if (model->compression == Compression::kSmooth) {
    model->smooth_strain_scale =
        Optional(s, "smooth_strain_scale", model->smooth_strain_scale);
  }
  model->axial_damping_Ns = Optional(s, "axial_damping_Ns", 0.0);
  model->axial_damping_when_slack = s.Bool("axial_damping_when_slack", false);
  model->rotation_term = s.Bool("rotation_term", true);
  model->sphere_node = s.Enum<SphereNode>(
      "sphere_node", {{"weak", SphereNode::kWeak}, {"strong", SphereNode::kStrong}}, "weak");
  s.RejectUnused("when model.compression = \"" + compression + "\"");
}

}  // namespace

void ReadMesh(const TomlSection& s, NumericsSpec* numerics) {
  // nodes = N is one element of degree N - 1; elements and degree choose the mesh.
  if (s.Has("nodes") && (s.Has("elements") || s.Has("degree")))
    s.Fail("nodes", "give either nodes (one element) or elements and degree, not both");
  // Over a case's numerics (an experiment file's [numerics]): nodes means one element again;
  // elements or degree alone keeps the other of the case's mesh.
  if (s.Has("nodes")) {
    numerics->nodes = s.Integer("nodes", kMinNodes, kMaxNodes, numerics->nodes);
    numerics->elements = 1;
    numerics->degree = 0;
  }
  if (s.Has("elements") || s.Has("degree")) {
    numerics->elements = s.Integer("elements", 1, kMaxMeshNodes - 1, numerics->elements);
    numerics->degree = s.Integer("degree", kMinNodes - 1, kMaxNodes - 1, numerics->Degree());
    numerics->nodes = numerics->elements * numerics->degree + 1;  // the total: FindNumericsProblem
  }
}

namespace {

void ReadNumericsAndOutput(const Context& context, const toml::table& root, CaseSpec* spec) {
  NumericsSpec* numerics = &spec->numerics;
  OutputSpec* output = &spec->output;
  const TomlSection s = OpenSection(context.file, root, "numerics", true,
                   {"nodes", "elements", "degree", "integrator", "duration_s", "step_s", "safety", "rtol", "atol"});
  ReadMesh(s, numerics);
  numerics->integrator = s.Enum("integrator", kIntegratorNames, "rk4");
  numerics->duration_s = Required(s, "duration_s");
  numerics->step_s = Optional(s, "step_s", kNotGiven);
  numerics->safety = Optional(s, "safety", numerics->safety);
  numerics->rtol = Optional(s, "rtol", numerics->rtol);
  numerics->atol = Optional(s, "atol", numerics->atol);

  const TomlSection o = OpenSection(context.file, root, "output", false, {"sample_interval_s"});
  output->sample_interval_s =
      Optional(o, "sample_interval_s", output->sample_interval_s);
  if (const std::optional<SpecProblem> problem = FindNumericsProblem(*spec)) {
    // The default sampling interval is not in the file: the duration is what to change.
    if (problem->keys.front() == "output.sample_interval_s" && !o.Has("sample_interval_s"))
      s.Fail("duration_s", "is shorter than the default output.sample_interval_s = " + problem->value + " s");
    FailAtKey(*problem, {&s, &o});
    throw InputError(context.file + ": " + Describe(*problem));
  }
}

}  // namespace

CaseSpec ParseCaseText(const std::string& text, const std::string& source_name) {
  if (IsBlank(text)) throw InputError(source_name + ":1:1: empty case file");
  const toml::table root = ParseToml(text, source_name);
  if (root.empty()) throw InputError(source_name + ":1:1: case file has no keys, only comments");

  CaseSpec spec;
  spec.inputs.push_back({"case", source_name, Sha256Hex(text)});
  const Context context{source_name, std::filesystem::path(source_name).parent_path(), &spec.inputs};
  RejectUnknownTables(context.file, root,
                      {"case", "cable", "sphere", "anchor", "water", "seabed", "winch", "top", "initial", "model",
                       "numerics", "output"});
  spec.source_path = source_name;
  spec.source_text = text;
  ReadCase(context, root, &spec);
  ReadWater(context, root, &spec.water);
  ReadCable(context, root, spec.water, &spec.cable);
  ReadSeabed(context, root, &spec.seabed);
  ReadEnd0(context, root, &spec);
  ReadWinch(context, root, &spec.winch);
  ReadTop(context, root, &spec.top);
  ReadInitial(context, root, spec.top.position_m, spec, &spec.initial);
  ReadModel(context, root, &spec.model);
  ReadNumericsAndOutput(context, root, &spec);
  return spec;
}

void FailAtKey(const SpecProblem& problem, std::initializer_list<const TomlSection*> sections,
               const std::string& note) {
  for (const std::string& key : problem.keys) {
    for (const TomlSection* section : sections) {
      const std::string prefix = section->Label("");
      if (key.starts_with(prefix) && section->Has(key.substr(prefix.size())))
        section->Fail(key.substr(prefix.size()), problem.message + note);
    }
  }
}

CaseSpec ReadCaseFile(const std::string& path) {
  return ParseCaseText(ReadInputFile(path, "case file"), path);
}

}  // namespace cablefit