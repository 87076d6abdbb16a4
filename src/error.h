// The two kinds of failure a user can cause, as exceptions that carry a complete message.
// InputError: a bad file, key, value or argument; the message names the file, line, key
// and the offending value. NumericalError: a computation that cannot give a trustworthy
// answer (a diverging integration, a static solve that does not converge); the message
// names the time, node and quantity. Broken internal invariants are not these: they abort.
#pragma once

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cablefit {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that cannot be read or written (missing directory, permissions, disk full); the
// message names the path and the system's reason.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A number as it appears in messages: 6 significant digits by default.
inline std::string FormatNumber(double x, int precision = 6) {
  std::ostringstream s;
  s.precision(precision);
  s << x;
  return s.str();
}

// Text taken from an input file (a cell, a key, a string value) as it appears in a
// message: control characters escaped (\n, \t, \xNN) and at most max_shown bytes of it,
// cut at a UTF-8 character boundary, with the full length said. A 5 MB cell or a newline
// inside a key can then neither flood the terminal nor split the one-line message.
inline std::string Excerpt(std::string_view text, std::size_t max_shown = 60) {
  const bool cut = text.size() > max_shown;
  std::size_t end = cut ? max_shown : text.size();
  while (cut && end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  std::string shown;
  for (std::size_t i = 0; i < end; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      shown += "\\n";
    } else if (c == '\t') {
      shown += "\\t";
    } else if (c == '\r') {
      shown += "\\r";
    } else if (c < 0x20 || c == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02X", c);
      shown += hex;
    } else {
      shown += static_cast<char>(c);
    }
  }
  if (cut) {  // appended piecewise: "... (" + std::to_string() trips GCC 12's -Wrestrict
    shown += "... (";
    shown += std::to_string(text.size());
    shown += " bytes)";
  }
  return shown;
}

// Process exit codes of the command line (docs/case-format.md lists them).
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 1;
inline constexpr int kExitInput = 2;
inline constexpr int kExitNumerical = 3;
inline constexpr int kExitIo = 4;
inline constexpr int kExitInterrupted = 130;  // 128 + SIGINT (SIGTERM gives 143), the shells' convention
inline constexpr int kExitInternal = 70;  // EX_SOFTWARE of sysexits.h: a bug, please report

}  // namespace cablefit
