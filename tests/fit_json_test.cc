// fit.json read back (fit/fit_json.h): written by the fit's own writer (WriteFitOutputs)
// after a real fit of the rubber payout (0.1 s), ReadFitJson gives every field as the
// FitResult had it, doubles bit for bit (NaN where the writer gave null); a fit.json of an
// earlier version, without the fields added since, reads with them absent; a malformed
// field is an InputError naming the file and the field.
#include "fit/fit_json.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/fit.h"
#include "fit/fit_output.h"
#include "src/error.h"
#include "src/sha256.h"
#include "src/version.h"
#include "tests/subprocess.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace fit_json_test {

namespace fs = std::filesystem;
using nlohmann::json;
using testing_support::ReadWholeFile;
using testing_support::ScratchDirectory;

std::string Absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

// Equal to the bit, or both NaN (null in fit.json).
void ExpectSame(double written, double read, const std::string& what) {
  const bool same = (std::isnan(written) && std::isnan(read)) ||
                    std::bit_cast<std::uint64_t>(written) == std::bit_cast<std::uint64_t>(read);
  EXPECT_TRUE(same) << what << ": wrote " << written << ", read " << read;
}

// One fit, written once, for every test here.
struct Written {
  Experiment experiment;
  FitResult result;
  ScratchDirectory dir{"cablefit-fit-json"};
  std::string path;
};

const Written& Fitted() {
  static const std::unique_ptr<Written> w = [] {
    auto out = std::make_unique<Written>();
    out->experiment =
        ReadExperimentFile(CABLEFIT_SOURCE_DIR "/data/experiments/ward_rubber_payout_synthetic.toml");
    FitSettings settings;
    settings.threads = 1;
    out->result = Fit({out->experiment}, settings);
    // Doubles that a lossy writer or reader would change, and a warning to carry.
    FittedParameter& p = out->result.parameters.front();
    p.start = 0.1 + 0.2;
    p.lower = -0.0;
    p.upper = 5e-324;
    p.std_error_autocorrelated = 1.0 / 3.0;  // this set's residuals are not correlated: one to carry
    p.ci95_autocorrelated_low = -0.0;
    p.ci95_autocorrelated_high = 0.1 + 0.7;
    p.ci95_profile_low = 0.1 + 0.4;  // no profile was needed here: one to carry
    p.ci95_profile_high = 1e300;
    p.std_error_bootstrap = 0.1 + 0.2;  // and no bootstrap ran
    p.ci95_bootstrap_low = -0.0;
    p.ci95_bootstrap_high = 1.0 / 7.0;
    out->result.bootstrap_replicates = 200;
    out->result.bootstrap_failed = 3;
    out->result.histories.front().bootstrap_block_length = 7;
    out->result.warnings.push_back("a \"quoted\" warning, é");
    // This experiment's shift is fixed, so no scan ran: one to carry.
    out->result.time_shift_scans.push_back({"payout/top tension", -0.5, 0.5, 101, 0.0, 0.03, 12.5, 0.1 + 0.2});
    // One start, one minimum: a second to carry, with a value no parameter has.
    out->result.starts = 3;
    LocalMinimum second = out->result.minima.at(0);
    second.negative_log_likelihood += 0.1 + 0.2;
    second.starts = {2, 3};
    second.converged = false;
    second.values.front() = 1.0 / 3.0;
    second.values.back() = kNotGiven;
    out->result.minima.push_back(second);
    WriteFitOutputs(out->dir.path().string(), out->result, {out->experiment}, "cablefit fit test");
    out->path = (out->dir.path() / "fit.json").string();
    return out;
  }();
  return *w;
}

void WriteJson(const fs::path& path, const json& doc) { std::ofstream(path) << doc.dump(2); }

TEST(FitJson, RoundTripsEveryFieldTheWriterWrites) {
  const Written& w = Fitted();
  const FitResult& r = w.result;
  const FitRecord record = ReadFitJson(w.path);
  EXPECT_EQ(record.path, w.path);
  EXPECT_EQ(record.format_version, 1);
  EXPECT_EQ(record.cablefit_version, kVersion);
  EXPECT_EQ(record.git_commit, kGitCommit);
  EXPECT_EQ(record.command_line, "cablefit fit test");
  EXPECT_FALSE(record.created_utc.empty());

  ASSERT_EQ(record.parameters.size(), r.parameters.size());
  for (size_t i = 0; i < r.parameters.size(); ++i) {
    const FittedParameter& a = r.parameters[i];
    const FittedParameter& b = record.parameters[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.coefficient, a.coefficient) << a.name;
    EXPECT_EQ(b.group, a.group) << a.name;
    EXPECT_EQ(b.experiments, a.experiments) << a.name;
    EXPECT_EQ(b.unit, a.unit) << a.name;
    EXPECT_EQ(b.free, a.free) << a.name;
    EXPECT_EQ(b.identifiable, a.identifiable) << a.name;
    const double FittedParameter::*numbers[] = {&FittedParameter::start,
                                                &FittedParameter::value,
                                                &FittedParameter::std_error,
                                                &FittedParameter::ci95_low,
                                                &FittedParameter::ci95_high,
                                                &FittedParameter::std_error_autocorrelated,
                                                &FittedParameter::ci95_autocorrelated_low,
                                                &FittedParameter::ci95_autocorrelated_high,
                                                &FittedParameter::ci95_profile_low,
                                                &FittedParameter::ci95_profile_high,
                                                &FittedParameter::std_error_bootstrap,
                                                &FittedParameter::ci95_bootstrap_low,
                                                &FittedParameter::ci95_bootstrap_high,
                                                &FittedParameter::lower,
                                                &FittedParameter::upper};
    for (const auto number : numbers) ExpectSame(a.*number, b.*number, a.name);
  }
  EXPECT_TRUE(std::signbit(record.parameters.front().lower)) << "-0.0 lost its sign";

  ASSERT_EQ(record.correlation_names.size(), r.correlation_index.size());
  ASSERT_EQ(record.correlation.size(), r.correlation_index.size());
  for (size_t a = 0; a < r.correlation_index.size(); ++a) {
    EXPECT_EQ(record.correlation_names[a], r.parameters[r.correlation_index[a]].name);
    ASSERT_EQ(record.correlation[a].size(), r.correlation_index.size());
    for (size_t b = 0; b < r.correlation_index.size(); ++b)
      ExpectSame(r.correlation(a, b), record.correlation[a][b], "correlation");
  }
  ASSERT_TRUE(record.interval);
  EXPECT_EQ(record.interval->level, 0.95);
  EXPECT_EQ(record.interval->distribution, IsGiven(r.interval_dof) ? "student_t" : "normal");
  ExpectSame(r.interval_dof, record.interval->dof, "interval dof");
  ExpectSame(r.interval_factor, record.interval->factor, "interval factor");

  const RecordedSolver& s = record.solver;
  ExpectSame(r.initial_cost, s.initial_cost, "initial cost");
  ExpectSame(r.final_cost, s.final_cost, "final cost");
  ExpectSame(r.wall_time_s, s.wall_time_s, "wall time");
  EXPECT_EQ(s.iterations, r.iterations);
  EXPECT_EQ(s.termination, r.termination);
  EXPECT_EQ(s.converged, r.converged);
  EXPECT_EQ(s.interrupted, r.interrupted);
  EXPECT_EQ(record.warnings, r.warnings);

  ASSERT_TRUE(record.goodness);
  EXPECT_EQ(record.goodness->samples, r.goodness.samples);
  EXPECT_EQ(record.goodness->free_parameters, r.goodness.free_parameters);
  EXPECT_EQ(record.goodness->tested_histories, r.goodness.tested_histories);
  ExpectSame(r.goodness.chi_square, record.goodness->chi_square, "goodness chi_square");
  ExpectSame(r.goodness.dof, record.goodness->dof, "goodness dof");
  ExpectSame(r.goodness.lower_tail, record.goodness->lower_tail, "goodness lower_tail");
  ExpectSame(r.goodness.upper_tail, record.goodness->upper_tail, "goodness upper_tail");
  EXPECT_EQ(record.goodness->warnings, r.goodness.warnings);

  ASSERT_EQ(record.time_shift_scans.size(), r.time_shift_scans.size());
  for (size_t k = 0; k < r.time_shift_scans.size(); ++k) {
    const TimeShiftScan& a = r.time_shift_scans[k];
    const TimeShiftScan& b = record.time_shift_scans[k];
    EXPECT_EQ(b.history, a.history);
    EXPECT_EQ(b.points, a.points);
    for (auto number : {&TimeShiftScan::lower_s, &TimeShiftScan::upper_s, &TimeShiftScan::start_s,
                        &TimeShiftScan::best_s, &TimeShiftScan::start_cost, &TimeShiftScan::best_cost})
      ExpectSame(a.*number, b.*number, "time_shift_scans");
  }

  EXPECT_EQ(record.bootstrap_replicates, std::optional<int>(200));
  EXPECT_EQ(record.bootstrap_failed, std::optional<int>(3));
  ASSERT_FALSE(record.experiments.front().histories.empty());
  EXPECT_EQ(record.experiments.front().histories.front().bootstrap_block_length, std::optional<int>(7));
  ASSERT_TRUE(record.starts.has_value());
  EXPECT_EQ(*record.starts, 3);
  ASSERT_EQ(record.minima.size(), 2u);
  for (size_t m = 0; m < 2; ++m) {
    const LocalMinimum& a = r.minima[m];
    const LocalMinimum& b = record.minima[m];
    ExpectSame(a.negative_log_likelihood, b.negative_log_likelihood, "minima L");
    EXPECT_EQ(b.starts, a.starts);
    EXPECT_EQ(b.converged, a.converged);
    ASSERT_EQ(b.values.size(), a.values.size());
    for (size_t i = 0; i < a.values.size(); ++i) ExpectSame(a.values[i], b.values[i], "minima values");
  }
}

TEST(FitJson, RoundTripsTheExperimentsTheirNumericsHistoriesAndInputs) {
  const Written& w = Fitted();
  const FitResult& r = w.result;
  const FitRecord record = ReadFitJson(w.path);
  ASSERT_EQ(record.experiments.size(), 1u);
  const RecordedExperiment& e = record.experiments[0];
  EXPECT_EQ(e.name, w.experiment.name);
  EXPECT_EQ(e.path, Absolute(w.experiment.path));
  EXPECT_EQ(e.case_path, Absolute(w.experiment.case_path));
  using C = Coefficients<double>;
  for (const auto coefficient : {&C::EA, &C::Cn, &C::Ct, &C::Cm, &C::CD, &C::CLm})
    ExpectSame(r.coefficients[0].*coefficient, e.coefficients.*coefficient, "coefficient");

  // The model case's numerics, which reproduce the fitted curve.
  ASSERT_TRUE(e.numerics);
  const CaseSpec& model = r.model_cases[0];
  EXPECT_EQ(e.numerics->integrator, model.numerics.integrator);
  EXPECT_EQ(e.numerics->elements, model.numerics.elements);
  EXPECT_EQ(e.numerics->degree, model.numerics.Degree());
  ExpectSame(model.numerics.step_s, e.numerics->step_s, "step_s");
  ExpectSame(model.numerics.duration_s, e.numerics->duration_s, "duration_s");
  ExpectSame(model.numerics.safety, e.numerics->safety, "safety");
  ExpectSame(model.numerics.rtol, e.numerics->rtol, "rtol");
  ExpectSame(model.numerics.atol, e.numerics->atol, "atol");
  ExpectSame(model.model.smooth_strain_scale, e.numerics->smooth_strain_scale, "smooth_strain_scale");

  ASSERT_EQ(e.histories.size(), r.histories.size());
  for (size_t k = 0; k < r.histories.size(); ++k) {
    const HistoryFit& a = r.histories[k];
    const RecordedHistory& b = e.histories[k];
    EXPECT_EQ(b.label, a.label);
    EXPECT_EQ(b.file, Absolute(a.file));
    EXPECT_EQ(b.quantity, a.quantity);
    EXPECT_EQ(b.unit, SiUnit(a.quantity));
    EXPECT_EQ(b.samples, a.samples);
    EXPECT_EQ(b.sigma_estimated, a.sigma_estimated);
    ExpectSame(a.sigma, b.sigma, "sigma");
    ExpectSame(a.rms_residual, b.rms_residual, "rms_residual");
    ExpectSame(a.rms_normalised_residual, b.rms_normalised_residual, "rms_normalised_residual");
    ExpectSame(a.time_shift_s, b.time_shift_s, "time_shift_s");
    ASSERT_TRUE(b.goodness);
    EXPECT_EQ(b.goodness->tested, a.goodness.tested);
    ExpectSame(a.goodness.chi_square, b.goodness->chi_square, "chi_square");
    ExpectSame(a.goodness.dof, b.goodness->dof, "dof");
    ExpectSame(a.goodness.lower_tail, b.goodness->lower_tail, "lower_tail");
    ExpectSame(a.goodness.upper_tail, b.goodness->upper_tail, "upper_tail");
    ExpectSame(a.goodness.lag1_autocorrelation, b.goodness->lag1_autocorrelation, "lag1_autocorrelation");
  }

  // The experiment file first, then the case and the data, each with its digest.
  ASSERT_TRUE(e.files);
  ASSERT_GE(e.files->size(), 3u);
  EXPECT_EQ(e.files->front().role, "experiment");
  EXPECT_EQ(e.files->front().path, e.path);
  for (const RecordedInput& f : *e.files) {
    ASSERT_TRUE(f.sha256) << f.path;
    EXPECT_EQ(*f.sha256, Sha256File(f.path)) << f.path;
  }
}

// A fit.json as the first version with a report wrote it: no interval, no interrupted, no
// numerics, no input digests. It reads, with those absent and the rest as before.
TEST(FitJson, AnEarlierVersionsFileReadsWithTheLaterFieldsAbsent) {
  const Written& w = Fitted();
  json doc = json::parse(ReadWholeFile(w.path));
  doc.erase("interval");
  doc["solver"].erase("interrupted");
  doc.erase("multi_start");
  doc.erase("bootstrap");
  json& experiment = doc["experiments"][0];
  experiment.erase("numerics");
  experiment.erase("files");
  const fs::path older = w.dir.path() / "older.json";
  WriteJson(older, doc);
  const FitRecord record = ReadFitJson(older.string());
  EXPECT_FALSE(record.interval);
  EXPECT_FALSE(record.solver.interrupted);
  EXPECT_FALSE(record.experiments[0].numerics);
  EXPECT_FALSE(record.experiments[0].files);
  EXPECT_FALSE(record.starts);
  EXPECT_FALSE(record.bootstrap_replicates);
  EXPECT_TRUE(record.minima.empty());
  const FitRecord now = ReadFitJson(w.path);
  EXPECT_EQ(record.parameters.size(), now.parameters.size());
  EXPECT_EQ(record.experiments[0].path, now.experiments[0].path);
  EXPECT_EQ(record.solver.final_cost, now.solver.final_cost);

  // Numerics null (a fit whose experiment had no model case) reads as none too; so do
  // the fields no reader needed, and a file without a correlation has an empty one.
  experiment["numerics"] = nullptr;
  doc.erase("correlation");
  doc.erase("cablefit_version");
  experiment["histories"][0].erase("quantity");
  experiment["histories"][0].erase("time_shift_s");
  WriteJson(older, doc);
  const FitRecord sparse = ReadFitJson(older.string());
  EXPECT_FALSE(sparse.experiments[0].numerics);
  EXPECT_TRUE(sparse.correlation_names.empty());
  EXPECT_TRUE(sparse.correlation.empty());
  EXPECT_EQ(sparse.cablefit_version, "");
  EXPECT_FALSE(sparse.experiments[0].histories[0].quantity);
  EXPECT_TRUE(std::isnan(sparse.experiments[0].histories[0].time_shift_s));
}

// Each edit is an InputError whose message names the file and the field.
TEST(FitJson, AMalformedFieldIsAnErrorNamingTheFileAndTheField) {
  const Written& w = Fitted();
  const json good = json::parse(ReadWholeFile(w.path));
  const std::string at = "experiment " + w.experiment.name + ": ";
  struct Case {
    std::function<void(json&)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](json& j) { j["experiments"][0]["coefficients"]["CD"] = "0.5"; },
       at + "coefficients: 'CD' must be a number or null"},
      {[](json& j) { j["experiments"][0]["coefficients"]["EA"] = nullptr; },
       at + "coefficients: 'EA' must be a finite number"},
      {[](json& j) { j["experiments"][0]["numerics"]["integrator"] = "euler"; },
       at + "numerics.integrator = \"euler\": not an integrator"},
      {[](json& j) { j["experiments"][0]["numerics"]["elements"] = 0; }, "is not a mesh cablefit makes"},
      // In a case file's ranges (src/case_checks.h), named here rather than as the case's.
      {[](json& j) { j["experiments"][0]["numerics"]["safety"] = 0; }, at + "numerics.safety = 0: must be in (0, 1]"},
      {[](json& j) { j["experiments"][0]["numerics"]["smooth_strain_scale"] = -1; },
       at + "numerics.smooth_strain_scale = -1: must be positive"},
      {[](json& j) { j["experiments"][0]["files"][0].erase("sha256"); }, at + "files: missing 'sha256'"},
      {[](json& j) { j["experiments"][0]["histories"][0]["label"] = 3; },
       at + "histories: 'label' must be a string"},
      {[](json& j) { j["experiments"][0]["histories"][0]["quantity"] = "speed"; }, "'quantity' = \"speed\""},
      {[](json& j) { j["experiments"] = json::array(); }, "no experiments"},
      {[](json& j) { j["solver"].erase("converged"); }, "solver: missing 'converged'"},
      {[](json& j) { j["parameters"][0]["ci95"] = json::array({1.0}); }, "'ci95' must be [low, high]"},
      {[](json& j) { j["correlation"]["matrix"].push_back(json::array()); }, "correlation: the matrix has"},
      {[](json& j) { j["interval"] = 1.96; }, "'interval' must be an object"},
      {[](json& j) { j["format"] = "something-else"; }, "not a cablefit fit.json"},
  };
  const fs::path edited = w.dir.path() / "edited.json";
  for (const Case& c : cases) {
    json doc = good;
    c.edit(doc);
    WriteJson(edited, doc);
    try {
      ReadFitJson(edited.string());
      ADD_FAILURE() << "no error for: " << c.message;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(edited.string() + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(c.message), std::string::npos) << message;
    }
  }
  // Not JSON at all (a fit.json cut short), and no file.
  std::ofstream(edited) << ReadWholeFile(w.path).substr(0, 100);
  EXPECT_THROW(
      {
        try {
          ReadFitJson(edited.string());
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find(edited.string() + ": not valid JSON"), std::string::npos)
              << e.what();
          throw;
        }
      },
      InputError);
  EXPECT_THROW(ReadFitJson((w.dir.path() / "no_such.json").string()), InputError);
}

}  // namespace fit_json_test
}  // namespace cablefit
