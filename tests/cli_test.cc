// Tests of the result files and the command line:
//   * WriteResultHdf5 on a small hand-made result (4 samples, 3 nodes, known numbers),
//     read back by tests/h5_check.py with plain h5py (/usr/bin/python3), which checks
//     shapes, dtypes and units and returns every value as JSON; node matrices must come
//     back samples x nodes in C order (a transposed Eigen copy would fail).
//   * WriteResultCsv: header and an exact 17-digit round trip of every value.
//   * Atomic writing: an existing file survives a failing write, no "NAME.tmp.<pid>" is
//     left after success or failure, and missing or bad directories give IoError naming
//     the path.
//   * The `cablefit` binary: --help, simulate --help, --version, usage errors, a missing
//     case file (kExitInput) and an unwritable --out (kExitIo). None needs Simulate.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/atomic_file.h"
#include "src/error.h"
#include "src/result_writer.h"
#include "src/simulation.h"
#include "src/summary.h"
#include "src/version.h"

namespace cablefit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kSamples = 4;
constexpr int kNodes = 3;

// Values that identify their position: sample i, node j, quantity q. Non-integers that
// need all 17 digits, so that any rounding or transposition shows.
double NodeValue(int q, int i, int j) {
  return 100.0 * q + 10.0 * i + j + 1.0 / 3.0;
}
double SampleValue(int q, int i) {
  return 1000.0 * q + i + 0.1;
}

SimulationResult MakeResult(int samples = kSamples) {
  SimulationResult r;
  r.spec.name = "unit_case";
  r.spec.description = "hand-made result";
  r.spec.source_path = "/data/cases/unit_case.toml";
  r.spec.source_text = "[case]\nname = \"unit_case\"\n# ünïcode\n";
  r.spec.numerics.integrator = IntegratorKind::kBs3;
  r.node_sigma = {0.0, 0.5, 1.0};
  std::vector<double>* series[] = {&r.time_s,
                                   &r.top_tension_N,
                                   &r.top_wall_tension_N,
                                   &r.sphere_tension_N,
                                   &r.sphere_wall_tension_N,
                                   &r.sphere_x_m,
                                   &r.sphere_y_m,
                                   &r.sphere_vx_m_s,
                                   &r.sphere_vy_m_s,
                                   &r.unstretched_length_m,
                                   &r.payout_rate_m_s,
                                   &r.stretched_length_m,
                                   &r.min_tension_N};
  for (int q = 0; q < 13; ++q) {
    for (int i = 0; i < samples; ++i) series[q]->push_back(SampleValue(q, i));
  }
  Eigen::MatrixXd* matrices[] = {&r.node_x_m, &r.node_y_m, &r.node_vx_m_s, &r.node_vy_m_s,
                                 &r.node_tension_N};
  for (int q = 0; q < 5; ++q) {
    matrices[q]->resize(samples, kNodes);
    for (int i = 0; i < samples; ++i) {
      for (int j = 0; j < kNodes; ++j) (*matrices[q])(i, j) = NodeValue(q, i, j);
    }
  }
  r.initial_top_tension_N = 123.25;
  r.slack_time_s = 0.5;
  r.first_slack_time_s = 0.25;
  r.max_node_y_m = -0.75;
  r.stats.steps = 1234;
  r.stats.rejected_steps = 5;
  r.stats.rhs_evaluations = 3702;
  r.stats.min_step_s = 1e-4;
  r.stats.max_step_s = 2e-3;
  r.wall_time_s = 0.125;
  r.warnings = {"first warning", "second warning"};
  return r;
}

const char* const kSeriesNames[13] = {"time_s",
                                      "top/tension_N",
                                      "top/wall_tension_N",
                                      "sphere/tension_N",
                                      "sphere/wall_tension_N",
                                      "sphere/x_m",
                                      "sphere/y_m",
                                      "sphere/vx_m_s",
                                      "sphere/vy_m_s",
                                      "winch/unstretched_length_m",
                                      "winch/payout_rate_m_s",
                                      "cable/stretched_length_m",
                                      "cable/min_tension_N"};
const char* const kMatrixNames[5] = {"nodes/x_m", "nodes/y_m", "nodes/vx_m_s", "nodes/vy_m_s",
                                     "nodes/tension_N"};

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ShellQuote(const std::string& s) {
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

  // `cablefit fit` of the rubber payout (0.1 s) into dir_/out: its fit.json, null if it failed.
  json FitRubberPayout(const std::string& out) {
    const std::string experiment = CABLEFIT_SOURCE_DIR "/data/experiments/ward_rubber_payout_synthetic.toml";
    const CommandResult r =
        RunCablefit("fit " + ShellQuote(experiment) + " --quiet --out " + ShellQuote(out));
    EXPECT_EQ(r.exit_code, kExitOk) << r.err;
    std::ifstream in(dir_ / out / "fit.json");
    return r.exit_code == kExitOk && in ? json::parse(in) : json();
  }

  // Runs h5_check.py on path; returns its JSON and sets *ok.
  json CheckWithH5py(const fs::path& path, bool* ok) {
    const std::string script = CABLEFIT_SOURCE_DIR "/tests/h5_check.py";
    const CommandResult r =
        Run("/usr/bin/python3 -I " + ShellQuote(script) + " " + ShellQuote(path.string()));
    *ok = r.exit_code == 0;
    EXPECT_EQ(r.exit_code, 0) << "h5_check.py failed:\n" << r.err << r.out;
    if (!*ok) return json();
    try {
      return json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "h5_check.py printed no JSON: " << e.what() << "\n" << r.out;
      *ok = false;
      return json();
    }
  }

  fs::path dir_;
};

#define REQUIRE_BINARY()                                                                \
  if (!fs::exists(Binary())) {                                                          \
    FAIL() << Binary() << " does not exist: build the cablefit target before cli_test"; \
  }

// ---------------------------------------------------------------------------------------
// HDF5

TEST_F(CliTest, Hdf5ReadsBackWithPlainH5py) {
  const SimulationResult r = MakeResult();
  const fs::path path = dir_ / "result.h5";
  WriteResultHdf5(r, path.string(), "cablefit simulate 'my case.toml'");
  ASSERT_TRUE(fs::exists(path));
  EXPECT_TRUE(Temporaries().empty());

  bool ok = false;
  const json j = CheckWithH5py(path, &ok);
  ASSERT_TRUE(ok);
  EXPECT_EQ(j["samples"], kSamples);
  EXPECT_EQ(j["nodes"], kNodes);

  for (int q = 0; q < 13; ++q) {
    const json& d = j["datasets"][kSeriesNames[q]];
    ASSERT_EQ(d["shape"], json::array({kSamples})) << kSeriesNames[q];
    for (int i = 0; i < kSamples; ++i) {
      EXPECT_EQ(d["data"][i].get<double>(), SampleValue(q, i)) << kSeriesNames[q] << " " << i;
    }
  }
  EXPECT_EQ(j["datasets"]["time_s"]["units"], "s");
  EXPECT_EQ(j["datasets"]["sphere/vx_m_s"]["units"], "m/s");
  EXPECT_EQ(j["datasets"]["top/tension_N"]["units"], "N");
  EXPECT_EQ(j["datasets"]["nodes/sigma"]["data"], json::array({0.0, 0.5, 1.0}));

  for (int q = 0; q < 5; ++q) {
    const json& d = j["datasets"][kMatrixNames[q]];
    ASSERT_EQ(d["shape"], json::array({kSamples, kNodes})) << kMatrixNames[q];
    for (int i = 0; i < kSamples; ++i) {
      for (int k = 0; k < kNodes; ++k) {
        EXPECT_EQ(d["data"][i][k].get<double>(), NodeValue(q, i, k))
            << kMatrixNames[q] << "[" << i << "][" << k << "]";
      }
    }
  }

  const json& a = j["attrs"];
  EXPECT_EQ(a["format"], "cablefit-result");
  EXPECT_EQ(a["format_version"], 1.0);
  EXPECT_EQ(a["case_name"], "unit_case");
  EXPECT_EQ(a["case_path"], "/data/cases/unit_case.toml");
  EXPECT_EQ(a["case_text"], r.spec.source_text);  // UTF-8 survives
  EXPECT_EQ(a["cablefit_version"], kVersion);
  EXPECT_EQ(a["git_commit"], kGitCommit);
  EXPECT_EQ(a["command_line"], "cablefit simulate 'my case.toml'");
  EXPECT_EQ(a["initial_top_tension_N"], 123.25);
  EXPECT_EQ(a["slack_time_s"], 0.5);
  EXPECT_EQ(a["first_slack_time_s"], 0.25);
  EXPECT_EQ(a["max_node_y_m"], -0.75);
  EXPECT_EQ(a["wall_time_s"], 0.125);
  EXPECT_EQ(a["warnings"], json::array({"first warning", "second warning"}));

  const json& g = j["integrator"];
  EXPECT_EQ(g["name"], "bs3");
  EXPECT_EQ(g["steps"], 1234);
  EXPECT_EQ(g["rejected_steps"], 5);
  EXPECT_EQ(g["rhs_evaluations"], 3702);
  EXPECT_EQ(g["min_step_s"], 1e-4);
  EXPECT_EQ(g["max_step_s"], 2e-3);
}

TEST_F(CliTest, Hdf5EmptyResultAndNoWarningsAndNaN) {
  SimulationResult r = MakeResult(0);
  r.warnings.clear();
  r.first_slack_time_s = kNotGiven;
  const fs::path path = dir_ / "empty.h5";
  WriteResultHdf5(r, path.string());
  bool ok = false;
  const json j = CheckWithH5py(path, &ok);
  ASSERT_TRUE(ok);
  EXPECT_EQ(j["datasets"]["nodes/x_m"]["shape"], json::array({0, kNodes}));
  EXPECT_EQ(j["datasets"]["time_s"]["shape"], json::array({0}));
  EXPECT_EQ(j["attrs"]["warnings"], json::array());
  EXPECT_TRUE(j["attrs"]["first_slack_time_s"].is_null());  // NaN
  EXPECT_EQ(j["attrs"]["command_line"], "");
}

TEST_F(CliTest, Hdf5ReplacesAnExistingFile) {
  const fs::path path = dir_ / "result.h5";
  WriteText(path, "old contents");
  WriteResultHdf5(MakeResult(), path.string());
  EXPECT_NE(ReadFile(path), "old contents");
  EXPECT_EQ(ReadFile(path).substr(1, 3), "HDF");
  EXPECT_TRUE(Temporaries().empty());
}

// H5Fcreate itself fails (the temporary name is taken by a directory): one IoError with
// HDF5's reason, nothing printed by HDF5, the existing file untouched.
TEST_F(CliTest, Hdf5LibraryErrorIsOneMessageAndKeepsExistingFile) {
  const fs::path path = dir_ / "result.h5";
  WriteText(path, "old contents");
  const fs::path blocker = TemporaryPathFor(path.string());
  fs::create_directory(blocker);
  testing::internal::CaptureStderr();
  try {
    WriteResultHdf5(MakeResult(), path.string());
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("HDF5"), std::string::npos) << message;
  }
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "") << "HDF5 printed its error stack";
  EXPECT_EQ(ReadFile(path), "old contents");
  fs::remove(blocker);
  EXPECT_TRUE(Temporaries().empty());
}

TEST_F(CliTest, InconsistentShapesAreRejectedBeforeWriting) {
  SimulationResult r = MakeResult();
  r.node_tension_N.resize(kNodes, kSamples);  // transposed
  const fs::path path = dir_ / "result.h5";
  WriteText(path, "old contents");
  try {
    WriteResultHdf5(r, path.string());
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("node_tension_N"), std::string::npos) << e.what();
  }
  r = MakeResult();
  r.sphere_vy_m_s.pop_back();
  EXPECT_THROW(WriteResultCsv(r, (dir_ / "result.csv").string()), std::invalid_argument);
  EXPECT_EQ(ReadFile(path), "old contents");
  EXPECT_FALSE(fs::exists(dir_ / "result.csv"));
  EXPECT_TRUE(Temporaries().empty());
}

// ---------------------------------------------------------------------------------------
// CSV

TEST_F(CliTest, CsvHeaderAndExactValues) {
  const SimulationResult r = MakeResult();
  const fs::path path = dir_ / "result.csv";
  WriteResultCsv(r, path.string(), "cablefit simulate x.toml");
  EXPECT_TRUE(Temporaries().empty());
  std::istringstream in(ReadFile(path));
  std::string line;
  // Provenance comments first: version and commit, command line (this result was made in
  // code, so it has no input files to list).
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, std::string("# cablefit ") + kVersion + " (commit " + kGitCommit + ")");
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "# command_line: cablefit simulate x.toml");
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line,
            "time_s,top_tension_N,top_wall_tension_N,sphere_tension_N,sphere_wall_tension_N,"
            "sphere_x_m,sphere_y_m,sphere_vx_m_s,sphere_vy_m_s,unstretched_length_m,"
            "payout_rate_m_s,stretched_length_m,min_tension_N");
  int row = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(row, kSamples);
    std::istringstream fields(line);
    std::string field;
    int q = 0;
    while (std::getline(fields, field, ',')) {
      ASSERT_LT(q, 13) << line;
      EXPECT_EQ(std::strtod(field.c_str(), nullptr), SampleValue(q, row))
          << "row " << row << " column " << q << ": " << field;
      ++q;
    }
    EXPECT_EQ(q, 13) << line;
    ++row;
  }
  EXPECT_EQ(row, kSamples);
  // 17 significant digits: 0.1 is written as 0.10000000000000001.
  EXPECT_NE(ReadFile(path).find("\n0.10000000000000001,"), std::string::npos);
}

// ---------------------------------------------------------------------------------------
// Atomic writing

TEST_F(CliTest, FailingWriteKeepsExistingFileAndRemovesTemporary) {
  const fs::path path = dir_ / "result.h5";
  WriteText(path, "old contents");
  std::string seen_temporary;
  EXPECT_THROW(WriteFileAtomically(path.string(),
                                   [&](const std::string& temporary) {
                                     seen_temporary = temporary;
                                     std::ofstream(temporary) << "half a fi";
                                     throw std::runtime_error("interrupted midway");
                                   }),
               std::runtime_error);
  EXPECT_EQ(seen_temporary, path.string() + ".tmp." + std::to_string(::getpid()));
  EXPECT_EQ(ReadFile(path), "old contents");
  EXPECT_TRUE(Temporaries().empty());
}

TEST_F(CliTest, SuccessfulWritesLeaveOnlyTheFinalFiles) {
  const SimulationResult r = MakeResult();
  WriteResultHdf5(r, (dir_ / "a.h5").string());
  WriteResultCsv(r, (dir_ / "a.csv").string());
  WriteFileAtomically((dir_ / "a.txt").string(), std::string_view("text"));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a.csv", "a.h5", "a.txt"}));
  EXPECT_EQ(ReadFile(dir_ / "a.txt"), "text");
}

TEST_F(CliTest, MissingDirectoryIsAnIoErrorNamingThePath) {
  const std::string path = (dir_ / "no_such_dir" / "result.h5").string();
  for (int which = 0; which < 2; ++which) {
    try {
      if (which == 0) WriteResultHdf5(MakeResult(), path);
      if (which == 1) WriteResultCsv(MakeResult(), path);
      ADD_FAILURE() << "no exception";
    } catch (const IoError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "no_such_dir"));
}

TEST_F(CliTest, TargetThatIsADirectoryIsAnIoError) {
  const fs::path path = dir_ / "result.h5";
  fs::create_directory(path);
  try {
    WriteResultHdf5(MakeResult(), path.string());
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Is a directory"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(path));
  EXPECT_TRUE(Temporaries().empty());
}

TEST_F(CliTest, UnwritableDirectoryKeepsExistingFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  const fs::path sub = dir_ / "readonly";
  fs::create_directory(sub);
  const fs::path path = sub / "result.csv";
  WriteText(path, "old contents");
  fs::permissions(sub, fs::perms::owner_read | fs::perms::owner_exec);
  try {
    WriteResultCsv(MakeResult(), path.string());
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Permission denied"), std::string::npos) << e.what();
  }
  fs::permissions(sub, fs::perms::owner_all);
  EXPECT_EQ(ReadFile(path), "old contents");
  EXPECT_TRUE(Temporaries().empty());
}

// ---------------------------------------------------------------------------------------
// Summary

TEST_F(CliTest, SummaryNamesTheNumbersWithUnits) {
  SimulationResult r = MakeResult();
  r.top_tension_N = {10.0, 30.0, 5.0, 20.0};
  r.max_node_y_m = 0.02;
  const std::string s = FormatSummary(r);
  EXPECT_NE(s.find("123.25 N"), std::string::npos) << s;           // initial
  EXPECT_NE(s.find("5 N at t = 2.1 s"), std::string::npos) << s;   // min
  EXPECT_NE(s.find("30 N at t = 1.1 s"), std::string::npos) << s;  // max
  EXPECT_NE(s.find("20 N at t = 3.1 s"), std::string::npos) << s;  // final
  EXPECT_NE(s.find("0.5 s, first at t = 0.25 s"), std::string::npos) << s;
  EXPECT_NE(s.find("1234 (rejected 5)"), std::string::npos) << s;
  EXPECT_NE(s.find("3702"), std::string::npos) << s;
  EXPECT_NE(s.find("above the water surface"), std::string::npos) << s;
  EXPECT_NE(s.find("warning: second warning"), std::string::npos) << s;
  EXPECT_NO_THROW(FormatSummary(MakeResult(0)));
}

// ---------------------------------------------------------------------------------------
// The cablefit binary

TEST_F(CliTest, HelpExitsZeroAndMentionsCase) {
  REQUIRE_BINARY();
  const CommandResult top = RunCablefit("--help");
  EXPECT_EQ(top.exit_code, kExitOk) << top.err;
  EXPECT_NE(top.out.find("simulate"), std::string::npos) << top.out;
  EXPECT_NE(top.out.find("CASE"), std::string::npos) << top.out;

  const CommandResult sub = RunCablefit("simulate --help");
  EXPECT_EQ(sub.exit_code, kExitOk) << sub.err;
  EXPECT_NE(sub.out.find("CASE"), std::string::npos) << sub.out;
  EXPECT_NE(sub.out.find("--out"), std::string::npos) << sub.out;
  EXPECT_NE(sub.out.find("--csv"), std::string::npos) << sub.out;
  EXPECT_NE(sub.out.find("--quiet"), std::string::npos) << sub.out;
}

TEST_F(CliTest, VersionPrintsVersionAndCommit) {
  REQUIRE_BINARY();
  const CommandResult r = RunCablefit("--version");
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_NE(r.out.find(kVersion), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(kGitCommit), std::string::npos) << r.out;
}

TEST_F(CliTest, UsageErrorsExitWithUsageCode) {
  REQUIRE_BINARY();
  EXPECT_EQ(RunCablefit("").exit_code, kExitUsage);
  EXPECT_EQ(RunCablefit("simulate").exit_code, kExitUsage);  // CASE is required
  EXPECT_EQ(RunCablefit("simulate x.toml --no-such-option").exit_code, kExitUsage);
  EXPECT_EQ(RunCablefit("no-such-command").exit_code, kExitUsage);
  EXPECT_EQ(RunCablefit("simulate x.toml --out same.h5 --csv same.h5").exit_code, kExitUsage);
}

TEST_F(CliTest, MissingCaseFileIsAnInputError) {
  REQUIRE_BINARY();
  const std::string missing = (dir_ / "no_such_case.toml").string();
  const CommandResult r = RunCablefit("simulate " + ShellQuote(missing));
  EXPECT_EQ(r.exit_code, kExitInput) << r.out << r.err;
  EXPECT_EQ(r.err.rfind("cablefit: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("no_such_case.toml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "no_such_case.h5"));
  EXPECT_TRUE(Temporaries().empty());
}

TEST_F(CliTest, UnwritableOutputFailsBeforeSimulating) {
  REQUIRE_BINARY();
  const fs::path case_path = dir_ / "case.toml";
  WriteText(case_path, "this is not even read\n");
  const std::string out = (dir_ / "missing_dir" / "r.h5").string();
  const CommandResult r =
      RunCablefit("simulate " + ShellQuote(case_path.string()) + " --out " + ShellQuote(out));
  EXPECT_EQ(r.exit_code, kExitIo) << r.out << r.err;
  EXPECT_EQ(r.err.rfind("cablefit: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
}

TEST_F(CliTest, SimulatesABundledCaseEndToEnd) {
  REQUIRE_BINARY();
  const std::string case_path = CABLEFIT_SOURCE_DIR "/data/cases/ward_rubber_payout.toml";
  const fs::path out = dir_ / "payout.h5", csv = dir_ / "payout.csv";
  const CommandResult r = RunCablefit("simulate " + ShellQuote(case_path) + " --out " +
                                      ShellQuote(out.string()) + " --csv " + ShellQuote(csv.string()));
  ASSERT_EQ(r.exit_code, kExitOk) << r.out << r.err;
  EXPECT_NE(r.out.find("initial top tension"), std::string::npos) << r.out;
  bool ok = false;
  const json j = CheckWithH5py(out, &ok);
  ASSERT_TRUE(ok);
  EXPECT_TRUE(fs::exists(csv));
  EXPECT_TRUE(Temporaries().empty());
}

TEST_F(CliTest, DivergingRunExitsNumericalAndWritesNothing) {
  REQUIRE_BINARY();
  // RK4 at a 0.01 s step on the nylon reel-in is ~6x beyond its stability limit.
  const std::string case_path = CABLEFIT_SOURCE_DIR "/data/cases/ward_nylon_reelin.toml";
  const fs::path out = dir_ / "diverged.h5", csv = dir_ / "diverged.csv";
  const CommandResult r = RunCablefit("simulate " + ShellQuote(case_path) + " --step-s 0.01 --out " +
                                      ShellQuote(out.string()) + " --csv " + ShellQuote(csv.string()));
  EXPECT_EQ(r.exit_code, kExitNumerical) << r.out << r.err;
  EXPECT_NE(r.err.find("diverged at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("node"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(csv));
  EXPECT_TRUE(Temporaries().empty());
}

TEST_F(CliTest, NumericsOverridesAreValidated) {
  REQUIRE_BINARY();
  const std::string case_path = CABLEFIT_SOURCE_DIR "/data/cases/ward_rubber_payout.toml";
  EXPECT_EQ(RunCablefit("simulate " + ShellQuote(case_path) + " --nodes 2").exit_code, kExitUsage);
  EXPECT_EQ(RunCablefit("simulate " + ShellQuote(case_path) + " --integrator euler").exit_code, kExitUsage);
  EXPECT_EQ(RunCablefit("simulate " + ShellQuote(case_path) + " --step-s -1").exit_code, kExitUsage);
}

TEST_F(CliTest, FitWritesJsonAndHdf5) {
  REQUIRE_BINARY();
  const std::string experiment = CABLEFIT_SOURCE_DIR "/data/experiments/ward_rubber_payout_synthetic.toml";
  const fs::path out = dir_ / "fit_out";
  const CommandResult r = RunCablefit("fit " + ShellQuote(experiment) + " --out " + ShellQuote(out.string()));
  ASSERT_EQ(r.exit_code, kExitOk) << r.out << r.err;
  EXPECT_NE(r.out.find("iteration"), std::string::npos) << r.out;  // progress per iteration
  std::ifstream in(out / "fit.json");
  const json j = json::parse(in);
  EXPECT_TRUE(j["solver"]["converged"].get<bool>());
  bool saw_ea = false;
  for (const json& p : j["parameters"]) {
    if (p["coefficient"] == "EA") {
      saw_ea = true;
      EXPECT_GT(p["std_error"].get<double>(), 0.0);
      EXPECT_LT(p["ci95"][0].get<double>(), p["value"].get<double>());
      // The interval as fit.json says it was formed (this set gives its sigma: normal).
      EXPECT_NEAR(p["ci95"][1].get<double>() - p["value"].get<double>(),
                  j["interval"]["factor"].get<double>() * p["std_error"].get<double>(), 1e-12 * p["value"].get<double>());
    }
    if (p["coefficient"] == "Cn") {
      EXPECT_TRUE(p["std_error"].is_null());  // not identifiable in a vertical test
    }
  }
  EXPECT_TRUE(saw_ea);
  EXPECT_EQ(j["interval"]["level"], 0.95);
  EXPECT_EQ(j["interval"]["distribution"], "normal");
  EXPECT_TRUE(j["interval"]["dof"].is_null());
  EXPECT_NEAR(j["interval"]["factor"].get<double>(), 1.959963984540054, 1e-13);
  EXPECT_FALSE(j["warnings"].empty());
  const CommandResult h5 = Run("/usr/bin/python3 -I -c " +
                               ShellQuote("import h5py,sys; f=h5py.File(sys.argv[1]); g=f['ward_rubber_payout_synthetic']; "
                                          "print(g['top/tension_N'].shape[0], f.attrs['format'])") +
                               " " + ShellQuote((out / "fit.h5").string()));
  EXPECT_EQ(h5.exit_code, 0) << h5.err;
  EXPECT_NE(h5.out.find("cablefit-results"), std::string::npos) << h5.out;
  EXPECT_TRUE(Temporaries().empty());
}

TEST_F(CliTest, FitArgumentErrors) {
  REQUIRE_BINARY();
  const std::string experiment = CABLEFIT_SOURCE_DIR "/data/experiments/ward_rubber_payout_synthetic.toml";
  EXPECT_EQ(RunCablefit("fit " + ShellQuote(experiment) + " --free XX").exit_code, kExitUsage);
  EXPECT_EQ(RunCablefit("fit " + ShellQuote(experiment) + " --free CD --fix CD").exit_code, kExitUsage);
  EXPECT_EQ(RunCablefit("fit " + ShellQuote(experiment) + " --bound CD=abc:1").exit_code, kExitUsage);
  const CommandResult inverted = RunCablefit("fit " + ShellQuote(experiment) + " --bound CD=0.8:0.2 --out x");
  EXPECT_EQ(inverted.exit_code, kExitInput) << inverted.err;
  EXPECT_NE(inverted.err.find("CD"), std::string::npos) << inverted.err;
  const CommandResult missing = RunCablefit("fit no_such_experiment.toml --out x");
  EXPECT_EQ(missing.exit_code, kExitInput) << missing.err;
  EXPECT_NE(missing.err.find("no_such_experiment.toml"), std::string::npos) << missing.err;
}

TEST_F(CliTest, FitThatDoesNotConvergeExitsNumericalAndStillWrites) {
  REQUIRE_BINARY();
  const std::string experiment = CABLEFIT_SOURCE_DIR "/data/experiments/ward_nylon_reelin_synthetic.toml";
  const fs::path out = dir_ / "fit_out";
  const CommandResult r =
      RunCablefit("fit " + ShellQuote(experiment) + " --max-iterations 1 --quiet --out " + ShellQuote(out.string()));
  EXPECT_EQ(r.exit_code, kExitNumerical) << r.out << r.err;
  EXPECT_NE(r.err.find("did not converge"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "fit.json"));
  EXPECT_TRUE(fs::exists(out / "fit.h5"));
}

}  // namespace
// cablefit report / validate: their bad inputs are one error line each, with the exit
// code of its kind, and no report is left behind.
TEST_F(CliTest, ReportAndValidateBadInputs) {
  REQUIRE_BINARY();
  const std::string handbook = ShellQuote(CABLEFIT_SOURCE_DIR "/data/handbook.toml");
  // A directory without fit.json.
  CommandResult r = RunCablefit("report " + ShellQuote(dir_.string()) + " --handbook " + handbook + " --out rep");
  EXPECT_EQ(r.exit_code, kExitInput) << r.out << r.err;
  EXPECT_NE(r.err.find("fit.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "rep" / "index.html"));
  // A fit.json that is not JSON, and one of another format.
  fs::create_directories(dir_ / "bad");
  WriteText(dir_ / "bad" / "fit.json", "{ not json\n");
  r = RunCablefit("report bad --handbook " + handbook + " --out rep");
  EXPECT_EQ(r.exit_code, kExitInput) << r.err;
  EXPECT_NE(r.err.find("not valid JSON"), std::string::npos) << r.err;
  WriteText(dir_ / "bad" / "fit.json", "{\"format\": \"something-else\"}\n");
  r = RunCablefit("report bad --handbook " + handbook + " --out rep");
  EXPECT_EQ(r.exit_code, kExitInput) << r.err;
  EXPECT_NE(r.err.find("cablefit-fit"), std::string::npos) << r.err;
  // A missing handbook file names itself.
  r = RunCablefit("report bad --handbook no_such_handbook.toml --out rep");
  EXPECT_EQ(r.exit_code, kExitInput) << r.err;
  EXPECT_NE(r.err.find("no_such_handbook.toml"), std::string::npos) << r.err;
  // validate: an unknown experiment name is a usage error; an empty directory an input error.
  r = RunCablefit("validate --experiments " + ShellQuote(CABLEFIT_SOURCE_DIR "/data/experiments") +
                  " --only no_such_experiment --handbook " + handbook + " --out rep");
  EXPECT_EQ(r.exit_code, kExitUsage) << r.err;
  EXPECT_NE(r.err.find("no_such_experiment"), std::string::npos) << r.err;
  fs::create_directories(dir_ / "empty");
  r = RunCablefit("validate --experiments empty --handbook " + handbook + " --out rep");
  EXPECT_EQ(r.exit_code, kExitInput) << r.err;
  EXPECT_NE(r.err.find("no experiment files"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "rep" / "index.html"));
}

// A fit.json edited into shapes cablefit never writes: each is an input error naming the
// field (exit 2), never a crash, an internal error or a report built on a silent default.
// Reference: a real fit.json of the rubber payout (0.1 s to fit), mutated one field at a time.
TEST_F(CliTest, ReportRejectsMalformedFitJson) {
  REQUIRE_BINARY();
  const std::string handbook = ShellQuote(CABLEFIT_SOURCE_DIR "/data/handbook.toml");
  const json good = FitRubberPayout("good");
  ASSERT_FALSE(good.is_null());
  CommandResult r;
  struct Case {
    const char* what;
    std::function<void(json&)> edit;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"ci95 empty", [](json& j) { j["parameters"][0]["ci95"] = json::array(); }, "ci95"},
      {"ci95 null", [](json& j) { j["parameters"][0]["ci95"] = nullptr; }, "ci95"},
      {"matrix rows", [](json& j) { j["correlation"]["matrix"].push_back(json::array({1.0, 0.0})); }, "matrix"},
      {"no matrix", [](json& j) { j["correlation"].erase("matrix"); }, "matrix"},
      {"coefficient as text", [](json& j) { j["experiments"][0]["coefficients"]["CD"] = "0.5"; }, "CD"},
      {"coefficient null", [](json& j) { j["experiments"][0]["coefficients"]["EA"] = nullptr; }, "EA"},
      {"no experiments", [](json& j) { j["experiments"] = json::array(); }, "no experiments"},
      {"iterations huge", [](json& j) { j["solver"]["iterations"] = 1e30; }, "iterations"},
      {"label not text", [](json& j) { j["experiments"][0]["histories"][0]["label"] = 3; }, "label"},
  };
  for (const Case& c : cases) {
    json edited = good;
    c.edit(edited);
    fs::create_directories(dir_ / "edited");
    WriteText(dir_ / "edited" / "fit.json", edited.dump());
    r = RunCablefit("report edited --quiet --handbook " + handbook + " --out rep");
    EXPECT_EQ(r.exit_code, kExitInput) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.what << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "rep" / "index.html")) << c.what;
  }
  // The unedited one reports (the cases above fail for their edit, not for the set-up).
  r = RunCablefit("report good --quiet --handbook " + handbook + " --out rep");
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "rep" / "index.html"));
}

// A fit.json of a version that recorded neither numerics nor input digests still
// reports, and the report says what it had to do without them (fit/fit_json.h reads
// both as absent). Reference: the warnings' wording in apps/report_builder.cc.
TEST_F(CliTest, ReportOfAnEarlierFitJsonSaysWhatItLacks) {
  REQUIRE_BINARY();
  const std::string handbook = ShellQuote(CABLEFIT_SOURCE_DIR "/data/handbook.toml");
  json older = FitRubberPayout("fit");
  ASSERT_FALSE(older.is_null());
  older["experiments"][0].erase("numerics");
  older["experiments"][0].erase("files");
  fs::create_directories(dir_ / "older");
  WriteText(dir_ / "older" / "fit.json", older.dump());
  const CommandResult r = RunCablefit("report older --quiet --handbook " + handbook + " --out rep");
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  std::ifstream markdown(dir_ / "rep" / "report.md");
  const std::string report((std::istreambuf_iterator<char>(markdown)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("fit.json records no numerics"), std::string::npos) << report;
  EXPECT_NE(report.find("fit.json records no input digests"), std::string::npos) << report;
}

// The same fit on one and on two threads gives the same numbers, bit for bit: two threads
// split each Jacobian's directions (fit/experiment_cost.h), which must not change them.
// Reference: the one-thread run; exact equality of every fitted value and the final cost.
TEST_F(CliTest, FitIsBitIdenticalAcrossThreadCounts) {
  REQUIRE_BINARY();
  const std::string experiment =
      ShellQuote(CABLEFIT_SOURCE_DIR "/data/experiments/meggitt_nylon_buoy_relaxation_synthetic.toml");
  json runs[2];
  for (int t = 1; t <= 2; ++t) {
    const std::string out = "threads" + std::to_string(t);
    const CommandResult r = RunCablefit("fit " + experiment + " --quiet --threads " + std::to_string(t) + " --out " + out);
    ASSERT_EQ(r.exit_code, kExitOk) << r.err;
    std::ifstream in(dir_ / out / "fit.json");
    runs[t - 1] = json::parse(in);
  }
  ASSERT_EQ(runs[0]["parameters"].size(), runs[1]["parameters"].size());
  for (size_t k = 0; k < runs[0]["parameters"].size(); ++k) {
    EXPECT_EQ(runs[0]["parameters"][k]["value"], runs[1]["parameters"][k]["value"]) << k;
    EXPECT_EQ(runs[0]["parameters"][k]["std_error"], runs[1]["parameters"][k]["std_error"]) << k;
  }
  EXPECT_EQ(runs[0]["solver"]["final_cost"], runs[1]["solver"]["final_cost"]);
  EXPECT_EQ(runs[0]["solver"]["iterations"], runs[1]["solver"]["iterations"]);
}

}  // namespace cablefit
