// The catalogue of bad inputs, docs/bad-inputs.md, checked against the real binary.
//
// The document is the specification: each entry "### Bnn ..." has a console block with the
// command a user types, the lines cablefit prints on stderr and "[exit N]". This test reads
// the document, prepares each entry's files (the setups below, one per entry) in a fresh
// directory, runs the command there and checks that
//   * it ends by exiting with N (not by a signal) within kLimit_s: no crash, no hang;
//   * every documented stderr line appears, in order, as a whole line of its stderr, and
//     nothing is reported as an internal error;
//   * a failed run leaves no output (out.h5, out.csv, fit_out/...) and no temporary;
//   * entries that must simply work (a byte-order mark, CRLF endings) give the same
//     numbers as the plain file.
// Every entry in the document needs a setup here and every setup an entry, so the two
// cannot drift apart.
#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/subprocess.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace bad_inputs_test {

namespace fs = std::filesystem;
using testing_support::ProcessResult;
using testing_support::ReadWholeFile;
using testing_support::RunProcess;

constexpr double kLimit_s = 120.0;  // the slowest entry (a 1-iteration fit) takes ~1 s

const fs::path kSource = testing_support::SourceDir();
const std::string kBinary = testing_support::CablefitBinary();

// One entry of docs/bad-inputs.md.
struct Entry {
  std::string id;     // "B01"
  std::string title;  // the rest of the heading
  std::vector<std::string> args;
  std::vector<std::string> stderr_lines;
  int exit_code = -1;
};

void PrintTo(const Entry& e, std::ostream* os) { *os << e.id << " " << e.title; }

std::vector<std::string> SplitWords(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// Parses the entries: "### Bnn title", then the first ```console block: "$ cablefit ARGS",
// the expected stderr lines, "[exit N]".
std::vector<Entry> ReadCatalogue(const fs::path& path) {
  std::ifstream in(path);
  std::vector<Entry> entries;
  enum { kOutside, kWantBlock, kInBlock } state = kOutside;
  // Plain string matching rather than std::regex: GCC 12 warns inside <regex> at -O1
  // under the sanitizers (-Wmaybe-uninitialized), and the format is simple.
  const std::string heading = "### B", exit_open = "[exit ", command = "$ cablefit";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(heading, 0) == 0 && line.find(' ', 4) != std::string::npos) {
      const std::size_t space = line.find(' ', 4);
      entries.push_back({line.substr(4, space - 4), line.substr(space + 1), {}, {}, -1});
      state = kWantBlock;
    } else if (state == kWantBlock && line == "```console") {
      state = kInBlock;
    } else if (state == kInBlock) {
      Entry& e = entries.back();
      if (line.rfind(command, 0) == 0 && e.args.empty()) {
        e.args = SplitWords(line.substr(command.size()));
      } else if (line.rfind(exit_open, 0) == 0 && line.back() == ']') {
        e.exit_code = std::stoi(line.substr(exit_open.size()));
      } else if (line == "```") {
        state = kOutside;
      } else {
        e.stderr_lines.push_back(line);
      }
    }
  }
  return entries;
}

// The directory an entry runs in, with the files every setup starts from:
//   case.toml  data/cases/ward_rubber_payout.toml (a valid case; ~0.1 s to simulate)
//   tt.csv     its synthetic digitized top tension (time_s, top_tension_N; 146 rows)
//   exp.toml   an experiment fitting case.toml to tt.csv
class Workspace {
 public:
  Workspace() {
    Copy("data/cases/ward_rubber_payout.toml", "case.toml");
    Copy("data/synthetic/ward_rubber_payout/digitized/top_tension.csv", "tt.csv");
    Write("exp.toml",
          "[experiment]\n"
          "name = \"payout\"\n"
          "case = \"case.toml\"\n"
          "\n"
          "[[history]]\n"
          "label = \"top tension\"\n"
          "file = \"tt.csv\"\n"
          "quantity = \"top_tension\"\n"
          "column = \"top_tension_N\"\n"
          "time_column = \"time_s\"\n"
          "sigma = 0.0438\n");
  }
  const fs::path& dir() const { return dir_; }
  fs::path operator/(const std::string& name) const { return dir_ / name; }

  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }
  std::string Read(const std::string& name) const { return ReadWholeFile(dir_ / name); }
  void Copy(const std::string& repo_path, const std::string& name) const {
    fs::copy_file(kSource / repo_path, dir_ / name, fs::copy_options::overwrite_existing);
  }
  // name := from_name with the first occurrence of `from` replaced by `to`; throws if
  // `from` is not there (a setup that silently does nothing would test nothing).
  void Edit(const std::string& from_name, const std::string& name, const std::string& from,
            const std::string& to) const {
    std::string text = Read(from_name);
    const std::size_t at = text.find(from);
    if (at == std::string::npos)
      throw std::runtime_error("setup: '" + from + "' not in " + from_name);
    text.replace(at, from.size(), to);
    Write(name, text);
  }
  // A file of `bytes` bytes that takes no disk space (only its size is ever looked at).
  void Sparse(const std::string& name, std::uintmax_t bytes) const {
    Write(name, "");
    fs::resize_file(dir_ / name, bytes);
  }
  // tt.csv with data line k (1 = the first row after the header) replaced.
  void EditRow(const std::string& name, int k, const std::string& row) const {
    std::istringstream in(Read("tt.csv"));
    std::string text;
    int index = -1;
    for (std::string line; std::getline(in, line); ++index)
      text += (index == k - 1 ? row : line) + "\n";
    Write(name, text);
  }
  // exp.toml reading `csv` instead of tt.csv, as `name`.
  void ExperimentOn(const std::string& csv, const std::string& name) const {
    Edit("exp.toml", name, "file = \"tt.csv\"", "file = \"" + csv + "\"");
  }

 private:
  testing_support::ScratchDirectory scratch_{"cablefit_bad_inputs"};
  fs::path dir_ = scratch_.path();
};

std::string WithCrlf(const std::string& text) {
  std::string out;
  for (char c : text) out += (c == '\n') ? std::string("\r\n") : std::string(1, c);
  return out;
}
const std::string kBom = "\xEF\xBB\xBF";

using Setup = std::function<void(const Workspace&)>;

// Entries that must simply work are compared with the plain file's result.
struct WorksLike {
  std::vector<std::string> reference_args;  // the same command on the plain files
  std::string output, reference_output;     // the files whose numbers must agree
};

struct Preparation {
  Preparation() = default;
  Preparation(Setup s, WorksLike w = {}) : setup(std::move(s)), works_like(std::move(w)) {}
  Setup setup;
  WorksLike works_like;  // empty unless the entry must give the plain file's result
};

std::map<std::string, Preparation> Preparations() {
  using W = const Workspace&;
  std::map<std::string, Preparation> p;
  // ---- case files
  p["B01"] = {[](W w) { w.Edit("case.toml", "bad.toml", "EA_N = 9.0", "EA_N = 0"); }};
  p["B02"] = {[](W w) { w.Edit("case.toml", "bad.toml", "diameter_m = 0.00404", "diameter_m = -0.004"); }};
  p["B03"] = {[](W w) { w.Edit("case.toml", "bad.toml", "density_kg_m3 = 1000.0", "density_kg_m3 = 0"); }};
  p["B04"] = {[](W w) { w.Edit("case.toml", "bad.toml", "initial_length_m = 1.52", "initial_length_m = 0"); }};
  p["B05"] = {[](W w) { w.Edit("case.toml", "bad.toml", "nodes = 10", "nodes = 80"); }};
  p["B06"] = {[](W) {}};
  p["B07"] = {[](W w) { w.Edit("case.toml", "bad.toml", "speed_m_s = 0.61", "speed_m_s = -0.61"); }};
  p["B08"] = {[](W w) { w.Edit("case.toml", "bad.toml", "EA_N = 9.0", "EA = 9.0"); }};
  p["B09"] = {[](W w) { w.Edit("case.toml", "bad.toml", "EA_N = 9.0", "EA_N = = 9"); }};
  p["B10"] = {[](W w) { w.Edit("case.toml", "bad.toml", "EA_N = 9.0\n", ""); }};
  p["B11"] = {[](W w) { w.Edit("case.toml", "bad.toml", "\nCn = 1.35", "\nCn = nan"); }};
  p["B12"] = {[](W w) { w.Edit("case.toml", "bad.toml", "\nCD = 0.5", "\nCD = inf"); }};
  p["B13"] = {[](W w) { w.Edit("case.toml", "bad.toml", "integrator = \"rk4\"", "integrator = \"euler\""); }};
  p["B14"] = {[](W w) { w.Write("bad.toml", ""); }};
  p["B15"] = {[](W w) { fs::create_directory(w / "bad.toml"); }};
  p["B16"] = {[](W) {}};
  p["B17"] = {[](W w) { w.Edit("case.toml", "bad.toml", "# Solid rubber", "# Solid \xFF rubber"); }};
  p["B18"] = {[](W w) { w.Write("bom.toml", kBom + w.Read("case.toml")); },
              {{"simulate", "case.toml", "--csv", "plain.csv", "--out", "plain.h5", "--quiet"}, "bom.csv", "plain.csv"}};
  p["B19"] = {[](W w) { w.Write("crlf.toml", WithCrlf(w.Read("case.toml"))); },
              {{"simulate", "case.toml", "--csv", "plain.csv", "--out", "plain.h5", "--quiet"}, "crlf.csv", "plain.csv"}};
  p["B20"] = {[](W w) { w.Sparse("huge.toml", 100u << 20); }};
  p["B60"] = {[](W) {}};  // /dev/zero
  p["B21"] = {[](W w) {
    w.Edit("case.toml", "bad.toml", "law = \"P\"", "law = \"" + std::string(1'000'000, 'P') + "\"");
  }};
  p["B22"] = {[](W w) {
    w.Edit("case.toml", "bad.toml",
           "kind = \"ramp\"\nspeed_m_s = 0.61\nstart_s = 0.0\nrise_time_s = 0.7\nshape = \"cosine\"\n",
           "kind = \"table\"\ntable_csv = \"winch.csv\"\n");
    w.Write("winch.csv", "time_s,speed_m_s\n0.0,0.0\n0.5,0.3\n0.4,0.61\n5.0,0.61\n");
  }};
  p["B61"] = {[](W w) {
    w.Edit("case.toml", "bad.toml",
           "kind = \"ramp\"\nspeed_m_s = 0.61\nstart_s = 0.0\nrise_time_s = 0.7\nshape = \"cosine\"\n",
           "kind = \"table\"\ntable_csv = \"winch.csv\"\n");
    w.Sparse("winch.csv", 100u << 20);
  }};
  // ---- numerical failure
  p["B23"] = {[](W w) { w.Copy("data/cases/ward_nylon_reelin.toml", "reelin.toml"); }};
  p["B24"] = {[](W w) {
    w.Copy("data/cases/meggitt_rubber_anchor_last.toml", "anchor.toml");
    w.Edit("anchor.toml", "allow.toml", "compression = \"smooth\"", "compression = \"allow\"");
  }};
  // ---- outputs and the command line
  p["B25"] = {[](W) {}};
  p["B26"] = {[](W w) { fs::create_directory(w / "results"); }};
  p["B27"] = {[](W) {}};
  p["B28"] = {[](W) {}};
  p["B29"] = {[](W) {}};
  // ---- experiment files and measured histories
  p["B30"] = {[](W w) { w.Edit("exp.toml", "bad_exp.toml", "case = \"case.toml\"", "case = \"nocase.toml\""); }};
  p["B31"] = {[](W w) { w.Edit("exp.toml", "bad_exp.toml", "column = \"top_tension_N\"", "column = \"top_tension_lbf\""); }};
  p["B32"] = {[](W w) {
    w.Edit("tt.csv", "unit.csv", "top_tension_N", "top_tension_furlong");
    w.Edit("exp.toml", "tmp.toml", "file = \"tt.csv\"", "file = \"unit.csv\"");
    w.Edit("tmp.toml", "bad_exp.toml", "column = \"top_tension_N\"", "column = \"top_tension_furlong\"");
  }};
  p["B33"] = {[](W w) { w.EditRow("bad.csv", 4, "0.094,nan"); w.ExperimentOn("bad.csv", "bad_exp.toml"); }};
  p["B34"] = {[](W w) { w.EditRow("bad.csv", 4, "0.094,-inf"); w.ExperimentOn("bad.csv", "bad_exp.toml"); }};
  p["B35"] = {[](W w) { w.EditRow("bad.csv", 4, "0.01,4.36"); w.ExperimentOn("bad.csv", "bad_exp.toml"); }};
  p["B36"] = {[](W w) {
    w.EditRow("bad.csv", 4, "0.052,4.36");
    w.ExperimentOn("bad.csv", "tmp.toml");
    w.Edit("tmp.toml", "bad_exp.toml", "sigma = 0.0438", "sigma = 0.0438\nsort = true");
  }};
  p["B37"] = {[](W w) { w.EditRow("bad.csv", 4, "0.094,4,36"); w.ExperimentOn("bad.csv", "bad_exp.toml"); }};
  p["B38"] = {[](W w) { w.EditRow("bad.csv", 4, "0.094,4.3x"); w.ExperimentOn("bad.csv", "bad_exp.toml"); }};
  p["B39"] = {[](W w) { w.Write("bad.csv", ""); w.ExperimentOn("bad.csv", "bad_exp.toml"); }};
  p["B40"] = {[](W w) { w.Write("bad.csv", "time_s,top_tension_N\n"); w.ExperimentOn("bad.csv", "bad_exp.toml"); }};
  p["B41"] = {[](W w) { fs::create_directory(w / "bad.csv"); w.ExperimentOn("bad.csv", "bad_exp.toml"); }};
  p["B42"] = {[](W w) {
    w.Write("bom.csv", kBom + w.Read("tt.csv"));
    w.Write("bom_exp.toml", kBom + w.Read("exp.toml"));
    w.Edit("bom_exp.toml", "bom_exp.toml", "file = \"tt.csv\"", "file = \"bom.csv\"");
  }, {{"fit", "exp.toml", "--quiet", "--out", "plain_fit"}, "bom_fit/fit.json", "plain_fit/fit.json"}};
  p["B43"] = {[](W w) {
    w.Write("crlf.csv", WithCrlf(w.Read("tt.csv")));
    w.ExperimentOn("crlf.csv", "tmp.toml");
    w.Write("crlf_exp.toml", WithCrlf(w.Read("tmp.toml")));
  }, {{"fit", "exp.toml", "--quiet", "--out", "plain_fit"}, "crlf_fit/fit.json", "plain_fit/fit.json"}};
  p["B44"] = {[](W w) { w.Sparse("huge.csv", 100u << 20); w.ExperimentOn("huge.csv", "bad_exp.toml"); }};
  p["B45"] = {[](W w) {
    w.Write("long.csv", "time_s,top_tension_N\n0.0," + std::string(17u << 20, '4') + "\n");
    w.ExperimentOn("long.csv", "bad_exp.toml");
  }};
  p["B46"] = {[](W w) { w.Edit("exp.toml", "bad_exp.toml", "sigma = 0.0438", "sigma = 0"); }};
  p["B47"] = {[](W w) { w.Edit("exp.toml", "bad_exp.toml", "quantity = \"top_tension\"", "quantity = \"top_tensoin\""); }};
  p["B48"] = {[](W w) { w.Edit("exp.toml", "bad_exp.toml", "sigma = 0.0438", "sigma = 0.0438\nwindow_s = [6.0, 7.0]"); }};
  p["B63"] = {[](W w) { w.Edit("case.toml", "bad.toml", "[water]", "[anchor]\nposition_m = [0.0, -1.0]\n\n[water]"); }};
  p["B64"] = {[](W w) { w.Edit("case.toml", "bad.toml", "nodes = 10", "nodes = 10\nelements = 4"); }};
  p["B65"] = {[](W w) { w.Edit("case.toml", "bad.toml", "nodes = 10", "elements = 100\ndegree = 6"); }};
  p["B66"] = {[](W) {}};
  p["B85"] = {[](W) {}};
  p["B67"] = {[](W w) { w.Edit("case.toml", "bad.toml", "[winch]", "[seabed]\nfriction = 0.3\n\n[winch]"); }};
  p["B68"] = {[](W w) { w.Edit("case.toml", "bad.toml", "\nCm = 1.0", "\nCm = 1.0\nweight_in_water_N_m = 0.2"); }};
  p["B70"] = {[](W) {}};
  p["B75"] = {[](W) {}};
  p["B79"] = {[](W w) {
    w.Edit("case.toml", "bad.toml", "kind = \"fixed\"\nposition_m = [0.0, 0.0]",
           "kind = \"table\"\ntable_time_s = [0.0, 1.0]\ntable_x_m = [0.0, 0.5]\ntable_y_m = [0.0, 0.0]");
  }};
  p["B86"] = {[](W w) {
    w.Edit("case.toml", "bad.toml",
           "kind = \"ramp\"\nspeed_m_s = 0.61\nstart_s = 0.0\nrise_time_s = 0.7\nshape = \"cosine\"",
           "kind = \"table\"\ntable_time_s = [0.0, 1.0]\ntable_speed_m_s = [0.61, 0.61]");
  }};
  p["B74"] = {[](W w) { w.Edit("case.toml", "bad.toml", "\nCm = 1.0", "\nCm = 1.0\nconstruction = \"chain\""); }};
  p["B71"] = {[](W w) {
    w.Edit("exp.toml", "bad_exp.toml", "sigma = 0.0438", "sigma = 0.0438\nvalue_window = [500.0, 600.0]");
  }};
  p["B72"] = {[](W w) {
    w.Edit("exp.toml", "bad_exp.toml", "sigma = 0.0438", "sigma = 0.0438\n\n[numerics]\ndifference_step = 0.01");
  }};
  p["B73"] = {[](W w) {
    w.Edit("exp.toml", "bad_exp.toml", "sigma = 0.0438", "sigma = 0.0438\n\n[numerics]\nderivatives = \"finite\"");
  }};
  p["B76"] = {[](W w) {
    w.Edit("exp.toml", "bad_exp.toml", "sigma = 0.0438", "sigma = 0.0438\n\n[fit]\npredict = [\"other.toml\"]");
  }};
  p["B77"] = {[](W w) {
    w.Edit("exp.toml", "bad_exp.toml", "sigma = 0.0438", "sigma = 0.0438\n\n[fit]\njoint = [\"my fits\"]");
  }};
  p["B69"] = {[](W w) {
    w.Edit("case.toml", "bad.toml", "[winch]", "[seabed]\ny_m = -2.0\nstiffness_Pa_per_m = 0\n\n[winch]");
  }};
  p["B62"] = {[](W w) {
    w.Edit("exp.toml", "bad_exp.toml", "sigma = 0.0438",
           "sigma = 0.0438\ntime_shift = \"free\"\ntime_shift_s = 0.2\ntime_shift_range_s = [-0.1, 0.1]");
  }};
  p["B49"] = {[](W w) { w.Edit("case.toml", "short.toml", "duration_s = 5.0", "duration_s = 2.0");
                        w.Edit("exp.toml", "bad_exp.toml", "case = \"case.toml\"", "case = \"short.toml\""); }};
  p["B78"] = {[](W w) {  // every time in ms: "0.017" -> "17" (rounded: the times have 3 decimals)
    std::istringstream in(w.Read("tt.csv"));
    std::string text, line;
    std::getline(in, line);
    text = line + "\n";
    while (std::getline(in, line)) {
      const size_t comma = line.find(',');
      text += std::to_string(std::lround(std::stod(line.substr(0, comma)) * 1000.0)) + line.substr(comma) + "\n";
    }
    w.Write("ms.csv", text);
    w.ExperimentOn("ms.csv", "bad_exp.toml");
  }};
  p["B50"] = {[](W w) {
    w.Edit("exp.toml", "bad_exp.toml", "[[history]]", "[[history]]\nlabel = \"again\"\n[[history]]");
  }};
  // ---- the fit's command line
  p["B51"] = {[](W) {}};
  p["B52"] = {[](W) {}};
  p["B53"] = {[](W) {}};
  p["B54"] = {[](W) {}};
  p["B55"] = {[](W) {}};
  p["B56"] = {[](W) {}};
  p["B57"] = {[](W) {}};
  // ---- reports
  p["B58"] = {[](W w) { fs::create_directory(w / "not_a_fit"); }};
  p["B59"] = {[](W w) { fs::create_directory(w / "broken_fit"); w.Write("broken_fit/fit.json", "{\"format\": \"cablefit-fit\", "); }};
  p["B84"] = {[](W w) { fs::create_directory(w / "not_a_fit"); }};
  // Campaign files (docs/campaigns.md).
  const std::string campaign = "[campaign]\nname = \"c\"\n\n";
  const std::string sweep = "[[sweep]]\nname = \"s\"\ncase = \"case.toml\"\n";
  p["B80"] = {[=](W w) { w.Write("campaign.toml", campaign + "[[fit]]\nname = \"a\"\nexperiments = [\"nope.toml\"]\n"); }};
  p["B81"] = {[=](W w) { w.Write("campaign.toml", campaign + sweep + "key = \"sphere.Cx\"\nvalues = [0.5]\n"); }};
  p["B82"] = {[=](W w) { w.Write("campaign.toml", campaign + sweep + "key = \"sphere.CD\"\nvalues = []\n"); }};
  p["B83"] = {[=](W w) {
    w.Write("campaign.toml", campaign + sweep + "key = \"sphere.CD\"\nvalues = [0.5]\n\n" + sweep +
                                 "key = \"cable.Cn\"\nvalues = [1.0]\n");
  }};
  return p;
}

// The outputs a command would write, from its arguments: --out/-o, --csv, and for fit
// the default fit_out.
std::vector<fs::path> Outputs(const std::vector<std::string>& args, const fs::path& dir) {
  std::vector<fs::path> outputs;
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--out" || args[i] == "-o" || args[i] == "--csv") outputs.push_back(dir / args[i + 1]);
  if (!args.empty() && args[0] == "fit" && outputs.empty()) outputs.push_back(dir / "fit_out");
  return outputs;
}

bool HasTemporaries(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The numbers of a result file, without what differs between two correct runs on
// differently named inputs (times, paths, digests): a CSV without its "#" provenance
// lines; of fit.json the parameters, the coefficients and the final cost.
std::string Numbers(const fs::path& path) {
  const std::string text = ReadWholeFile(path);
  if (path.extension() != ".json") {
    std::string rows;
    for (const std::string& line : Lines(text))
      if (line.rfind("#", 0) != 0) rows += line + "\n";
    return rows;
  }
  const nlohmann::json j = nlohmann::json::parse(text);
  nlohmann::json numbers = {{"parameters", j.at("parameters")},
                            {"final_cost", j.at("solver").at("final_cost")}};
  for (const auto& experiment : j.at("experiments"))
    numbers["coefficients"].push_back(experiment.at("coefficients"));
  return numbers.dump();
}

const std::vector<Entry>& Catalogue() {
  static const std::vector<Entry> entries = ReadCatalogue(kSource / "docs/bad-inputs.md");
  return entries;
}

TEST(BadInputsCatalogue, EveryEntryIsCompleteAndHasASetup) {
  const auto preparations = Preparations();
  ASSERT_GE(Catalogue().size(), 30u) << "docs/bad-inputs.md lists too few entries";
  std::map<std::string, int> seen;
  for (const Entry& e : Catalogue()) {
    EXPECT_EQ(++seen[e.id], 1) << e.id << " appears twice in docs/bad-inputs.md";
    EXPECT_FALSE(e.args.empty()) << e.id << ": no \"$ cablefit ...\" line";
    EXPECT_GE(e.exit_code, 0) << e.id << ": no [exit N] line";
    EXPECT_TRUE(preparations.count(e.id)) << e.id << " has no setup in tests/bad_inputs_test.cc";
  }
  for (const auto& [id, unused] : preparations)
    EXPECT_TRUE(seen.count(id)) << id << " has a setup but no entry in docs/bad-inputs.md";
}

class BadInputTest : public testing::TestWithParam<Entry> {};

TEST_P(BadInputTest, MessageExitCodeAndNoOutput) {
  const Entry& e = GetParam();
  ASSERT_TRUE(fs::exists(kBinary)) << kBinary << ": build the cablefit target first";
  const auto preparations = Preparations();
  ASSERT_TRUE(preparations.count(e.id)) << e.id << " has no setup";
  const Preparation& prep = preparations.at(e.id);
  Workspace w;
  prep.setup(w);

  const ProcessResult r = RunProcess(kBinary, e.args, w.dir(), kLimit_s);
  ASSERT_FALSE(r.timed_out) << e.id << ": still running after " << kLimit_s << " s";
  ASSERT_EQ(r.signal, 0) << e.id << ": killed by signal " << r.signal << "\n" << r.err;
  EXPECT_EQ(r.exit_code, e.exit_code) << e.id << " " << e.title << "\nstderr:\n" << r.err;

  // The documented lines, in order, each a whole line of stderr.
  const std::vector<std::string> got = Lines(r.err);
  std::size_t next = 0;
  for (const std::string& want : e.stderr_lines) {
    while (next < got.size() && got[next] != want) ++next;
    EXPECT_LT(next, got.size()) << e.id << ": stderr lacks the line\n  " << want
                                << "\nstderr was:\n" << r.err;
    if (next < got.size()) ++next;
  }
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  // A sanitizer report (in the sanitizer build) must not pass for an expected failure.
  EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("runtime error:"), std::string::npos) << r.err;
  if (e.exit_code == 0) {
    EXPECT_EQ(r.err.find("error:"), std::string::npos) << r.err;
  }

  if (e.id == "B57") {  // did not converge: the outputs are written, and say so
    EXPECT_TRUE(fs::exists(w / "fit_out/fit.h5"));
    EXPECT_NE(w.Read("fit_out/fit.json").find("\"converged\": false"), std::string::npos);
  } else if (e.exit_code != 0) {
    for (const fs::path& out : Outputs(e.args, w.dir())) {
      EXPECT_FALSE(fs::exists(out) && !fs::is_directory(out)) << e.id << " wrote " << out;
      if (fs::is_directory(out)) {
        EXPECT_TRUE(fs::is_empty(out)) << e.id << " wrote into " << out;
      }
    }
  }
  EXPECT_FALSE(HasTemporaries(w.dir())) << e.id << " left a temporary file";

  if (!prep.works_like.reference_args.empty()) {
    const ProcessResult plain = RunProcess(kBinary, prep.works_like.reference_args, w.dir(), kLimit_s);
    ASSERT_EQ(plain.exit_code, 0) << plain.err;
    const fs::path mine = w / prep.works_like.output;
    const fs::path reference = w / prep.works_like.reference_output;
    ASSERT_TRUE(fs::exists(mine)) << e.id << ": no " << mine << " written";
    ASSERT_TRUE(fs::exists(reference)) << reference;
    EXPECT_TRUE(Numbers(mine) == Numbers(reference))
        << e.id << ": " << mine << " differs from the plain file's " << reference;
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputTest, testing::ValuesIn(Catalogue()),
                         [](const testing::TestParamInfo<Entry>& info) { return info.param.id; });

}  // namespace bad_inputs_test
}  // namespace cablefit
