// Reproducibility and provenance of the outputs (issue 5):
//   * the same inputs give bit-identical HDF5 datasets (and attributes, but for the
//     creation time, the wall time and the command line) across runs of `simulate`, and
//     across thread counts of `fit` (fit.h5; fit.json's numbers are compared in
//     cli_test's FitIsBitIdenticalAcrossThreadCounts);
//   * every output names each input file with its SHA-256, the command line and the
//     version and commit: simulate's HDF5 and CSV, fit.json and fit.h5. The digests are
//     checked against Nettle's of the files (src/sha256.h), itself tested against the
//     FIPS 180-4 vectors in report_test.
#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/result_writer.h"
#include "src/sha256.h"
#include "src/version.h"
#include "tests/binary_test.h"
#include "tests/subprocess.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace provenance_test {

namespace fs = std::filesystem;

// Every output's created_utc. Reference: the C library's gmtime_r and strftime.
std::string CLibraryUtc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

// The calendar arithmetic on dates where it could go wrong: the epoch, leap days (2000
// is a leap year, 2100 is not), the last second of a year, before 1970.
TEST(UtcTimestampTest, AgreesWithTheCLibraryOnCalendarEdges) {
  for (const std::time_t t : {std::time_t{0}, std::time_t{951782400} /* 2000-02-29 */, std::time_t{951868799},
                              std::time_t{1709164800} /* 2024-02-29 */, std::time_t{1735689599} /* 2024-12-31 23:59:59 */,
                              std::time_t{4107542399} /* 2100-02-28 23:59:59 */, std::time_t{4107542400},
                              std::time_t{-86401}, std::time_t{1798101234}}) {
    EXPECT_EQ(UtcTimestamp(std::chrono::system_clock::from_time_t(t)), CLibraryUtc(t)) << "t = " << t;
  }
}

// The clock itself: read before and after (the two differ only if a second turns between
// them), from the same clock (std::time may lag it by a tick at a second's turn).
TEST(UtcTimestampTest, IsTheCurrentTime) {
  const auto now = [] { return std::chrono::system_clock::to_time_t(std::chrono::system_clock::now()); };
  const std::string before = CLibraryUtc(now());
  const std::string stamp = UtcTimestamp();
  const std::string after = CLibraryUtc(now());
  EXPECT_TRUE(stamp == before || stamp == after) << stamp << " against " << before << " / " << after;
}
using nlohmann::json;
using testing_support::ProcessResult;
using testing_support::ReadWholeFile;

const fs::path kSource = testing_support::SourceDir();
const std::string kBinary = testing_support::CablefitBinary();
constexpr double kLimit_s = 600.0;

class ProvenanceTest : public testing_support::BinaryTest {
 protected:
  ProvenanceTest() : BinaryTest("cablefit_provenance", kLimit_s) {}
  json Digest(const fs::path& h5) const {
    const ProcessResult r = Python("h5_digest.py", {h5.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json();
  }
};

std::string Absolute(const fs::path& p) { return fs::absolute(p).lexically_normal().string(); }

// A case with a CSV winch table, so that the table's digest is recorded too.
void WriteTableCase(const fs::path& dir) {
  std::string text = ReadWholeFile(kSource / "data/cases/ward_rubber_payout.toml");
  const std::string ramp =
      "kind = \"ramp\"\nspeed_m_s = 0.61\nstart_s = 0.0\nrise_time_s = 0.7\nshape = \"cosine\"\n";
  ASSERT_NE(text.find(ramp), std::string::npos);
  text.replace(text.find(ramp), ramp.size(), "kind = \"table\"\ntable_csv = \"winch.csv\"\n");
  std::ofstream(dir / "case.toml") << text;
  std::ofstream(dir / "winch.csv") << "time_s,speed_m_s\n0.0,0.0\n0.7,0.61\n5.0,0.61\n";
}

TEST_F(ProvenanceTest, SimulateIsBitIdenticalAcrossRuns) {
  WriteTableCase(dir_);
  ASSERT_EQ(Cablefit({"simulate", "case.toml", "--out", "a.h5", "--quiet"}).exit_code, 0);
  ASSERT_EQ(Cablefit({"simulate", "case.toml", "--out", "b.h5", "--quiet"}).exit_code, 0);
  const json a = Digest(dir_ / "a.h5"), b = Digest(dir_ / "b.h5");
  ASSERT_TRUE(a.contains("nodes/tension_N")) << a.dump();
  EXPECT_EQ(a, b) << "two runs of the same case differ";
}

TEST_F(ProvenanceTest, SimulateRecordsInputDigestsCommandLineAndVersion) {
  WriteTableCase(dir_);
  ASSERT_EQ(Cablefit({"simulate", "case.toml", "--out", "r.h5", "--csv", "r.csv", "--quiet"}).exit_code, 0);
  const std::string case_line = Sha256File((dir_ / "case.toml").string()) + "  " + Absolute(dir_ / "case.toml");
  const std::string table_line = Sha256File((dir_ / "winch.csv").string()) + "  " + Absolute(dir_ / "winch.csv");

  const json h5 = Digest(dir_ / "r.h5");
  const json& root = h5["/"]["attrs"];
  EXPECT_EQ(root["input_sha256sum"], json::array({case_line, table_line}));
  EXPECT_EQ(root["cablefit_version"], kVersion);
  EXPECT_EQ(root["git_commit"], kGitCommit);

  // The command line is volatile for the digest; read it from the CSV's comments.
  const std::string csv = ReadWholeFile(dir_ / "r.csv");
  EXPECT_EQ(csv.rfind(std::string("# cablefit ") + kVersion + " (commit " + kGitCommit + ")\n", 0), 0u) << csv.substr(0, 300);
  EXPECT_NE(csv.find("# command_line: " + kBinary + " simulate case.toml --out r.h5 --csv r.csv --quiet\n"),
            std::string::npos) << csv.substr(0, 400);
  EXPECT_NE(csv.find("\n# inputs (sha256  path): " + case_line + "; " + table_line + "\n"), std::string::npos);
  // Always three comment lines, then the header: a reader may skip a fixed count.
  size_t header = 0;
  for (int k = 0; k < kCsvCommentLines; ++k) {
    EXPECT_EQ(csv.compare(header, 2, "# "), 0) << k;
    header = csv.find('\n', header) + 1;
  }
  EXPECT_EQ(csv.compare(header, 21, "time_s,top_tension_N,"), 0) << csv.substr(0, 400);
}

TEST_F(ProvenanceTest, FitIsBitIdenticalAcrossThreadCountsAndRecordsItsInputs) {
  // Five histories and eleven free parameters in Release; under the sanitizers, where
  // that fit takes 30 s, the payout (one history, seven parameters: the threads still
  // split each Jacobian's directions) at a sixth of it.
  const fs::path experiment =
      kSource / (testing_support::kSanitizedBuild ? "data/experiments/ward_rubber_payout_synthetic.toml"
                                                   : "data/experiments/meggitt_nylon_buoy_relaxation_synthetic.toml");
  for (const char* threads : {"1", "2"}) {
    const ProcessResult r =
        Cablefit({"fit", experiment.string(), "--quiet", "--threads", threads, "--out", std::string("t") + threads});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const json one = Digest(dir_ / "t1/fit.h5"), two = Digest(dir_ / "t2/fit.h5");
  ASSERT_FALSE(one.empty());
  EXPECT_EQ(one, two) << "fit.h5 differs between 1 and 2 threads";
  // and fit.json's fitted values, standard errors, final cost and iterations (two threads
  // split each Jacobian's directions, fit/experiment_cost.h, which must not change them).
  const json fit_one = json::parse(ReadWholeFile(dir_ / "t1/fit.json"));
  const json fit_two = json::parse(ReadWholeFile(dir_ / "t2/fit.json"));
  ASSERT_EQ(fit_one["parameters"].size(), fit_two["parameters"].size());
  for (size_t k = 0; k < fit_one["parameters"].size(); ++k) {
    EXPECT_EQ(fit_one["parameters"][k]["value"], fit_two["parameters"][k]["value"]) << k;
    EXPECT_EQ(fit_one["parameters"][k]["std_error"], fit_two["parameters"][k]["std_error"]) << k;
  }
  EXPECT_EQ(fit_one["solver"]["final_cost"], fit_two["solver"]["final_cost"]);
  EXPECT_EQ(fit_one["solver"]["iterations"], fit_two["solver"]["iterations"]);

  // fit.h5: the experiment and data files at the root, each case in its group.
  const std::string inputs = one["/"]["attrs"]["input_sha256sum"].get<std::string>();
  EXPECT_NE(inputs.find(Sha256File(experiment.string()) + "  " + Absolute(experiment)), std::string::npos) << inputs;
  const json fit = json::parse(ReadWholeFile(dir_ / "t1/fit.json"));
  EXPECT_EQ(fit["cablefit_version"], kVersion);
  EXPECT_EQ(fit["git_commit"], kGitCommit);
  EXPECT_NE(fit["command_line"].get<std::string>().find("--threads 1 --out t1"), std::string::npos);
  int data_files = 0;
  for (const json& f : fit["experiments"][0]["files"]) {
    EXPECT_EQ(f["sha256"], Sha256File(f["path"].get<std::string>())) << f.dump();
    data_files += f["role"] == "data";
    if (f["role"] == "data") {
      EXPECT_NE(inputs.find(f["sha256"].get<std::string>() + "  " + f["path"].get<std::string>()), std::string::npos);
    }
  }
  EXPECT_GE(data_files, 1);
  const json& group = one[fit["experiments"][0]["name"].get<std::string>()]["attrs"];
  const std::string case_path = fit["experiments"][0]["case_path"].get<std::string>();
  EXPECT_EQ(group["input_sha256sum"], json::array({Sha256File(case_path) + "  " + case_path}));
}

}  // namespace provenance_test
}  // namespace cablefit
