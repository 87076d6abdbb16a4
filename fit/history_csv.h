// Measured histories from CSV files (docs/experiment-format.md, "History CSV files"):
// one time column and one value column, converted to SI.
//
// Two forms are read:
//   - named columns whose header carries the unit as its suffix after the last quantity
//     word: time_s, t_s, top_tension_N, top_tension_lbf, sphere_vy_m_s, load_vz_mps, ...
//   - the headerless two-column export of WebPlotDigitizer ("x,y" numbers on every
//     line), whose units the caller must give.
// A UTF-8 byte-order mark and CRLF line endings are accepted; blank lines and lines
// starting with '#' are skipped. Every mistake is an InputError naming the CSV file, the
// line and (where one applies) the character column and the column header:
//   data/x.csv:17:1: time_s = 1.234: time steps backwards at line 17: ...
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cablefit {

// What a unit measures.
enum class Dimension { kTime, kForce, kLength, kSpeed };

struct Unit {
  std::string spelling;  // as written: "lbf", "m_s", "m/s", "mps"
  Dimension dimension = Dimension::kTime;
  double to_si = 1.0;  // SI value = to_si * value in this unit
};

// The units understood, by dimension:
//   time   s, ms
//   force  N, kN, lbf (4.4482216152605 N), kgf (9.80665 N)
//   length m, mm, cm, ft (0.3048 m), in (0.0254 m)
//   speed  m_s, m/s, mps (MoorDyn's m/s), ft_s, ft/s
// Case-sensitive. nullopt for anything else.
std::optional<Unit> ParseUnit(std::string_view spelling);

// The unit a column header ends with, after its last quantity word: "top_tension_lbf" ->
// lbf, "sphere_vy_m_s" -> m_s, "t_s" -> s. nullopt if the header carries no known unit.
std::optional<Unit> HeaderUnit(std::string_view header);

const char* DimensionName(Dimension d);  // "time", "force", "length", "speed"
const char* SiUnitName(Dimension d);     // "s", "N", "m", "m/s"
std::string UnitList(Dimension d);       // "N, kN, lbf, kgf"

struct HistoryCsvOptions {
  // Headerless (WebPlotDigitizer) form: two numbers per line, time then value; both units
  // must be given. Otherwise the first line is a header naming the columns.
  bool headerless = false;
  std::string time_column = "time_s";  // named form
  std::string value_column;            // named form, e.g. "top_tension_N"
  // Units. Headerless: required. Named: optional; if the header carries a unit they must
  // agree with it (a check), if it carries none they supply it.
  std::optional<Unit> time_unit;
  std::optional<Unit> value_unit;
  // If set, the value unit must measure this (a tension in newtons, not metres).
  std::optional<Dimension> value_dimension;
  // Times that step backwards: false, an error; true, the samples are sorted by time and
  // a warning is recorded. Equal times are an error either way.
  bool sort = false;
  // The cell separator: ',', ';' or '\t'; not given: detected from the first line that is
  // not a comment (',' if it has one, else ';' if it has one, else a tab if it has one,
  // else ','), as a European spreadsheet writes ';' with decimal commas.
  std::optional<char> delimiter;
  // The decimal mark: '.' or ','; not given: '.' with a ',' delimiter, and either with
  // ';' or tab (a cell "0,35" is 0.35 there). ',' with a ',' delimiter is an error.
  std::optional<char> decimal;
  // Appended to every message: who asked for the file, e.g.
  // " (history 'top tension' of data/experiments/x.toml:12:1)".
  std::string context;
};

struct HistoryCsv {
  std::string path;
  std::vector<double> time_s;  // strictly increasing, seconds
  std::vector<double> value;   // SI units of value_unit's dimension
  std::vector<unsigned> line;  // the CSV line of each sample (1-based, after sorting)
  Unit time_unit;              // as read from the header or given
  Unit value_unit;
  char delimiter = ',';        // as given or detected
  bool decimal_comma = false;  // whether "0,35" was read as 0.35
  std::vector<std::string> warnings;  // "time steps backwards at line 17 ...; sorted"
};

// Reads the history at `path`. Throws InputError: a missing file, a directory, an empty
// file, a header without data rows, a missing column (the message lists the available
// ones), a malformed number, NaN or inf, a row with too few or too many cells, an unknown
// or unfitting unit, equal times, times stepping backwards (unless options.sort).
HistoryCsv ReadHistoryCsv(const std::string& path, const HistoryCsvOptions& options);

// Same, from the text of a CSV file held in memory (the fuzz target fuzz/fuzz_history_csv.cc
// reads this way); `source_name` stands for the path in messages and HistoryCsv::path.
HistoryCsv ParseHistoryCsvText(const std::string& text, const std::string& source_name,
                               const HistoryCsvOptions& options);

}  // namespace cablefit
