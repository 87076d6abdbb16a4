// The version line and the recorded command line (see command_line.h).
#include "apps/command_line.h"

#include <cstdlib>

#include "src/version.h"

namespace cablefit::app {

std::string VersionString() {
  return std::string("cablefit ") + kVersion + " (commit " + kGitCommit + ")";
}

std::string JoinCommandLine(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i > 0) line += ' ';
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789-_./=:,+@%") == std::string::npos;
    if (plain) {
      line += arg;
    } else {
      line += '\'';
      for (char c : arg) line += (c == '\'') ? std::string("'\\''") : std::string(1, c);
      line += '\'';
    }
  }
  return line;
}

namespace {
char** kept_arguments = nullptr;
}  // namespace

void KeepArguments(char** argv) { kept_arguments = argv; }

void CheckCallerVersion() {
  const char* caller = std::getenv(kCallerVersionVariable);
  if (caller == nullptr) return;
  const std::string version(caller);
  unsetenv(kCallerVersionVariable);
  if (version != VersionString())
    throw IoError("this cablefit-analysis is '" + VersionString() + "' but the cablefit that started it is '" +
                  version + "': build both from one source tree (cmake --build build --target cablefit)");
}
char** KeptArguments() { return kept_arguments; }

}  // namespace cablefit::app
