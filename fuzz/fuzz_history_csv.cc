// Fuzzes the measured-history CSV reader, cablefit::ParseHistoryCsvText (fit/history_csv.h):
// line splitting by fast-cpp-csv-parser's io::LineReader (BOM, CRLF, comments, blank lines),
// the header and its unit suffixes, cell splitting and number parsing, unit conversion,
// sorting and the duplicate-time check, in the named and the headerless (WebPlotDigitizer)
// form. The first input byte chooses the request, the rest is the CSV text:
//   bits 0-2  the columns asked for (kRequests below: time_s/top_tension_N, t_s/tension_N...)
//   bit 3     sort = true
//   bit 4     headerless = true
//   bits 5-6  the units given: 0 none, 1 the request's own, 2 others of the same
//             dimension (disagree with the header), 3 of the wrong dimension
//   bit 7     no value dimension required
//
// Expected for every input: a HistoryCsv with at least one sample, finite times strictly
// increasing, finite values, one line number per sample; or a cablefit::InputError. A
// finding: any other exception, a crash, an ASan/UBSan report, a broken invariant, a hang
// (-timeout) or excessive memory (-rss_limit_mb).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fit/history_csv.h"
#include "fuzz/invariants.h"
#include "src/error.h"

namespace {

using cablefit::Dimension;

struct Request {
  const char* time_column;
  const char* value_column;
  Dimension dimension;
  const char* unit;        // the value column's own unit
  const char* other_unit;  // another of the same dimension
  const char* wrong_unit;  // one of another dimension
};

// The columns of the bundled data (data/synthetic, data/moordyn, tests/data/histories).
constexpr Request kRequests[8] = {
    {"time_s", "top_tension_N", Dimension::kForce, "N", "kN", "m"},
    {"time_s", "top_tension_lbf", Dimension::kForce, "lbf", "kgf", "m_s"},
    {"t_s", "tension_N", Dimension::kForce, "N", "lbf", "s"},
    {"t_s", "load_vz_mps", Dimension::kSpeed, "mps", "ft/s", "N"},
    {"time_s", "sphere_vy_m_s", Dimension::kSpeed, "m_s", "ft_s", "m"},
    {"time_s", "sphere_x_m", Dimension::kLength, "m", "mm", "m/s"},
    {"t_s", "load_x_m", Dimension::kLength, "m", "in", "kN"},
    {"time_s", "tension_fixed_end_N", Dimension::kForce, "N", "kgf", "ms"},
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using cablefit::fuzz::Require;
  if (size == 0) return 0;
  const unsigned selector = data[0];
  const Request& request = kRequests[selector & 7];
  cablefit::HistoryCsvOptions options;
  options.sort = (selector & 8) != 0;
  options.headerless = (selector & 16) != 0;
  options.time_column = request.time_column;
  options.value_column = request.value_column;
  switch ((selector >> 5) & 3) {
    case 0: break;
    case 1:
      options.time_unit = cablefit::ParseUnit("s");
      options.value_unit = cablefit::ParseUnit(request.unit);
      break;
    case 2:
      options.time_unit = cablefit::ParseUnit("ms");
      options.value_unit = cablefit::ParseUnit(request.other_unit);
      break;
    case 3:
      options.time_unit = cablefit::ParseUnit("s");
      options.value_unit = cablefit::ParseUnit(request.wrong_unit);
      break;
  }
  if ((selector & 128) == 0) options.value_dimension = request.dimension;
  options.context = " (fuzz)";

  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const cablefit::HistoryCsv csv = cablefit::ParseHistoryCsvText(text, "fuzz.csv", options);
    Require(cablefit::fuzz::Samples(csv.time_s, csv.value, 1),
            "samples empty, not finite or not strictly increasing");
    Require(csv.line.size() == csv.time_s.size(), "one line number per sample");
  } catch (const cablefit::InputError& error) {
    // The expected rejection of a bad CSV or of a request that does not fit it.
    cablefit::fuzz::ReportRejection(error);
  }
  return 0;
}
