// A GTest fixture for tests that run the cablefit binary (crash safety, provenance): a
// scratch directory per test as the working directory, a check that the binary was built,
// and the binary or one of the tests' Python helpers (tests/*.py) run there under a
// wall-clock limit (tests/subprocess.h).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/subprocess.h"

namespace cablefit::testing_support {

// True in the sanitizer tree (CABLEFIT_SANITIZED_TESTS, tests/CMakeLists.txt), where the
// kernel runs ~50x slower than in Release: tests of a property of whole fits (thread
// counts, SIGINT) use a cheaper experiment there, and the full-size one in Release.
inline constexpr bool kSanitizedBuild = CABLEFIT_SANITIZED_TESTS;

class BinaryTest : public ::testing::Test {
 protected:
  // prefix: of the scratch directory's name; limit_s: for every process the test runs.
  BinaryTest(const std::string& prefix, double limit_s) : scratch_(prefix), limit_s_(limit_s) {}

  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(binary_)) << binary_ << ": build the cablefit target first";
  }
  ProcessResult Cablefit(const std::vector<std::string>& args) const {
    return RunProcess(binary_, args, dir_, limit_s_);
  }
  // /usr/bin/python3 -I tests/`script` args...
  ProcessResult Python(const std::string& script, const std::vector<std::string>& args) const {
    std::vector<std::string> argv = {"-I", (SourceDir() / "tests" / script).string()};
    argv.insert(argv.end(), args.begin(), args.end());
    return RunProcess("/usr/bin/python3", argv, dir_, limit_s_);
  }

  const std::string binary_ = CablefitBinary();
  ScratchDirectory scratch_;
  const std::filesystem::path dir_ = scratch_.path();
  const double limit_s_;
};

}  // namespace cablefit::testing_support
