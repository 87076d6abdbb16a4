// What every `cablefit` subcommand shares: the usage error, the version line, the command
// line as recorded in outputs, and RunReportingErrors, which turns a subcommand's
// exceptions into one "cablefit: error: ..." line on stderr and the exit codes of
// src/error.h: kExitUsage (bad arguments, CLI11's messages), kExitInput (InputError),
// kExitNumerical (NumericalError), kExitIo (IoError and other system errors).
#pragma once

#include <exception>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>

#include "src/error.h"

namespace cablefit::app {

// Arguments that parse but do not make sense together.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "cablefit VERSION (commit HASH)".
std::string VersionString();

// argv as one line that a POSIX shell would split back into the same words.
std::string JoinCommandLine(int argc, char** argv);

// The process's own argv, kept by Main for a subcommand that hands the whole command line
// on to another executable (apps/analysis_exec.cc); null before Main.
void KeepArguments(char** argv);
char** KeptArguments();

// The light `cablefit` hands fit, report and validate to cablefit-analysis with its own
// version line in this variable; CheckCallerVersion (called by Main) throws IoError if it
// is set to another version than this executable's, and removes it so that no child sees it.
inline constexpr const char* kCallerVersionVariable = "CABLEFIT_CALLER_VERSION";
void CheckCallerVersion();

// Runs f; maps its exceptions to an exit code and one message on stderr.
template <typename F>
int RunReportingErrors(F&& f) {
  const auto report = [](const char* kind, const std::exception& e) {
    std::cerr << "cablefit: " << kind << e.what() << '\n';
  };
  try {
    f();
    return kExitOk;
  } catch (const UsageError& e) {
    report("error: ", e);
    return kExitUsage;
  } catch (const InputError& e) {
    report("error: ", e);
    return kExitInput;
  } catch (const NumericalError& e) {
    report("error: ", e);
    return kExitNumerical;
  } catch (const IoError& e) {
    report("error: ", e);
    return kExitIo;
  } catch (const std::system_error& e) {  // std::filesystem, iostreams
    report("error: ", e);
    return kExitIo;
  } catch (const std::bad_alloc& e) {
    report("error: out of memory: ", e);
    return kExitInternal;
  } catch (const std::exception& e) {
    report("internal error: ", e);
    return kExitInternal;
  } catch (...) {
    std::cerr << "cablefit: internal error: unknown exception\n";
    return kExitInternal;
  }
}

}  // namespace cablefit::app
