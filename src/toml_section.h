// Strict reading of TOML input files, shared by the case-file reader (src/case_file.cc) and
// the experiment-file reader (fit/experiment.cc): a TomlSection wraps one table with typed,
// validated getters that reject unknown keys with a "did you mean", and the helpers that
// render values and places for messages of the form
//   <file>:<line>:<column>: <table>.<key> = <value>: <what is wrong>
// Every error is an InputError (src/error.h).
#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "src/value_range.h"

namespace cablefit {

// ---------------------------------------------------------------------------------------
// Rendering values and places for messages.

// Shortest text that reads back to the same double ("0.00404"); "nan", "inf", "-inf".
std::string FormatDouble(double x);

// "a string", "an integer", "a floating-point number", ... for "must be X, not <type>".
const char* TypeName(const toml::node& node);

// The value as the user would recognise it: 9, 0.5, true, "text", [1, 2]; arrays longer
// than six values are cut short, tables are "{...}".
std::string Render(const toml::node& node);

// "<file>:<line>:<column>"; nodes that toml++ made implicitly (line 0) point at 1:1.
std::string Position(const std::string& file, const toml::source_position& at);

// "; did you mean '<closest>'?" for a misspelt key, or "" when no key in `known` is close
// (case-insensitive optimal-string-alignment distance; a known key that starts with
// `unknown` counts as distance 1; ties go to the shorter key).
std::string Suggestion(std::string_view unknown, const std::vector<std::string_view>& known);

// A TOML integer or floating-point value as a double; nullopt for other types.
std::optional<double> AsNumber(const toml::node& node);

// ---------------------------------------------------------------------------------------
// Whole files.

// True if `text` is empty or only whitespace.
bool IsBlank(const std::string& text);

// The bytes of the file at `path`; `what` names it in messages ("case file"):
//   "<path>: cannot read <what>: no such file". Throws InputError. Files over
// kMaxTomlFileBytes (src/input_limits.h) are refused before reading.
std::string ReadInputFile(const std::string& path, std::string_view what);

// Parses `text`; a syntax error becomes
//   "<source_name>:<line>:<col>: TOML syntax error: <description>". Throws InputError.
toml::table ParseToml(const std::string& text, const std::string& source_name);

// Every top-level key of `root` must be one of `tables`; the first that is not is an
// "unknown table [x]" or "unknown top-level key 'x'" error with a suggestion.
void RejectUnknownTables(const std::string& file, const toml::table& root,
                         const std::vector<std::string_view>& tables);

// ---------------------------------------------------------------------------------------
// One table, with typed, checked getters.

// How a TomlSection::Enum treats its key.
struct EnumOptions {
  bool required = false;          // an absent key is "missing required key ... (one of ...)"
  bool suggest = false;           // an unknown value gets "(did you mean '...'?)"
  std::string* chosen = nullptr;  // receives the spelling used, for later messages
};

class TomlSection {
 public:
  // The checks a number must pass besides being finite (src/value_range.h).
  using Range = ValueRange;

  // `file` names the file in messages; `name` is the table as messages show it ("cable",
  // "history[2]"); `table` may be null (the table is absent), and messages then point at
  // the file's start. `known` lists the keys the table may have: the first other key in
  // file order is an InputError. `table` and the strings `known` views must outlive this.
  TomlSection(std::string file, std::string name, const toml::table* table,
              std::vector<std::string_view> known);

  bool Has(std::string_view key) const;

  // The value of `key`, marked as read (see RejectUnused); null if absent.
  const toml::node* Node(std::string_view key) const;

  // "<table>.<key>".
  std::string Label(std::string_view key) const;

  // "<file>:<line>:<col>" of `key`, which must be present.
  std::string At(std::string_view key) const;

  // "<file>:<line>:<col>" of the table's header, or "<file>:1:1" if it is absent.
  std::string Here() const;

  // "<file>:<line>:<col>: <table>.<key> = <value>: <message>", at the key.
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const;

  // Same at element `i` of an array value: "<table>.<key>[i] = <value>: <message>".
  [[noreturn]] void FailElement(std::string_view key, std::size_t i,
                                const std::string& message) const;

  // "missing required key <table>.<key>[ <condition>]", at the table's header.
  [[noreturn]] void FailMissing(std::string_view key, const std::string& condition = "") const;

  // ---- numbers (TOML integers are accepted where a real is expected) -------------------
  double RequiredNumber(std::string_view key, Range range,
                        const std::string& condition = "") const;
  double OptionalNumber(std::string_view key, Range range, double fallback) const;

  // An integer in [low, high].
  int Integer(std::string_view key, int low, int high, int fallback) const;

  // [x, y] of finite numbers.
  std::array<double, 2> Pair(std::string_view key, std::array<double, 2> fallback) const;

  // An array of numbers, each in `range`; `key` must be present.
  std::vector<double> Numbers(std::string_view key, Range range) const;

  // ---- other types ---------------------------------------------------------------------
  bool Bool(std::string_view key, bool fallback) const;
  std::string String(std::string_view key, const std::string& fallback) const;

  // A present, non-empty string; absent is "missing required key ...[ <condition>]".
  std::string RequiredString(std::string_view key, const std::string& condition = "") const;

  // A string from the fixed set `names`; `fallback` (one of them) if absent.
  template <typename E>
  E Enum(std::string_view key, std::initializer_list<std::pair<std::string_view, E>> names,
         std::string_view fallback, const EnumOptions& options = {}) const {
    return Chosen(key, names, fallback, options);
  }
  // The same with a shared table (src/enum_names.h).
  template <typename E, std::size_t N>
  E Enum(std::string_view key, const std::array<std::pair<std::string_view, E>, N>& names,
         std::string_view fallback, const EnumOptions& options = {}) const {
    return Chosen(key, names, fallback, options);
  }

  // Known keys that are present but were never read belong to another kind or option: an
  // error "not used <because>" at the first of them in file order, because the user
  // expects them to act.
  void RejectUnused(const std::string& because) const;

 private:
  struct Entry {
    const toml::key* key;
    const toml::node* node;
    mutable bool used;  // bookkeeping for RejectUnused, not part of the section's value
  };

  static bool Before(const Entry& a, const Entry& b);
  void RejectUnknownKeys() const;
  double CheckedNumber(std::string_view key, const toml::node& node, Range range) const;

  template <typename Names>
  auto Chosen(std::string_view key, const Names& names, std::string_view fallback,
              const EnumOptions& options) const {
    std::vector<std::string_view> spellings;
    spellings.reserve(names.size());
    for (const auto& name : names) spellings.push_back(name.first);
    return names.begin()[Choose(key, spellings, fallback, options)].second;
  }

  // The index in `spellings` of the value of `key` (Enum without its template).
  std::size_t Choose(std::string_view key, const std::vector<std::string_view>& spellings,
                     std::string_view fallback, const EnumOptions& options) const;

  std::string file_;
  std::string name_;
  const toml::table* table_;
  std::vector<std::string_view> known_;
  std::map<std::string, Entry, std::less<>> entries_;
};

// The table `name` of `root` as a section. A value of `name` that is not a table is an
// error; so is an absent table if `required` ("<file>:1:1: missing required table [name]").
TomlSection OpenSection(const std::string& file, const toml::table& root, std::string_view name,
                        bool required, std::vector<std::string_view> known);

}  // namespace cablefit
