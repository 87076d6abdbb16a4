// Fuzzes the experiment-file reader, cablefit::ParseExperimentText (fit/experiment.h): its
// TOML, [experiment], [numerics] and [[history]] checks, and their agreement with the case
// and the CSV data they name. The input is an experiment file as if it lay in the
// repository's data/experiments/, so its relative references (../cases/*.toml,
// ../moordyn/*.csv, ../synthetic/...) reach the bundled files, which are only ever read.
//
// Expected for every input: an Experiment that keeps the promises of fit/experiment.h and
// fuzz/invariants.h, or a cablefit::InputError. A finding: any other exception, a crash, an
// ASan/UBSan report, a broken invariant, a hang (-timeout) or excessive memory
// (-rss_limit_mb).
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "fit/experiment.h"
#include "fuzz/invariants.h"
#include "src/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using cablefit::fuzz::Require;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cablefit::Experiment e = cablefit::ParseExperimentText(
        text, CABLEFIT_SOURCE_DIR "/data/experiments/fuzz_experiment.toml");
    Require(!e.name.empty(), "experiment name empty");
    cablefit::fuzz::CheckCaseSpec(e.spec);
    Require(!e.histories.empty(), "no histories");
    std::set<std::string> labels;
    for (const cablefit::MeasuredHistory& h : e.histories) {
      Require(cablefit::fuzz::Samples(h.time_s, h.value, 1),
              "history samples empty, not finite or not strictly increasing");
      Require(cablefit::fuzz::PositiveOrNotGiven(h.sigma), "history sigma");
      Require(cablefit::fuzz::Finite(h.time_shift_s), "history time shift");
      Require(cablefit::fuzz::Finite(h.ShiftLower()) && cablefit::fuzz::Finite(h.ShiftUpper()) &&
                  h.ShiftLower() <= h.time_shift_s && h.time_shift_s <= h.ShiftUpper() &&
                  h.ShiftLower() < h.ShiftUpper(),
              "history time-shift range not finite, empty or without its start");
      Require(!h.label.empty() && labels.insert(h.label).second, "history label empty or reused");
    }
  } catch (const cablefit::InputError& error) {
    // The expected rejection of a bad experiment file (or of the files it names).
    cablefit::fuzz::ReportRejection(error);
  }
  return 0;
}
