// Crash safety of the real binary (the brief: "an interrupted run never leaves a corrupt
// file"; issue 5, "Crash safety"):
//   * SIGKILL while `cablefit simulate` or `cablefit fit` writes. The test watches for the
//     temporary NAME.tmp.<pid> (src/atomic_file.h) to appear, so the kill lands inside the
//     write, then kills after 0 to a few milliseconds. Afterwards the final name holds the
//     earlier result byte for byte (the rename had not happened) or, if the kill came
//     after the rename, a complete new file (it parses; h5py reads every dataset).
//   * SIGINT during a fit stops it at the next iteration: exit 130, and fit.json and fit.h5
//     are written with the best parameters so far, marked "interrupted": true and not
//     converged, with fewer iterations than the uninterrupted fit's.
//   * A second SIGINT ends the process at once, and the earlier outputs survive it.
#include <gtest/gtest.h>
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "src/error.h"
#include "tests/binary_test.h"
#include "tests/subprocess.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace crash_safety_test {

namespace fs = std::filesystem;
using testing_support::Process;
using testing_support::ProcessResult;
using testing_support::ReadWholeFile;
using testing_support::RunProcess;

const fs::path kSource = testing_support::SourceDir();
const std::string kBinary = testing_support::CablefitBinary();
constexpr double kLimit_s = 300.0;  // generous: the sanitizer build is ~10x slower

class CrashSafetyTest : public testing_support::BinaryTest {
 protected:
  CrashSafetyTest() : BinaryTest("cablefit_crash", kLimit_s) {}
  void SetUp() override {
    BinaryTest::SetUp();
    // The payout case sampled every 0.2 ms: 25001 samples, a ~12 MB HDF5 file whose
    // writing takes long enough to be hit.
    std::string text = ReadWholeFile(kSource / "data/cases/ward_rubber_payout.toml");
    const std::string from = "sample_interval_s = 0.01";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "sample_interval_s = 0.0002");
    std::ofstream(dir_ / "case.toml") << text;
  }

  // True if h5py opens `path` and reads every dataset of a simulation result.
  bool CompleteHdf5(const fs::path& path) const { return Python("h5_check.py", {path.string()}).exit_code == 0; }
};

// Kills `args` with SIGKILL `delay_ms` after the temporary of `output` appears; returns
// whether the kill landed before the rename.
bool KillWhileWriting(const std::vector<std::string>& args, const fs::path& dir, const fs::path& output,
                      int delay_ms) {
  Process p(kBinary, args, dir);
  const fs::path temporary = output.string() + ".tmp." + std::to_string(p.pid());
  if (p.WaitUntil([&] { return fs::exists(temporary); }, kLimit_s)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    p.Signal(SIGKILL);
  }
  const ProcessResult r = p.Wait(kLimit_s);
  EXPECT_FALSE(r.timed_out);
  // Decided once the process is dead: its temporary is still there only if the kill came
  // before the rename (which removes that name).
  return fs::exists(temporary);
}

TEST_F(CrashSafetyTest, SigkillDuringSimulateKeepsTheEarlierResult) {
  const ProcessResult earlier = Cablefit({"simulate", "case.toml", "--out", "result.h5", "--quiet"});
  ASSERT_EQ(earlier.exit_code, 0) << earlier.err;
  ASSERT_GT(fs::file_size(dir_ / "result.h5"), 1000000u);

  // Kill until four kills have landed inside the write (at most 16 tries). Each trial's
  // "earlier result" is what the name held before it: a kill after the rename leaves a
  // new complete file there for the next trial.
  std::string before = ReadWholeFile(dir_ / "result.h5");
  const int delays_ms[] = {0, 1, 2, 4, 8};
  int hits = 0;
  for (int attempt = 0; attempt < 16 && hits < 4; ++attempt) {
    const int delay_ms = delays_ms[attempt % 5];
    const bool hit = KillWhileWriting({"simulate", "case.toml", "--out", "result.h5", "--quiet"}, dir_,
                                      dir_ / "result.h5", delay_ms);
    hits += hit;
    const std::string now = ReadWholeFile(dir_ / "result.h5");
    if (hit) {
      EXPECT_TRUE(now == before) << "delay " << delay_ms << " ms: the kill came before the rename, yet result.h5 changed";
    } else if (now != before) {
      // The kill came after the rename: the new file must be complete.
      EXPECT_TRUE(CompleteHdf5(dir_ / "result.h5")) << "delay " << delay_ms << " ms: result.h5 is incomplete";
    }
    before = now;
  }
  // The test means something only if kills landed inside the write.
  EXPECT_GE(hits, 4) << "too few kills landed while result.h5 was being written";
  EXPECT_TRUE(CompleteHdf5(dir_ / "result.h5"));
}

TEST_F(CrashSafetyTest, SigkillDuringFitKeepsTheEarlierOutputs) {
  const std::string experiment = (kSource / "data/experiments/ward_rubber_payout_synthetic.toml").string();
  const std::vector<std::string> args = {"fit", experiment, "--quiet", "--out", "fit"};
  const ProcessResult earlier = Cablefit(args);
  ASSERT_EQ(earlier.exit_code, 0) << earlier.err;
  const std::string json_bytes = ReadWholeFile(dir_ / "fit/fit.json");
  const std::string h5_bytes = ReadWholeFile(dir_ / "fit/fit.h5");

  // Kills the fit inside the write of `output`; then each file is the earlier one or a
  // complete new one. Returns whether the kill came before the rename.
  auto kill_and_check = [&](const char* output, int delay_ms) {
    const bool hit = KillWhileWriting(args, dir_, dir_ / output, delay_ms);
    const std::string json_now = ReadWholeFile(dir_ / "fit/fit.json");
    if (json_now != json_bytes) {
      EXPECT_TRUE(nlohmann::json::accept(json_now)) << "fit.json is incomplete";
    }
    if (ReadWholeFile(dir_ / "fit/fit.h5") != h5_bytes) {
      // fit.h5 holds one group per experiment; h5py must at least open and walk it.
      const ProcessResult r = RunProcess(
          "/usr/bin/python3",
          {"-I", "-c", "import h5py,sys; h5py.File(sys.argv[1], 'r').visit(lambda n: None)",
           (dir_ / "fit/fit.h5").string()},
          dir_, kLimit_s);
      EXPECT_EQ(r.exit_code, 0) << "fit.h5 is incomplete: " << r.err;
    }
    return hit;
  };
  // fit.json's temporary lives for microseconds (its kills rarely land), fit.h5's for
  // milliseconds: kill until two kills have landed inside fit.h5's write, at most 12 tries.
  for (int attempt = 0; attempt < 3; ++attempt) kill_and_check("fit/fit.json", attempt);
  int h5_hits = 0;
  for (int attempt = 0; attempt < 12 && h5_hits < 2; ++attempt) h5_hits += kill_and_check("fit/fit.h5", attempt % 3);
  EXPECT_GE(h5_hits, 2) << "too few kills landed while the fit wrote fit.h5";
}

// A fit of several iterations to interrupt: in Release the anchor-last fit (6 iterations
// of ~0.2 s); under the sanitizers, where that takes a minute, the nylon reel-in (4
// iterations, a third of its cost). SIGINT after the second iteration stops it in the third.
std::string ExperimentToInterrupt() {
  return (kSource / (testing_support::kSanitizedBuild ? "data/experiments/ward_nylon_reelin_synthetic.toml"
                                                       : "data/experiments/meggitt_rubber_anchor_last_moordyn.toml"))
      .string();
}

TEST_F(CrashSafetyTest, SigintStopsTheFitAndWritesTheBestSoFar) {
  const std::string experiment = ExperimentToInterrupt();
  Process p(kBinary, {"fit", experiment, "--out", "fit"}, dir_);
  ASSERT_TRUE(p.WaitUntil([&] { return p.StdoutSoFar().find("iteration   2") != std::string::npos; }, kLimit_s))
      << p.StdoutSoFar() << p.StderrSoFar();
  p.Signal(SIGINT);
  const ProcessResult r = p.Wait(kLimit_s);
  ASSERT_FALSE(r.timed_out);
  ASSERT_EQ(r.signal, 0) << "the first SIGINT must not kill the fit";
  EXPECT_EQ(r.exit_code, kExitInterrupted) << r.err;
  EXPECT_NE(r.err.find("stopping after this iteration"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the fit was interrupted after"), std::string::npos) << r.err;

  ASSERT_TRUE(fs::exists(dir_ / "fit/fit.h5"));
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir_ / "fit/fit.json"));
  EXPECT_TRUE(j.at("solver").at("interrupted").get<bool>());
  EXPECT_FALSE(j.at("solver").at("converged").get<bool>());
  const int iterations = j.at("solver").at("iterations").get<int>();
  EXPECT_GE(iterations, 2);
  EXPECT_LT(iterations, 15) << "the fit went on long after SIGINT";
  // The best parameters so far: no worse than the start (of the last pass: the stop may
  // land at iteration 0 of pass 2).
  EXPECT_LE(j.at("solver").at("final_cost").get<double>(), j.at("solver").at("initial_cost").get<double>());
  bool warned = false;
  for (const auto& w : j.at("warnings"))
    warned = warned || w.get<std::string>().find("the fit was interrupted (SIGINT)") != std::string::npos;
  EXPECT_TRUE(warned) << j.at("warnings").dump();
}

TEST_F(CrashSafetyTest, SecondSigintEndsAtOnceAndKeepsEarlierOutputs) {
  const std::string payout = (kSource / "data/experiments/ward_rubber_payout_synthetic.toml").string();
  ASSERT_EQ(Cablefit({"fit", payout, "--quiet", "--out", "fit"}).exit_code, 0);
  const std::string json_bytes = ReadWholeFile(dir_ / "fit/fit.json");

  const std::string experiment = ExperimentToInterrupt();
  Process p(kBinary, {"fit", experiment, "--out", "fit"}, dir_);
  ASSERT_TRUE(p.WaitUntil([&] { return p.StdoutSoFar().find("iteration   1") != std::string::npos; }, kLimit_s));
  p.Signal(SIGINT);
  ASSERT_TRUE(p.WaitUntil([&] { return p.StderrSoFar().find("Ctrl-C again") != std::string::npos; }, kLimit_s));
  p.Signal(SIGINT);
  const ProcessResult r = p.Wait(kLimit_s);
  ASSERT_FALSE(r.timed_out);
  // Usually the second signal ends it within its iteration, before any output; if the fit
  // was already writing its interrupted result, each file is the old or a complete new one.
  if (r.signal != 0) {
    EXPECT_EQ(r.signal, SIGINT);
  } else {
    EXPECT_EQ(r.exit_code, kExitInterrupted);
  }
  const std::string json_now = ReadWholeFile(dir_ / "fit/fit.json");
  if (json_now != json_bytes) {
    EXPECT_TRUE(nlohmann::json::accept(json_now)) << "fit.json is incomplete";
  }
}

}  // namespace crash_safety_test
}  // namespace cablefit
