// Reads a measured history (one time column and one value column) from a CSV file and
// converts it to SI (docs/experiment-format.md, "History CSV files").
//
// Lines come from fast-cpp-csv-parser's io::LineReader, which drops a UTF-8 byte-order
// mark and the '\r' of CRLF endings; cells are split here so that a row with too few or
// too many cells can be named, and converted with std::from_chars (the library's own
// float parser is not correctly rounded: it reads "0.35" one ulp off, src/case_file.cc).
#include "fit/history_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numeric>
#include <system_error>
#include <utility>

#define CSV_IO_NO_THREAD  // histories are small; no reader thread
// csv.h copies file names with strncpy into a fixed buffer, which GCC flags; the
// truncation is its documented behaviour, not ours to fix in a system header.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-truncation"
#include <libfccp/csv.h>
#pragma GCC diagnostic pop

#include "src/error.h"
#include "src/input_limits.h"

namespace cablefit {
namespace {

constexpr double kLbf_N = 4.4482216152605;
constexpr double kKgf_N = 9.80665;
constexpr double kFt_m = 0.3048;
constexpr double kIn_m = 0.0254;

struct KnownUnit {
  std::string_view spelling;
  Dimension dimension;
  double to_si;
};

constexpr KnownUnit kUnits[] = {
    {"s", Dimension::kTime, 1.0},       {"ms", Dimension::kTime, 1e-3},
    {"N", Dimension::kForce, 1.0},      {"kN", Dimension::kForce, 1e3},
    {"lbf", Dimension::kForce, kLbf_N}, {"kgf", Dimension::kForce, kKgf_N},
    {"m", Dimension::kLength, 1.0},     {"mm", Dimension::kLength, 1e-3},
    {"cm", Dimension::kLength, 1e-2},   {"ft", Dimension::kLength, kFt_m},
    {"in", Dimension::kLength, kIn_m},  {"m_s", Dimension::kSpeed, 1.0},
    {"m/s", Dimension::kSpeed, 1.0},    {"mps", Dimension::kSpeed, 1.0},
    {"ft_s", Dimension::kSpeed, kFt_m}, {"ft/s", Dimension::kSpeed, kFt_m},
};

// One cell of a line: its text (trimmed, quotes removed) and its 1-based character column.
struct Cell {
  std::string text;
  unsigned column;
};

std::vector<Cell> SplitCells(std::string_view line, char delimiter) {
  std::vector<Cell> cells;
  std::size_t begin = 0;
  const bool tab = delimiter == '\t';
  while (true) {
    const std::size_t comma = line.find(delimiter, begin);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    std::size_t first = begin;
    std::size_t last = end;
    while (first < last && (line[first] == ' ' || (!tab && line[first] == '\t'))) ++first;
    while (last > first && (line[last - 1] == ' ' || (!tab && line[last - 1] == '\t'))) --last;
    std::string_view text = line.substr(first, last - first);
    if (text.size() >= 2 && text.front() == '"' && text.back() == '"') {
      text = text.substr(1, text.size() - 2);
    }
    cells.push_back({std::string(text), static_cast<unsigned>(first + 1)});
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  return cells;
}

bool IsSkipped(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t");
  return first == std::string_view::npos || line[first] == '#';
}

// The separator of a file whose first line is `line` (HistoryCsvOptions::delimiter).
char DetectDelimiter(std::string_view line) {
  for (char c : {',', ';', '\t'})
    if (line.find(c) != std::string_view::npos) return c;
  return ',';
}

const char* DelimiterName(char c) { return c == ',' ? "','" : c == ';' ? "';'" : "a tab"; }

// Parses a number cell; "" if it is fine, else what is wrong. decimal_comma: a ',' is the
// decimal mark (as '.' is).
std::string ParseNumber(const std::string& text, double* value, bool decimal_comma = false) {
  std::string dotted;  // a copy only where a decimal comma is to be read
  if (decimal_comma && text.find(',') != std::string::npos) {
    dotted = text;
    std::replace(dotted.begin(), dotted.end(), ',', '.');
  }
  std::string_view digits(dotted.empty() ? text : dotted);
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  if (digits.empty()) return "must be a number, not an empty cell";
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), *value);
  if (ec == std::errc::result_out_of_range) return "is out of the range of a double";
  if (ec != std::errc() || end != digits.data() + digits.size()) return "must be a number";
  if (!std::isfinite(*value)) return "must be a finite number";
  return "";
}

// Looks like a data line (every cell a number): a headerless file read as a named one.
bool AllNumbers(const std::vector<Cell>& cells, bool decimal_comma) {
  return std::all_of(cells.begin(), cells.end(), [&](const Cell& cell) {
    double x;
    return ParseNumber(cell.text, &x, decimal_comma).empty();
  });
}

class Reader {
 public:
  // `text`: the file's contents if already in memory (ParseHistoryCsvText); else the file
  // at `path` is read.
  Reader(const std::string& path, const HistoryCsvOptions& options,
         const std::string* text = nullptr)
      : path_(path), options_(options), text_(text) {}

  HistoryCsv Read() {
    if (text_ == nullptr) CheckFile();
    CheckUnits();
    result_.path = path_;
    try {
      const std::unique_ptr<io::LineReader> lines =
          text_ ? std::make_unique<io::LineReader>(path_, text_->data(),
                                                   text_->data() + text_->size())
                : std::make_unique<io::LineReader>(path_);
      while (char* raw = lines->next_line()) {
        const unsigned line = lines->get_file_line();
        const std::string_view text(raw);
        if (IsSkipped(text)) continue;
        if (content_lines_++ == 0) SettleDialect(line, text);
        if (!options_.headerless && !have_header_) {
          ReadHeader(line, SplitCells(text, result_.delimiter));
        } else {
          ReadRow(line, SplitCells(text, result_.delimiter));
        }
      }
    } catch (const io::error::line_length_limit_exceeded& error) {
      throw InputError(path_ + ":" + std::to_string(error.file_line) +
                       ": line longer than 16777215 bytes, the most a CSV line may have" +
                       options_.context);
    } catch (const io::error::base& error) {
      throw InputError(path_ + ": cannot read history CSV: " + error.what() + options_.context);
    }
    if (content_lines_ == 0) {
      throw InputError(path_ + ":1: empty history CSV: no header and no data rows" +
                       options_.context);
    }
    if (result_.time_s.empty()) {
      throw InputError(path_ + ":" + std::to_string(header_line_) +
                       ": history CSV has a header but no data rows" + options_.context);
    }
    if (options_.headerless) {
      result_.time_unit = *options_.time_unit;
      result_.value_unit = *options_.value_unit;
    }
    Order();
    return std::move(result_);
  }

 private:
  [[noreturn]] void Fail(unsigned line, unsigned column, const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                     what + options_.context);
  }

  // The delimiter and decimal mark, given or detected from the first content line.
  void SettleDialect(unsigned line, std::string_view first) {
    result_.delimiter = options_.delimiter ? *options_.delimiter : DetectDelimiter(first);
    if (options_.decimal == ',' && result_.delimiter == ',')
      Fail(line, 1, "decimal = \",\" needs another delimiter than ',' (set delimiter = \";\")");
    result_.decimal_comma = options_.decimal ? *options_.decimal == ',' : result_.delimiter != ',';
    if (!options_.delimiter) return;
    // A delimiter given that this line does not use while it uses another: say so.
    const char seen = DetectDelimiter(first);
    if (first.find(result_.delimiter) == std::string_view::npos && first.find(seen) != std::string_view::npos)
      delimiter_hint_ = std::string("; the file's first line is separated by ") + DelimiterName(seen) +
                        ", not by the delimiter given, " + DelimiterName(result_.delimiter);
  }

  void CheckFile() const {
    const std::string cannot = path_ + ": cannot read history CSV: ";
    switch (const FileCheck check = CheckInputFile(path_, kMaxCsvFileBytes); check.problem) {
      case FileProblem::kMissing: throw InputError(cannot + "no such file" + options_.context);
      case FileProblem::kDirectory: throw InputError(cannot + "it is a directory" + options_.context);
      case FileProblem::kTooLarge:
        throw InputError(cannot + "it has " + std::to_string(check.bytes) + " bytes, more than the " +
                         std::to_string(kMaxCsvFileBytes >> 20) +
                         " MiB a history may have (decimate it, or cut it to the time window)" + options_.context);
      case FileProblem::kNone: break;
    }
  }

  void CheckUnits() const {
    if (options_.headerless && (!options_.time_unit || !options_.value_unit)) {
      throw InputError(path_ + ": a headerless history CSV needs the units of both columns" +
                       options_.context);
    }
  }

  // Finds the two columns and settles their units.
  void ReadHeader(unsigned line, const std::vector<Cell>& cells) {
    have_header_ = true;
    header_line_ = line;
    header_ = cells;
    time_index_ = FindColumn(line, cells, options_.time_column, "time");
    value_index_ = FindColumn(line, cells, options_.value_column, "value");
    if (time_index_ == value_index_) {
      Fail(line, cells[time_index_].column,
           "column '" + Excerpt(cells[time_index_].text) + "' is given as both time and value column");
    }
    result_.time_unit =
        ColumnUnit(line, cells[time_index_], options_.time_unit, "time_units", Dimension::kTime);
    result_.value_unit = ColumnUnit(line, cells[value_index_], options_.value_unit, "value_units",
                                    options_.value_dimension);
  }

  std::size_t FindColumn(unsigned line, const std::vector<Cell>& cells, const std::string& name,
                         const char* role) const {
    std::optional<std::size_t> found;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (cells[i].text != name) continue;
      if (found) {
        Fail(line, cells[i].column,
             "column '" + Excerpt(name) + "' appears twice (columns " + std::to_string(*found + 1) +
                 " and " + std::to_string(i + 1) + ")");
      }
      found = i;
    }
    if (found) return *found;
    constexpr std::size_t kListed = 12;  // a header of 10^5 columns must not flood the message
    std::string available;
    for (std::size_t i = 0; i < cells.size() && i < kListed; ++i) {
      if (!available.empty()) available += ", ";
      available += '\'';  // piecewise: GCC 12's -Wrestrict misfires on "'" + string
      available += Excerpt(cells[i].text);
      available += '\'';
    }
    if (cells.size() > kListed) {
      available += ", ... (";
      available += std::to_string(cells.size());
      available += " columns)";
    }
    std::string hint;
    if (AllNumbers(cells, result_.decimal_comma)) {
      hint =
          "; the first line looks like data: for a headerless (WebPlotDigitizer) export set "
          "headerless = true with time_units and value_units";
    }
    Fail(line, 1,
         std::string("no ") + role + " column '" + Excerpt(name) + "'; the columns are " + available + hint +
             delimiter_hint_);
  }

  // The unit of a named column: from its header, checked against or supplied by `given`.
  Unit ColumnUnit(unsigned line, const Cell& cell, const std::optional<Unit>& given,
                  const char* given_key, std::optional<Dimension> dimension) const {
    const std::optional<Unit> from_header = HeaderUnit(cell.text);
    if (from_header && given &&
        (from_header->dimension != given->dimension || from_header->to_si != given->to_si)) {
      Fail(line, cell.column,
           "column '" + Excerpt(cell.text) + "' is in " + from_header->spelling + " but " + given_key +
               " = \"" + given->spelling + "\"; correct one of them");
    }
    if (!from_header && !given) {
      const std::size_t underscore = cell.text.rfind('_');
      const std::string suffix =
          underscore == std::string::npos ? "" : cell.text.substr(underscore + 1);
      const std::string known = dimension ? UnitList(*dimension) : "see docs/experiment-format.md";
      Fail(line, cell.column,
           "column '" + Excerpt(cell.text) + "': " +
               (suffix.empty() ? std::string("no unit suffix") : "unknown unit '" + Excerpt(suffix) + "'") +
               " (known: " + known + "); rename the column or give " + given_key);
    }
    const Unit unit = from_header ? *from_header : *given;
    if (dimension && unit.dimension != *dimension) {
      Fail(line, cell.column,
           "column '" + Excerpt(cell.text) + "': unit " + unit.spelling + " is a " +
               DimensionName(unit.dimension) + ", but this column must be a " +
               DimensionName(*dimension) + " (" + UnitList(*dimension) + ")");
    }
    return unit;
  }

  void ReadRow(unsigned line, const std::vector<Cell>& cells) {
    const std::size_t expected = options_.headerless ? 2 : header_.size();
    if (cells.size() != expected) {
      const unsigned column =
          cells.size() > expected ? cells[expected].column : cells.back().column;
      Fail(line, column,
           std::string("row has ") + std::to_string(cells.size()) +
               (cells.size() == 1 ? " cell, " : " cells, ") +
               (cells.size() < expected ? "too few" : "too many") + ": the " +
               (options_.headerless ? "headerless form has 2 (time, value)"
                                    : "header (line " + std::to_string(header_line_) + ") has " +
                                          std::to_string(expected)));
    }
    const std::size_t ti = options_.headerless ? 0 : time_index_;
    const std::size_t vi = options_.headerless ? 1 : value_index_;
    const Unit& time_unit = options_.headerless ? *options_.time_unit : result_.time_unit;
    const Unit& value_unit = options_.headerless ? *options_.value_unit : result_.value_unit;
    const double t = InSi(line, cells[ti], ti, time_unit);
    const double v = InSi(line, cells[vi], vi, value_unit);
    if (!result_.time_s.empty() && !options_.sort) {
      const double previous = result_.time_s.back();
      if (t < previous) {
        Fail(line, cells[ti].column,
             ColumnName(ti) + " = " + Excerpt(cells[ti].text) + ": time steps backwards at line " +
                 std::to_string(line) + ": " + Excerpt(cells[ti].text) + " " + time_unit.spelling +
                 " after " + Excerpt(previous_time_text_) + " " + time_unit.spelling + " at line " +
                 std::to_string(result_.line.back()) +
                 "; set sort = true in the experiment file to sort");
      }
    }
    if (!result_.time_s.empty() && t < result_.time_s.back()) {
      if (backwards_count_++ == 0) {
        first_backwards_ = "time steps backwards at line " + std::to_string(line) + " (" +
                           Excerpt(cells[ti].text) + " " + time_unit.spelling + " after " +
                           Excerpt(previous_time_text_) + " " + time_unit.spelling + ")";
      }
    }
    previous_time_text_ = cells[ti].text;
    result_.time_s.push_back(t);
    result_.value.push_back(v);
    result_.line.push_back(line);
    time_text_.push_back(cells[ti].text);
    time_column_.push_back(cells[ti].column);
  }

  std::string ColumnName(std::size_t index) const {
    if (options_.headerless) return index == 0 ? "x (time)" : "y (value)";
    return Excerpt(header_[index].text);
  }

  double Number(unsigned line, const Cell& cell, std::size_t index) const {
    double x = 0.0;
    if (const std::string problem = ParseNumber(cell.text, &x, result_.decimal_comma); !problem.empty()) {
      std::string hint;
      if (options_.headerless && result_.time_s.empty()) {
        hint = " (headerless = true: every line, the first too, must be two numbers)";
      }
      Fail(line, cell.column, ColumnName(index) + " = \"" + Excerpt(cell.text) + "\": " + problem + hint);
    }
    return x;
  }

  // The number of `cell` converted to SI: one that overflows there (1e308 lbf) is as
  // unusable as inf.
  double InSi(unsigned line, const Cell& cell, std::size_t index, const Unit& unit) const {
    const double si = Number(line, cell, index) * unit.to_si;
    if (!std::isfinite(si)) {
      Fail(line, cell.column,
           ColumnName(index) + " = " + Excerpt(cell.text) +
               ": is out of the range of a double once converted from " + unit.spelling +
               " to " + SiUnitName(unit.dimension));
    }
    return si;
  }

  // Sorts if asked, then rejects equal times.
  void Order() {
    std::vector<std::size_t> order(result_.time_s.size());
    std::iota(order.begin(), order.end(), 0);
    if (backwards_count_ > 0) {
      std::stable_sort(order.begin(), order.end(), [this](std::size_t a, std::size_t b) {
        return result_.time_s[a] < result_.time_s[b];
      });
      result_.warnings.push_back(path_ + ": " + first_backwards_ +
                                 (backwards_count_ > 1
                                      ? " and at " + std::to_string(backwards_count_ - 1) +
                                            " more line" + (backwards_count_ > 2 ? "s" : "")
                                      : "") +
                                 "; sorted by time (sort = true)");
    }
    for (std::size_t k = 1; k < order.size(); ++k) {
      const std::size_t i = order[k - 1];
      const std::size_t j = order[k];
      if (result_.time_s[j] == result_.time_s[i]) {
        const std::size_t later = std::max(i, j);
        const std::size_t earlier = std::min(i, j);
        Fail(result_.line[later], time_column_[later],
             ColumnName(options_.headerless ? 0 : time_index_) + " = " + Excerpt(time_text_[later]) +
                 ": duplicate time: line " + std::to_string(result_.line[later]) + " and line " +
                 std::to_string(result_.line[earlier]) + " are both at " + Excerpt(time_text_[earlier]) +
                 " " + result_.time_unit.spelling);
      }
    }
    if (backwards_count_ == 0) return;
    auto permute = [&order](auto& values) {
      std::remove_reference_t<decltype(values)> sorted;
      sorted.reserve(values.size());
      for (std::size_t i : order) sorted.push_back(values[i]);
      values = std::move(sorted);
    };
    permute(result_.time_s);
    permute(result_.value);
    permute(result_.line);
  }

  const std::string path_;
  const HistoryCsvOptions& options_;
  const std::string* const text_;
  HistoryCsv result_;
  bool have_header_ = false;
  unsigned header_line_ = 0;
  unsigned content_lines_ = 0;
  std::vector<Cell> header_;
  std::size_t time_index_ = 0;
  std::size_t value_index_ = 1;
  std::string previous_time_text_;
  std::vector<std::string> time_text_;  // per sample, in file order, for messages
  std::vector<unsigned> time_column_;
  std::size_t backwards_count_ = 0;
  std::string first_backwards_;
  std::string delimiter_hint_;  // "; the file's first line is separated by ';' ..." or ""
};

}  // namespace

std::optional<Unit> ParseUnit(std::string_view spelling) {
  for (const KnownUnit& unit : kUnits) {
    if (unit.spelling == spelling) return Unit{std::string(spelling), unit.dimension, unit.to_si};
  }
  return std::nullopt;
}

std::optional<Unit> HeaderUnit(std::string_view header) {
  // Two-word speed suffixes first, so that "sphere_vy_m_s" is m/s and not seconds.
  for (std::string_view two : {"m_s", "ft_s"}) {
    if (header.size() > two.size() + 1 && header.ends_with(two) &&
        header[header.size() - two.size() - 1] == '_') {
      return ParseUnit(two);
    }
  }
  const std::size_t underscore = header.rfind('_');
  if (underscore == std::string_view::npos || underscore == 0) return std::nullopt;
  return ParseUnit(header.substr(underscore + 1));
}

const char* DimensionName(Dimension d) {
  switch (d) {
    case Dimension::kTime: return "time";
    case Dimension::kForce: return "force";
    case Dimension::kLength: return "length";
    case Dimension::kSpeed: return "speed";
  }
  return "?";
}

const char* SiUnitName(Dimension d) {
  switch (d) {
    case Dimension::kTime: return "s";
    case Dimension::kForce: return "N";
    case Dimension::kLength: return "m";
    case Dimension::kSpeed: return "m/s";
  }
  return "?";
}

std::string UnitList(Dimension d) {
  std::string list;
  for (const KnownUnit& unit : kUnits) {
    if (unit.dimension != d) continue;
    if (!list.empty()) list += ", ";
    list += unit.spelling;
  }
  return list;
}

HistoryCsv ReadHistoryCsv(const std::string& path, const HistoryCsvOptions& options) {
  return Reader(path, options).Read();
}

HistoryCsv ParseHistoryCsvText(const std::string& text, const std::string& source_name,
                               const HistoryCsvOptions& options) {
  return Reader(source_name, options, &text).Read();
}

}  // namespace cablefit
