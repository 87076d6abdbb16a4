// The fixture of the tests of the result files and the command line (result_files_test,
// cli_test): a fresh scratch directory per test (permissions restored before it is
// removed), shell commands run with their output captured, the cablefit binary run inside
// the scratch directory, and tests/h5_check.py, which reads an HDF5 file back with plain
// h5py and prints it as JSON.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace cablefit::testing_support {

namespace fs = std::filesystem;

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "cablefit_cli_test.XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << std::strerror(errno);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    for (const auto& e : fs::recursive_directory_iterator(dir_, ec)) {
      if (e.is_directory())
        fs::permissions(e.path(), fs::perms::owner_all, fs::perm_options::add, ec);
    }
    fs::remove_all(dir_, ec);
  }

  // Runs a shell command with stdout and stderr captured.
  CommandResult Run(const std::string& command) {
    const fs::path out = dir_ / "cmd.out", err = dir_ / "cmd.err";
    const std::string line =
        command + " >" + ShellQuote(out.string()) + " 2>" + ShellQuote(err.string());
    const int status = std::system(line.c_str());
    CommandResult r;
    r.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
    r.out = ReadFile(out);
    r.err = ReadFile(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }

  // Runs the cablefit binary (from inside dir_, so a default output lands there).
  CommandResult RunCablefit(const std::string& args) {
    return Run("cd " + ShellQuote(dir_.string()) + " && " + ShellQuote(Binary()) + " " + args);
  }

  static std::string Binary() { return CABLEFIT_BINARY_DIR "/apps/cablefit"; }

  // Names in dir (recursively) that contain ".tmp.".
  std::vector<std::string> Temporaries() const {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name.find(".tmp.") != std::string::npos) found.push_back(e.path().string());
    }
    return found;
  }

  void WriteText(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
  }

  // Runs h5_check.py on path; returns its JSON and sets *ok.
  // `cablefit fit` of the rubber payout (0.1 s) into dir_/out: its fit.json, null if it failed.
  nlohmann::json FitRubberPayout(const std::string& out) {
    const std::string experiment = CABLEFIT_SOURCE_DIR "/data/experiments/ward_rubber_payout_synthetic.toml";
    const CommandResult r = RunCablefit("fit " + ShellQuote(experiment) + " --quiet --out " + ShellQuote(out));
    EXPECT_EQ(r.exit_code, kExitOk) << r.err;
    std::ifstream in(dir_ / out / "fit.json");
    return r.exit_code == kExitOk && in ? nlohmann::json::parse(in) : nlohmann::json();
  }

  // `fit ARGS --quiet --out OUT` and its free coefficients in fit.json order ("EA CD "),
  // or "" (and a failure) if it did not exit 0.
  // The bundled synthetic payout's experiment file with its relative paths made absolute
  // (so that it can be written anywhere), `fit_keys` added to its [fit] table, and its name
  // replaced by `name` if one is given.
  static std::string BundledPayoutExperiment(const std::string& fit_keys, const std::string& name = "") {
    std::string text = ReadFile(CABLEFIT_SOURCE_DIR "/data/experiments/ward_rubber_payout_synthetic.toml");
    std::vector<std::pair<std::string, std::string>> edits = {
        {"\"../cases/", "\"" CABLEFIT_SOURCE_DIR "/data/cases/"},
        {"\"../synthetic/", "\"" CABLEFIT_SOURCE_DIR "/data/synthetic/"},
        {"\n[fit]\n", "\n[fit]\n" + fit_keys}};
    if (!name.empty()) edits.push_back({"name = \"ward_rubber_payout_synthetic\"", "name = \"" + name + "\""});
    for (const auto& [from, to] : edits) {
      const size_t at = text.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) text.replace(at, from.size(), to);
    }
    return text;
  }

  std::string FreeCoefficientsOfFit(const std::string& args, const std::string& out) {
    const CommandResult r = RunCablefit("fit " + args + " --quiet --out " + ShellQuote(out));
    EXPECT_EQ(r.exit_code, kExitOk) << args << "\n" << r.err;
    std::string names;
    if (r.exit_code != kExitOk) return names;
    const nlohmann::json fit = nlohmann::json::parse(std::ifstream(dir_ / out / "fit.json"));
    for (const nlohmann::json& p : fit["parameters"])
      if (p["free"].get<bool>() && p["coefficient"] != "time_shift") names += p["coefficient"].get<std::string>() + " ";
    return names;
  }

  nlohmann::json CheckWithH5py(const fs::path& path, bool* ok) {
    const std::string script = CABLEFIT_SOURCE_DIR "/tests/h5_check.py";
    const CommandResult r =
        Run("/usr/bin/python3 -I " + ShellQuote(script) + " " + ShellQuote(path.string()));
    *ok = r.exit_code == 0;
    EXPECT_EQ(r.exit_code, 0) << "h5_check.py failed:\n" << r.err << r.out;
    if (!*ok) return nlohmann::json();
    try {
      return nlohmann::json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "h5_check.py printed no JSON: " << e.what() << "\n" << r.out;
      *ok = false;
      return nlohmann::json();
    }
  }

  fs::path dir_;
};

#define REQUIRE_BINARY()                                                                \
  if (!fs::exists(Binary())) {                                                          \
    FAIL() << Binary() << " does not exist: build the cablefit target before cli_test"; \
  }

}  // namespace cablefit::testing_support
