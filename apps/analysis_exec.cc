// fit, report, validate, check and campaign of the light `cablefit` executable: they run in
// cablefit-analysis, the executable beside it that holds every subcommand, which this
// process becomes by execv. The same process id (signals, a parent's waitpid), the same
// standard streams and exit code, and the same argv, argv[0] included, so that outputs
// record the command line as typed. Only `simulate`, `--help` and `--version` run here,
// and so never load Ceres (and its SuiteSparse, BLAS, gfortran, glog) or PLplot (and its
// fonts and shapes): 31 of the 44 shared libraries the one executable mapped at start-up
// (docs/performance.md, "Start-up").
#include <linux/limits.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "apps/command_line.h"
#include "apps/commands.h"
#include "src/error.h"

namespace cablefit::app {
namespace {

[[noreturn]] void BecomeAnalysis() {
  char self[PATH_MAX + 1];
  const ssize_t length = readlink("/proc/self/exe", self, PATH_MAX);
  if (length <= 0) throw IoError(std::string("cannot find this executable (/proc/self/exe): ") + std::strerror(errno));
  self[length] = '\0';
  std::string path(self);
  path = path.substr(0, path.rfind('/') + 1) + "cablefit-analysis";
  char** argv = KeptArguments();
  if (argv == nullptr) throw IoError("cablefit-analysis: no command line to hand on");
  // cablefit-analysis refuses to run for a caller of another version (a stale copy
  // would otherwise write its own version into the outputs): apps/command_line.h.
  setenv(kCallerVersionVariable, VersionString().c_str(), 1);
  std::cout.flush();  // nothing written here may be lost with this process image
  std::cerr.flush();
  std::fflush(nullptr);
  execv(path.c_str(), argv);
  const int error = errno;  // before anything below can change it
  throw IoError("cannot start " + path + " (fit, report and validate run there): " + std::strerror(error));
}

}  // namespace

int RunFit(const FitOptions&, const std::string&) { BecomeAnalysis(); }

void RunReport(const ReportOptions&, const std::string&, const std::vector<std::string>&) { BecomeAnalysis(); }

int RunValidate(const ValidateOptions&, const std::string&) { BecomeAnalysis(); }

int RunCampaign(const CampaignOptions&, const std::string&) { BecomeAnalysis(); }

int RunCheck(const CheckOptions&, const std::string&) { BecomeAnalysis(); }

}  // namespace cablefit::app
