// Tests of the result files (src/result_writer.h, src/atomic_file.h, src/summary.h):
//   * WriteResultHdf5 on a small hand-made result (4 samples, 3 nodes, known numbers),
//     read back by tests/h5_check.py with plain h5py (/usr/bin/python3), which checks
//     shapes, dtypes and units and returns every value as JSON; node matrices must come
//     back samples x nodes in C order (a transposed Eigen copy would fail).
//   * WriteResultCsv: header and an exact 17-digit round trip of every value.
//   * Atomic writing: an existing file survives a failing write, no "NAME.tmp.<pid>" is
//     left after success or failure, and missing or bad directories give IoError naming
//     the path.
//   * The printed summary names its numbers with their units.
// The cablefit binary is tested in cli_test.cc.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "src/atomic_file.h"
#include "src/error.h"
#include "src/result_writer.h"
#include "src/simulation.h"
#include "src/summary.h"
#include "src/version.h"
#include "tests/cli_test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace result_files_test {

namespace fs = std::filesystem;
using nlohmann::json;
using testing_support::CliTest;
using testing_support::ReadFile;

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
  SimulationResult::NodeHistory* matrices[] = {&r.node_x_m, &r.node_y_m, &r.node_vx_m_s, &r.node_vy_m_s,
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
  // The prescribed end's motion: the last node's, as in nodes/ (the matrices' last column).
  for (const auto& [top, node] : {std::pair{"top/x_m", "nodes/x_m"}, std::pair{"top/vy_m_s", "nodes/vy_m_s"}}) {
    const json& series = j["datasets"][top]["data"];
    const json& matrix = j["datasets"][node]["data"];
    ASSERT_EQ(series.size(), matrix.size()) << top;
    for (size_t i = 0; i < series.size(); ++i) EXPECT_EQ(series[i], matrix[i].back()) << top << " " << i;
  }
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
  // Provenance comments first, always three: version and commit, command line, inputs
  // (this result was made in code, so it has no input files to list).
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, std::string("# cablefit ") + kVersion + " (commit " + kGitCommit + ")");
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "# command_line: cablefit simulate x.toml");
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "# inputs (sha256  path): (none recorded)");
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
  // The shortest text that reads back exactly (the loop above): 0.1, not 0.10000000000000001.
  EXPECT_NE(ReadFile(path).find("\n0.1,"), std::string::npos);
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

}  // namespace result_files_test
}  // namespace cablefit
