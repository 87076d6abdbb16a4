// Fuzzes the case-file reader, cablefit::ParseCaseText (src/case_file.h): TOML syntax, the
// typed getters of src/toml_section.h, every table's checks, and the CSV tables that
// winch/top table_csv may name. The input is a case file; if it has a line
// "#--- table.csv", the text after that line is written to table.csv beside the case (in
// a private temporary directory), so `table_csv = "table.csv"` reads fuzzed CSV too. Other
// file references resolve against that directory and are only ever read.
//
// Expected for every input: a CaseSpec that keeps the promises of fuzz/invariants.h, or a
// cablefit::InputError. A finding: any other exception, a crash, an ASan/UBSan report, a
// broken invariant, a hang (-timeout) or excessive memory (-rss_limit_mb).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz/invariants.h"
#include "src/case_file.h"
#include "src/error.h"

namespace {

std::filesystem::path& Directory() {
  static std::filesystem::path directory;
  return directory;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // $TMPDIR (scripts/fuzz.sh points it into build-fuzz/), else /tmp.
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/fuzz_case_file.XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) std::abort();
  Directory() = pattern;
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(Directory(), ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  static const std::string kSeparator = "#--- table.csv\n";
  std::string text = input;
  std::string table;
  if (input.starts_with(kSeparator)) {
    text.clear();
    table = input.substr(kSeparator.size());
  } else if (const std::size_t at = input.find("\n" + kSeparator); at != std::string::npos) {
    text = input.substr(0, at + 1);
    table = input.substr(at + 1 + kSeparator.size());
  }
  std::ofstream(Directory() / "table.csv", std::ios::binary | std::ios::trunc) << table;

  try {
    const cablefit::CaseSpec spec =
        cablefit::ParseCaseText(text, (Directory() / "fuzz_case.toml").string());
    cablefit::fuzz::CheckCaseSpec(spec);
  } catch (const cablefit::InputError& error) {
    // The expected rejection of a bad case file.
    cablefit::fuzz::ReportRejection(error);
  }
  return 0;
}
