// Strict reading of TOML input files (src/toml_section.h): value and place rendering for
// messages, the "did you mean" suggestion, whole-file reading and parsing, and the typed,
// validated getters of one table.
#include "src/toml_section.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "src/error.h"
#include "src/input_limits.h"

namespace cablefit {
namespace {

// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions, so that
// "cabel" is closer to "cable" than to "case"), case-insensitive, for "did you mean".
std::size_t EditDistance(std::string_view a, std::string_view b) {
  auto same = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) ==
           std::tolower(static_cast<unsigned char>(y));
  };
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = same(a[i - 1], b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1])) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Rendering values and places for messages.

std::string FormatDouble(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[64];
  // Shortest text that reads back to the same double: 0.00404, not 0.0040400000000000002.
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, result.ptr);
}

const char* TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

std::string Render(const toml::node& node) {
  if (const auto* v = node.as_integer()) return std::to_string(v->get());
  if (const auto* v = node.as_floating_point()) return FormatDouble(v->get());
  if (const auto* v = node.as_boolean()) return v->get() ? "true" : "false";
  if (const auto* v = node.as_string()) {
    std::string quoted = "\"";  // piecewise: GCC 12's -Wrestrict misfires on "\"" + string
    quoted += Excerpt(v->get());
    quoted += '"';
    return quoted;
  }
  if (const auto* array = node.as_array()) {
    constexpr std::size_t kShown = 6;
    std::string text = "[";
    for (std::size_t i = 0; i < array->size() && i < kShown; ++i) {
      if (i > 0) text += ", ";
      text += Render((*array)[i]);
    }
    if (array->size() > kShown) text += ", ... (" + std::to_string(array->size()) + " values)";
    return text + "]";
  }
  if (node.is_table()) return "{...}";
  std::ostringstream os;  // dates and times
  node.visit([&os](auto&& n) { os << n; });
  return os.str();
}

std::string Position(const std::string& file, const toml::source_position& at) {
  // toml++ leaves line 0 for nodes it made implicitly; point at the file's start then.
  const auto line = at.line > 0 ? at.line : 1u;
  const auto column = at.line > 0 ? at.column : 1u;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string Suggestion(std::string_view unknown, const std::vector<std::string_view>& known) {
  std::string_view best;
  std::size_t best_distance = std::string_view::npos;
  for (std::string_view candidate : known) {
    // A key written without its unit suffix ("speed" for "speed_m_s") is the usual slip.
    const std::size_t distance =
        candidate.starts_with(unknown) ? 1 : EditDistance(unknown, candidate);
    // Ties go to the shorter key: "speed" means "speed_m_s", not "speed_reference".
    if (distance < best_distance ||
        (distance == best_distance && candidate.size() < best.size())) {
      best_distance = distance;
      best = candidate;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, best.size() / 3);
  if (best.empty() || best_distance > limit) return "";
  return "; did you mean '" + std::string(best) + "'?";
}

std::optional<double> AsNumber(const toml::node& node) {
  // TOML integers are accepted where a real is expected: `EA_N = 9`.
  if (const auto* v = node.as_integer()) return static_cast<double>(v->get());
  if (const auto* v = node.as_floating_point()) return v->get();
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------
// Whole files.

bool IsBlank(const std::string& text) {
  return std::all_of(text.begin(), text.end(),
                     [](unsigned char c) { return std::isspace(c) != 0; });
}

std::string ReadInputFile(const std::string& path, std::string_view what) {
  const std::string cannot = path + ": cannot read " + std::string(what) + ": ";
  const FileCheck check = CheckInputFile(path, kMaxTomlFileBytes);
  switch (check.problem) {
    case FileProblem::kMissing: throw InputError(cannot + "no such file");
    case FileProblem::kDirectory: throw InputError(cannot + "it is a directory");
    case FileProblem::kTooLarge:
      throw InputError(cannot + "it has " + std::to_string(check.bytes) + " bytes, more than the " +
                       std::to_string(kMaxTomlFileBytes >> 20) + " MiB a " + std::string(what) +
                       " may have (tables belong in CSV files)");
    case FileProblem::kNone: break;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(cannot + std::strerror(errno));
  // In chunks, into a buffer sized to the file (a 3 kB case file once cost a zero-filled
  // 4 MiB buffer, ~1 ms of page faults per process: issue 16), and never more than one
  // chunk past the limit: a device or a pipe (/dev/zero) has no size to check
  // beforehand, and a file may grow after the check.
  std::string text;
  text.reserve(static_cast<std::size_t>(std::min<std::uintmax_t>(check.bytes, kMaxTomlFileBytes)) + 1);
  char chunk[16384];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxTomlFileBytes) {
      throw InputError(cannot + "it has more than the " + std::to_string(kMaxTomlFileBytes >> 20) +
                       " MiB a " + std::string(what) + " may have (tables belong in CSV files)");
    }
  }
  if (in.bad()) throw InputError(cannot + "read error");
  return text;
}

toml::table ParseToml(const std::string& text, const std::string& source_name) {
  try {
    return toml::parse(std::string_view(text), std::string_view(source_name));
  } catch (const toml::parse_error& error) {
    throw InputError(Position(source_name, error.source().begin) +
                     ": TOML syntax error: " + std::string(error.description()));
  }
}

void RejectUnknownTables(const std::string& file, const toml::table& root,
                         const std::vector<std::string_view>& tables) {
  for (const auto& [key, node] : root) {
    if (std::find(tables.begin(), tables.end(), key.str()) != tables.end()) continue;
    const std::string what = node.is_table()
                                 ? "unknown table [" + Excerpt(key.str()) + "]"
                                 : "unknown top-level key '" + Excerpt(key.str()) + "'";
    throw InputError(Position(file, key.source().begin) + ": " + what +
                     Suggestion(key.str(), tables));
  }
}

// ---------------------------------------------------------------------------------------
// TomlSection.

TomlSection::TomlSection(std::string file, std::string name, const toml::table* table,
                         std::vector<std::string_view> known)
    : file_(std::move(file)), name_(std::move(name)), table_(table), known_(std::move(known)) {
  if (table_ == nullptr) return;
  for (const auto& [key, node] : *table_) {
    entries_.emplace(std::string(key.str()), Entry{&key, &node, false});
  }
  RejectUnknownKeys();
}

bool TomlSection::Has(std::string_view key) const { return entries_.find(key) != entries_.end(); }

const toml::node* TomlSection::Node(std::string_view key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  it->second.used = true;
  return it->second.node;
}

std::string TomlSection::Label(std::string_view key) const {
  return name_ + "." + std::string(key);
}

std::string TomlSection::At(std::string_view key) const {
  return Position(file_, entries_.at(std::string(key)).key->source().begin);
}

std::string TomlSection::Here() const {
  return table_ ? Position(file_, table_->source().begin) : file_ + ":1:1";
}

void TomlSection::Fail(std::string_view key, const std::string& message) const {
  const Entry& entry = entries_.at(std::string(key));
  throw InputError(At(key) + ": " + Label(key) + " = " + Render(*entry.node) + ": " + message);
}

void TomlSection::FailElement(std::string_view key, std::size_t i,
                              const std::string& message) const {
  const toml::node& element = (*entries_.at(std::string(key)).node->as_array())[i];
  throw InputError(Position(file_, element.source().begin) + ": " + Label(key) + "[" +
                   std::to_string(i) + "] = " + Render(element) + ": " + message);
}

void TomlSection::FailMissing(std::string_view key, const std::string& condition) const {
  throw InputError(Here() + ": missing required key " + Label(key) +
                   (condition.empty() ? "" : " " + condition));
}

double TomlSection::RequiredNumber(std::string_view key, Range range,
                                   const std::string& condition) const {
  if (!Has(key)) FailMissing(key, condition);
  return CheckedNumber(key, *Node(key), range);
}

double TomlSection::OptionalNumber(std::string_view key, Range range, double fallback) const {
  return Has(key) ? CheckedNumber(key, *Node(key), range) : fallback;
}

int TomlSection::Integer(std::string_view key, int low, int high, int fallback) const {
  const toml::node* node = Node(key);
  if (node == nullptr) return fallback;
  const auto* value = node->as_integer();
  // Appended piecewise: `"[" + std::to_string(low) + ...` trips GCC 12's -Wrestrict false
  // positive in optimised builds.
  std::string range = "[";
  range += std::to_string(low);
  range += ", ";
  range += std::to_string(high);
  range += ']';
  if (value == nullptr) {
    Fail(key, std::string("must be an integer in ") + range + ", not " + TypeName(*node));
  }
  if (value->get() < low || value->get() > high) Fail(key, "must be an integer in " + range);
  return static_cast<int>(value->get());
}

std::array<double, 2> TomlSection::Pair(std::string_view key,
                                        std::array<double, 2> fallback) const {
  if (!Has(key)) return fallback;
  const std::vector<double> values = Numbers(key, Range::kFinite);
  if (values.size() != 2) {
    Fail(key, "must be an array of 2 numbers [x, y], not " + std::to_string(values.size()));
  }
  return {values[0], values[1]};
}

std::vector<double> TomlSection::Numbers(std::string_view key, Range range) const {
  const toml::node* node = Node(key);
  const auto* array = node->as_array();
  if (array == nullptr) {
    Fail(key, std::string("must be an array of numbers, not ") + TypeName(*node));
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = (*array)[i];
    const std::optional<double> value = AsNumber(element);
    if (!value) FailElement(key, i, std::string("must be a number, not ") + TypeName(element));
    if (const std::string problem = RangeProblem(key, *value, range); !problem.empty()) {
      FailElement(key, i, problem);
    }
    values.push_back(*value);
  }
  return values;
}

bool TomlSection::Bool(std::string_view key, bool fallback) const {
  const toml::node* node = Node(key);
  if (node == nullptr) return fallback;
  if (!node->is_boolean()) Fail(key, std::string("must be true or false, not ") + TypeName(*node));
  return node->as_boolean()->get();
}

std::string TomlSection::String(std::string_view key, const std::string& fallback) const {
  const toml::node* node = Node(key);
  if (node == nullptr) return fallback;
  if (!node->is_string()) Fail(key, std::string("must be a string, not ") + TypeName(*node));
  return node->as_string()->get();
}

std::string TomlSection::RequiredString(std::string_view key, const std::string& condition) const {
  if (!Has(key)) FailMissing(key, condition);
  const std::string value = String(key, "");
  if (value.empty()) Fail(key, "must not be empty");
  return value;
}

std::size_t TomlSection::Choose(std::string_view key,
                                const std::vector<std::string_view>& spellings,
                                std::string_view fallback, const EnumOptions& options) const {
  std::string allowed;
  for (std::string_view spelling : spellings) {
    if (!allowed.empty()) allowed += ", ";
    // Separate appends: `"\"" + std::string(spelling) + "\""` trips GCC 12's -Wrestrict
    // false positive in optimised builds.
    allowed += '"';
    allowed += spelling;
    allowed += '"';
  }
  const toml::node* node = Node(key);
  if (node == nullptr && options.required) FailMissing(key, "(one of " + allowed + ")");
  if (node != nullptr && !node->is_string()) {
    Fail(key, std::string("must be a string, one of ") + allowed + ", not " + TypeName(*node));
  }
  const std::string text = node ? node->as_string()->get() : std::string(fallback);
  for (std::size_t i = 0; i < spellings.size(); ++i) {
    if (spellings[i] == text) {
      if (options.chosen != nullptr) *options.chosen = text;
      return i;
    }
  }
  std::string hint = options.suggest ? Suggestion(text, spellings) : "";
  if (!hint.empty()) hint = " (" + hint.substr(2) + ")";  // "(did you mean 'x'?)"
  Fail(key, "unknown value; allowed: " + allowed + hint);
}

void TomlSection::RejectUnused(const std::string& because) const {
  const Entry* first = nullptr;
  for (const auto& [key, entry] : entries_) {
    if (!entry.used && (first == nullptr || Before(entry, *first))) first = &entry;
  }
  if (first != nullptr) Fail(first->key->str(), "not used " + because);
}

bool TomlSection::Before(const Entry& a, const Entry& b) {
  const auto& pa = a.key->source().begin;
  const auto& pb = b.key->source().begin;
  return std::tie(pa.line, pa.column) < std::tie(pb.line, pb.column);
}

// The first unknown key in file order, so the message points where the reader looks.
void TomlSection::RejectUnknownKeys() const {
  const Entry* first = nullptr;
  for (const auto& [key, entry] : entries_) {
    const bool known = std::find(known_.begin(), known_.end(), key) != known_.end();
    if (!known && (first == nullptr || Before(entry, *first))) first = &entry;
  }
  if (first == nullptr) return;
  const std::string key(first->key->str());
  throw InputError(Position(file_, first->key->source().begin) + ": unknown key '" +
                   Excerpt(key) + "' in [" + name_ + "]" + Suggestion(key, known_));
}

double TomlSection::CheckedNumber(std::string_view key, const toml::node& node,
                                  Range range) const {
  const std::optional<double> value = AsNumber(node);
  if (!value) Fail(key, std::string("must be a number, not ") + TypeName(node));
  if (const std::string problem = RangeProblem(key, *value, range); !problem.empty()) {
    Fail(key, problem);
  }
  return *value;
}

TomlSection OpenSection(const std::string& file, const toml::table& root, std::string_view name,
                        bool required, std::vector<std::string_view> known) {
  const toml::node* node = root.get(name);
  if (node != nullptr && !node->is_table()) {
    throw InputError(Position(file, node->source().begin) + ": " + std::string(name) + " = " +
                     Render(*node) + ": must be a table [" + std::string(name) + "]");
  }
  const toml::table* table = node ? node->as_table() : nullptr;
  if (table == nullptr && required) {
    throw InputError(file + ":1:1: missing required table [" + std::string(name) + "]");
  }
  return TomlSection(file, std::string(name), table, std::move(known));
}

}  // namespace cablefit
