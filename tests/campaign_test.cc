// Campaigns (campaign/, docs/campaigns.md) in process: bad campaign files get errors that
// name the file and the key; a planned campaign's tasks, run in any order, merge into the
// same bytes, and its start and bootstrap tasks give the numbers of `cablefit fit --starts
// N --bootstrap M` bit for bit (the reference: Fit() in one process); re-running a done task
// does nothing; a sweep's sensitivities are the grid's difference quotients. The real
// Slurm array, GNU parallel and the SIGKILL test are tests/campaign_slurm_test.sh.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "campaign/campaign_merge.h"
#include "campaign/campaign_plan.h"
#include "campaign/campaign_spec.h"
#include "campaign/campaign_task.h"
#include "fit/experiment.h"
#include "fit/fit.h"
#include "src/case_file.h"
#include "src/error.h"
#include "tests/subprocess.h"
#include "tests/test_support.h"

namespace cablefit {
namespace campaign_test {

namespace fs = std::filesystem;
using testing_support::ReadWholeFile;
using testing_support::ScratchDirectory;

// A campaign file in `dir` whose paths point at the bundled data.
std::string WriteCampaign(const fs::path& dir, const std::string& body, const std::string& name = "c.toml") {
  const std::string data = testing::DataPath("data");
  std::string text = body;
  for (size_t at = text.find("@DATA@"); at != std::string::npos; at = text.find("@DATA@")) text.replace(at, 6, data);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

const char* kHeader = "[campaign]\nname = \"t\"\n";
const char* kPayoutFit =
    "[[fit]]\nname = \"payout\"\nexperiments = [\"@DATA@/experiments/ward_rubber_payout_synthetic.toml\"]\n"
    "free = [\"EA\", \"CD\"]\n";

// The InputError's message of reading `body` (empty if it reads).
std::string ErrorOf(const std::string& body) {
  ScratchDirectory dir("cablefit-campaign-test");
  const std::string path = WriteCampaign(dir.path(), body);
  try {
    ReadCampaignFile(path);
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << "names the file: " << message;
    return message;
  }
  return "";
}

TEST(CampaignFile, BadFilesNameTheFileAndTheKey) {
  EXPECT_NE(ErrorOf(std::string(kHeader) + "[[fit]]\nname = \"a\"\nexperiments = [\"nope.toml\"]\n")
                .find("fit[1].experiments[0] = \"nope.toml\": no such file (paths are relative to the campaign file)"),
            std::string::npos);
  const std::string sweep = std::string(kHeader) + "[[sweep]]\nname = \"s\"\ncase = \"@DATA@/cases/ward_rubber_payout.toml\"\n";
  EXPECT_NE(ErrorOf(sweep + "key = \"sphere.Cx\"\nvalues = [0.5]\n").find("key 'sphere.Cx' is not set in its case file ward_rubber_payout.toml"),
            std::string::npos);
  EXPECT_NE(ErrorOf(sweep + "key = \"sphere.CD\"\nvalues = []\n").find("sweep[1].values = []: must be a non-empty list"),
            std::string::npos);
  EXPECT_NE(ErrorOf(sweep + "key = \"sphere.CD\"\nvalues = [-1.0]\n").find("the case file refuses sphere.CD = -1"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kHeader) + kPayoutFit + kPayoutFit).find("fit[2].name = \"payout\": names a second"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kHeader) + kPayoutFit +
                    "[[predict]]\nname = \"p\"\nfit = \"payot\"\nexperiments = "
                    "[\"@DATA@/experiments/ward_rubber_payout_moordyn.toml\"]\n")
                .find("predict[1].fit = \"payot\": names no [[fit]] of this campaign (payout)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kHeader) + kPayoutFit + "bootsrap = 2\n").find("bootstrap"), std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kHeader) +
                    "[[fit]]\nname = \"a\"\nexperiments = [\"@DATA@/experiments/ward_rubber_payout_synthetic.toml\"]\n"
                    "free = [\"EA\", \"Cd\"]\n")
                .find("fit[1].free[1] = \"Cd\": is not a coefficient"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[campaign]\nname = \"a b\"\n" + std::string(kPayoutFit)).find("campaign.name"), std::string::npos);
}

TEST(CampaignFile, ASweepChangesOnlyItsKey) {
  const std::string path = testing::DataPath("data/cases/ward_rubber_payout.toml");
  const CaseSpec original = ReadCaseFile(path);
  const CaseSpec swept = ParseCaseText(CaseTextWithValue(path, "sphere.CD", 0.625, "test"), path);
  EXPECT_EQ(swept.sphere.CD, 0.625);
  EXPECT_EQ(swept.cable.EA_N, original.cable.EA_N);
  EXPECT_EQ(swept.winch.initial_length_m, original.winch.initial_length_m);
}

TEST(CampaignPlan, ADirectoryWithAnotherCampaignsManifestIsRefused) {
  ScratchDirectory dir("cablefit-campaign-test");
  const std::string a = WriteCampaign(dir.path(), std::string(kHeader) + kPayoutFit, "a.toml");
  const std::string b = WriteCampaign(dir.path(), std::string(kHeader) + kPayoutFit, "b.toml");
  const std::string out = (dir.path() / "out").string();
  PlanCampaign(ReadCampaignFile(a), out, "/usr/bin/false");
  PlanCampaign(ReadCampaignFile(a), out, "/usr/bin/false");  // the same campaign again: kept
  try {
    PlanCampaign(ReadCampaignFile(b), out, "/usr/bin/false");
    FAIL() << "planned over another campaign's directory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds the manifest of another campaign (" + a + ")"), std::string::npos)
        << e.what();
  }
}

TEST(CampaignMerge, GridDerivativeIsTheNeighboursSlope) {
  // y = x^2 on the unsorted grid {3, 0, 1}: one-sided at the ends, central inside.
  const std::vector<double> slope = GridDerivative({3.0, 0.0, 1.0}, {9.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(slope[0], (9.0 - 1.0) / 2.0);
  EXPECT_DOUBLE_EQ(slope[1], 1.0);
  EXPECT_DOUBLE_EQ(slope[2], (9.0 - 0.0) / 3.0);
}

// The bundled-data campaign of a fit with three starts and two bootstrap replicates and a
// three-point sweep, its tasks run last to first (so the replicates run the fit they need,
// and the fit its starts), merged twice; the fit and the replicates are Fit()'s in one
// process, bit for bit.
TEST(CampaignRun, TasksInAnyOrderMergeToTheInProcessBootstrap) {
  ScratchDirectory dir("cablefit-campaign-test");
  const std::string path = WriteCampaign(
      dir.path(), std::string(kHeader) + kPayoutFit + "bootstrap = 2\nstarts = 3\n" +
                      "[[sweep]]\nname = \"cd\"\ncase = \"@DATA@/cases/ward_rubber_payout.toml\"\nkey = \"sphere.CD\"\n"
                      "values = [0.4, 0.5, 0.6]\n");
  const std::string out = (dir.path() / "out").string();
  const CampaignSpec spec = ReadCampaignFile(path);
  PlanCampaign(spec, out, "/usr/bin/false");
  const std::vector<CampaignTask> tasks = ExpandTasks(spec);
  ASSERT_EQ(tasks.size(), 9u);  // three starts, the fit, three sweep points, two replicates
  EXPECT_EQ(tasks[0].name, "start.payout.1");
  EXPECT_EQ(tasks[3].name, "fit.payout");
  EXPECT_EQ(tasks[7].name, "bootstrap.payout.1");
  // Last to first: the replicates run the fit, which runs its starts; those are then done.
  for (int id = static_cast<int>(tasks.size()); id >= 1; --id) EXPECT_EQ(RunCampaignTask(out, id, nullptr), id > 4) << id;
  EXPECT_FALSE(RunCampaignTask(out, 8, nullptr));  // done: a no-op
  for (const TaskStatus& s : CampaignStatus(out)) EXPECT_EQ(s.state, TaskState::kDone) << s.task.name;
  const MergeSummary merged = MergeCampaign(out);
  EXPECT_EQ(merged.done, 9);
  EXPECT_TRUE(merged.unfinished.empty());
  const std::string json_bytes = ReadWholeFile(out + "/merged/campaign.json");
  const std::string h5_bytes = ReadWholeFile(out + "/merged/campaign.h5");
  MergeCampaign(out);
  EXPECT_EQ(ReadWholeFile(out + "/merged/campaign.json"), json_bytes);
  EXPECT_EQ(ReadWholeFile(out + "/merged/campaign.h5"), h5_bytes);

  // The same fit, its starts and replicates in one process (two threads: the numbers do not
  // depend on it).
  FitSettings settings;
  settings.free = {true, false, false, false, true, false, false};
  settings.bootstrap = 2;
  settings.starts = 3;
  settings.threads = 2;
  const FitResult reference =
      Fit({ReadExperimentFile(testing::DataPath("data/experiments/ward_rubber_payout_synthetic.toml"))}, settings);
  const nlohmann::json m = nlohmann::json::parse(json_bytes);
  const nlohmann::json& b = m.at("fits").at("payout").at("bootstrap");
  ASSERT_EQ(b.at("std_error").size(), reference.parameters.size());
  const nlohmann::json& parameters = m.at("fits").at("payout").at("parameters");
  EXPECT_EQ(m.at("fits").at("payout").at("distinct_minima").get<size_t>(), reference.minima.size());
  EXPECT_EQ(m.at("fits").at("payout").at("final_cost").get<double>(), reference.final_cost);
  for (size_t i : {size_t{0}, size_t{4}}) {
    EXPECT_EQ(parameters[i].at("value").get<double>(), reference.parameters[i].value) << i;
    EXPECT_EQ(parameters[i].at("std_error").get<double>(), reference.parameters[i].std_error) << i;
    EXPECT_EQ(b.at("std_error")[i].get<double>(), reference.parameters[i].std_error_bootstrap) << i;
    EXPECT_EQ(b.at("ci95_low")[i].get<double>(), reference.parameters[i].ci95_bootstrap_low) << i;
    EXPECT_EQ(b.at("ci95_high")[i].get<double>(), reference.parameters[i].ci95_bootstrap_high) << i;
  }
  // CD does not move the peak top tension of the payout's start (the load has not moved
  // yet) but lowers its final value: more drag on the descending load.
  const nlohmann::json& sweep = m.at("sweeps").at("cd").at("summaries");
  EXPECT_LT(sweep.at("top_tension_final").at("derivative")[1].get<double>(), 0.0);
}

// A fit that cannot be done (the payout case has no seabed, so its friction is no
// parameter, and nothing is left free): the replicate that needs it records the fit's
// failure and its own; run again, it fails at once, naming the fit, rather than running
// the failing fit once more.
TEST(CampaignRun, AFailedInputFailsItsUsersAtOnce) {
  ScratchDirectory dir("cablefit-campaign-test");
  const std::string path = WriteCampaign(
      dir.path(), std::string(kHeader) +
                      "[[fit]]\nname = \"f\"\nexperiments = [\"@DATA@/experiments/ward_rubber_payout_synthetic.toml\"]\n"
                      "free = [\"friction\"]\nbootstrap = 1\n");
  const std::string out = (dir.path() / "out").string();
  PlanCampaign(ReadCampaignFile(path), out, "/usr/bin/false");
  EXPECT_ANY_THROW(RunCampaignTask(out, 2, nullptr));
  std::vector<TaskStatus> states = CampaignStatus(out);
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[0].state, TaskState::kFailed);
  EXPECT_EQ(states[1].state, TaskState::kFailed);
  EXPECT_FALSE(states[0].message.empty());
  try {
    RunCampaignTask(out, 2, nullptr);
    FAIL() << "the replicate ran";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("task 1 (fit.f), which this one uses, failed: " + states[0].message),
              std::string::npos)
        << e.what();
  }
  const MergeSummary merged = MergeCampaign(out);
  EXPECT_EQ(merged.done, 0);
  EXPECT_EQ(merged.unfinished.size(), 2u);
}

}  // namespace campaign_test
}  // namespace cablefit
