// Writes a SimulationResult to disk: an HDF5 file with every output and its provenance,
// and a CSV of the per-sample scalars. Both are written atomically (src/atomic_file.h):
// an existing file is replaced only by a complete new one.
//
// HDF5 layout (every dataset float64, SI, the unit in the name and in a `units`
// attribute; samples along the first axis; h5py reads it with no custom code):
//   /time_s                                         (samples,)
//   /top/tension_N, /top/wall_tension_N             (samples,)
//   /sphere/tension_N, /sphere/wall_tension_N, /sphere/x_m, /sphere/y_m,
//   /sphere/vx_m_s, /sphere/vy_m_s                  (samples,)   /anchor/... for an anchored end
//                                                   (root attribute end0: "sphere" or "anchor")
//   /winch/unstretched_length_m, /winch/payout_rate_m_s          (samples,)
//   /cable/stretched_length_m, /cable/min_tension_N              (samples,)
//   /nodes/sigma                                    (nodes,)   node 0 = the s = 0 end
//   /nodes/x_m, y_m, vx_m_s, vy_m_s, tension_N      (samples, nodes), C order
//   /integrator  group; attributes name, steps, rejected_steps, rhs_evaluations,
//                jacobian_evaluations, lu_factorizations, newton_iterations,
//                min_step_s, max_step_s
// Root attributes: format ("cablefit-result"), format_version (1), case_name,
// case_description, case_path, case_text, cablefit_version, git_commit, command_line,
// created_utc, wall_time_s, initial_top_tension_N, slack_time_s, first_slack_time_s
// (NaN if never slack), max_node_y_m, warnings (1-D array of strings, possibly empty),
// input_sha256sum (1-D array: one "<sha256>  <absolute path>" line per input file, the
// case file first, then its CSV tables; `sha256sum -c` checks them).
// Strings are variable-length UTF-8 (h5py: str).
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "src/simulation.h"

namespace cablefit {

// Throws IoError if the file cannot be written (the message names the path and the
// HDF5 or system error), std::invalid_argument if the result's arrays disagree in size.
// command_line is recorded as the root attribute `command_line`.
void WriteResultHdf5(const SimulationResult& result, const std::string& path,
                     const std::string& command_line = "");

// Several results in one file (e.g. the fitted simulation of each experiment of a fit):
// each in a group /<name> with the layout above (its attributes on the group); root
// attributes format ("cablefit-results"), format_version, cablefit_version, git_commit,
// command_line, created_utc and the given extra string attributes. Names must be
// non-empty and contain no '/'.
// A series written beside a group's simulation, in its subgroup `group` ("a/b", created
// as needed), e.g. a fit's per-history model values at the data times.
struct ExtraSeries {
  std::string group;
  std::string name;
  std::vector<double> values;
  std::string unit;
  std::string description;
};

struct ResultGroup {
  std::string name;
  SimulationResult result;
  std::vector<ExtraSeries> extra;
};

void WriteResultsHdf5(const std::vector<ResultGroup>& results, const std::string& path,
                      const std::string& command_line = "",
                      const std::vector<std::pair<std::string, std::string>>& root_attributes = {});

// A dataset of a file of tables (WriteTablesHdf5): float64 of shape `dims` from row-major
// `values`, or, where `strings` is not empty, a 1-D array of those strings; `path` names it
// ("fits/payout/value"), its groups created as needed.
struct TableDataset {
  std::string path;
  std::vector<size_t> dims;
  std::vector<double> values;
  std::vector<std::string> strings;
  std::string unit;  // the `units` attribute ("1" for a dimensionless number, "" for text)
  std::string description;
};

// Writes the datasets and the root's string attributes atomically, with no time stamps in
// the file: the same arguments give the same bytes (a campaign's merged result, whatever
// ran its tasks). Errors as WriteResultHdf5.
void WriteTablesHdf5(const std::string& path, const std::vector<std::pair<std::string, std::string>>& root_attributes,
                     const std::vector<TableDataset>& datasets);

// A label as an HDF5 link name: '/' (the path separator) becomes '_', and an empty or "."
// name becomes "_". Two labels that map to one name (a/b and a_b) are told apart by the
// caller (fit/fit_output.cc appends " (2)", ...).
std::string HistoryGroupName(const std::string& label);

// One row per sample, header
// time_s,top_tension_N,top_wall_tension_N,sphere_tension_N,sphere_wall_tension_N,
// sphere_x_m,sphere_y_m,sphere_vx_m_s,sphere_vy_m_s,unstretched_length_m,
// payout_rate_m_s,stretched_length_m,min_tension_N
// each value the shortest text that reads back exactly, after kCsvCommentLines "# "
// comment lines that record the provenance: the cablefit version and commit, the command
// line, and "inputs (sha256  path): <sha256>  <path>; ..." for every input file (a fixed
// count: numpy.genfromtxt(path, delimiter=",", names=True, skip_header=3); pandas takes
// comment="#"; cablefit's own CSV readers skip them). Errors as WriteResultHdf5.
inline constexpr int kCsvCommentLines = 3;
void WriteResultCsv(const SimulationResult& result, const std::string& path,
                    const std::string& command_line = "");

// The spec's inputs as sha256sum lines "<sha256>  <absolute path>".
std::vector<std::string> InputSha256Lines(const CaseSpec& spec);

// The current UTC time as 2026-12-13T10:45:47Z, recorded in outputs; and a given time so.
std::string UtcTimestamp();
std::string UtcTimestamp(std::chrono::system_clock::time_point t);

// Throws std::invalid_argument, naming the field and both sizes, unless every
// per-sample vector has time_s.size() entries and every node matrix is samples x nodes.
void CheckResultShapes(const SimulationResult& result);

}  // namespace cablefit
