// The two kinds of failure a user can cause, as exceptions that carry a complete message.
// InputError: a bad file, key, value or argument; the message names the file, line, key
// and the offending value. NumericalError: a computation that cannot give a trustworthy
// answer (a diverging integration, a static solve that does not converge); the message
// names the time, node and quantity. Broken internal invariants are not these: they abort.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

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

// Process exit codes of the command line (docs/case-format.md lists them).
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 1;
inline constexpr int kExitInput = 2;
inline constexpr int kExitNumerical = 3;
inline constexpr int kExitIo = 4;
inline constexpr int kExitInternal = 70;  // EX_SOFTWARE of sysexits.h: a bug, please report

}  // namespace cablefit
