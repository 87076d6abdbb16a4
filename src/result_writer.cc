// HDF5 and CSV output of a SimulationResult (layout in result_writer.h). The HDF5 file is
// written with the C API; HDF5's automatic error printing is switched off while writing
// and a failing call becomes one IoError naming the path, the operation and HDF5's own
// innermost description of the failure.
#include "src/result_writer.h"

#include <hdf5.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "src/atomic_file.h"
#include "src/integrator_common.h"
#include "src/version.h"

namespace cablefit {
namespace {

// ---------------------------------------------------------------------------------------
// Shape checks.

void CheckLength(const char* name, size_t size, size_t samples) {
  if (size != samples) {
    throw std::invalid_argument("SimulationResult::" + std::string(name) + " has " +
                                std::to_string(size) + " entries, time_s has " +
                                std::to_string(samples));
  }
}

void CheckMatrix(const char* name, const SimulationResult::NodeHistory& m, size_t samples, size_t nodes) {
  const bool empty_ok = samples == 0 && m.rows() == 0;
  if (!empty_ok &&
      (static_cast<size_t>(m.rows()) != samples || static_cast<size_t>(m.cols()) != nodes)) {
    throw std::invalid_argument("SimulationResult::" + std::string(name) + " is " +
                                std::to_string(m.rows()) + " x " + std::to_string(m.cols()) +
                                ", expected samples x nodes = " + std::to_string(samples) + " x " +
                                std::to_string(nodes));
  }
}

// ---------------------------------------------------------------------------------------
// HDF5 helpers.

// Switches HDF5's automatic error printing off for the lifetime of the object.
// Every per-sample output channel, once: the HDF5 group and dataset, the CSV column (the
// group prefix for the ends) and its unit and meaning. The s = 0 end's group is named after
// it ("sphere" or "anchor"); kEnd0 marks it.
constexpr const char* kEnd0 = "";
struct Channel {
  const char* group;  // "" for the file's root, kEnd0 for the s = 0 end's group
  const char* name;
  const char* unit;
  const char* description;  // "%s" stands for the s = 0 end's name
  std::vector<double> SimulationResult::*values;
};
const Channel kChannels[] = {
    {nullptr, "time_s", "s", "sample time", &SimulationResult::time_s},
    {"top", "tension_N", "N", "effective tension at the prescribed (top) end", &SimulationResult::top_tension_N},
    {"top", "wall_tension_N", "N", "wall tension at the prescribed (top) end", &SimulationResult::top_wall_tension_N},
    {kEnd0, "tension_N", "N", "effective tension at the %s end", &SimulationResult::sphere_tension_N},
    {kEnd0, "wall_tension_N", "N", "wall tension at the %s end", &SimulationResult::sphere_wall_tension_N},
    {kEnd0, "x_m", "m", "%s position x", &SimulationResult::sphere_x_m},
    {kEnd0, "y_m", "m", "%s position y (up, surface y = 0)", &SimulationResult::sphere_y_m},
    {kEnd0, "vx_m_s", "m/s", "%s velocity x", &SimulationResult::sphere_vx_m_s},
    {kEnd0, "vy_m_s", "m/s", "%s velocity y", &SimulationResult::sphere_vy_m_s},
    {"winch", "unstretched_length_m", "m", "unstretched cable length lambda(t)", &SimulationResult::unstretched_length_m},
    {"winch", "payout_rate_m_s", "m/s", "d lambda / dt (unstretched), > 0 payout", &SimulationResult::payout_rate_m_s},
    {"cable", "stretched_length_m", "m", "stretched cable length", &SimulationResult::stretched_length_m},
    {"cable", "min_tension_N", "N", "minimum over nodes of the effective tension", &SimulationResult::min_tension_N},
};

std::string GroupOf(const Channel& c, const SimulationResult& r) {
  if (c.group == nullptr) return "";
  return c.group == kEnd0 ? EndName(r.spec.end0) : c.group;
}

// The CSV column: the ends' channels carry their group as a prefix (top_tension_N,
// sphere_x_m), the others their bare name.
std::string CsvColumn(const Channel& c, const SimulationResult& r) {
  const std::string group = GroupOf(c, r);
  const bool end = c.group == kEnd0 || group == "top";
  return end ? group + "_" + c.name : c.name;
}

std::string Describe(const Channel& c, const SimulationResult& r) {
  std::string text = c.description;
  const size_t at = text.find("%s");
  if (at != std::string::npos) text.replace(at, 2, EndName(r.spec.end0));
  return text;
}

class ScopedSilentHdf5Errors {
 public:
  ScopedSilentHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &old_func_, &old_data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~ScopedSilentHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, old_func_, old_data_); }
  ScopedSilentHdf5Errors(const ScopedSilentHdf5Errors&) = delete;
  ScopedSilentHdf5Errors& operator=(const ScopedSilentHdf5Errors&) = delete;

 private:
  H5E_auto2_t old_func_ = nullptr;
  void* old_data_ = nullptr;
};

herr_t CollectError(unsigned /*n*/, const H5E_error2_t* error, void* data) {
  auto* descriptions = static_cast<std::vector<std::string>*>(data);
  descriptions->push_back(error->desc != nullptr ? error->desc : "");
  return 0;
}

// HDF5's innermost description of the current error ("unable to open file: name = ...,
// errno = 13, error message = 'Permission denied' ..."), then clears the stack.
std::string Hdf5ErrorDescription() {
  std::vector<std::string> descriptions;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, CollectError, &descriptions);
  H5Eclear2(H5E_DEFAULT);
  for (const std::string& d : descriptions) {
    if (!d.empty()) return d;
  }
  return "unknown HDF5 error";
}

// An open HDF5 identifier, closed by the destructor.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  // Closes now; returns HDF5's status.
  herr_t Close() {
    const herr_t status = close_(id_);
    id_ = -1;
    return status;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// Writes one file; every HDF5 call goes through Check, which throws on failure.
class Hdf5Writer {
 public:
  explicit Hdf5Writer(std::string final_path) : final_path_(std::move(final_path)) {}

  template <typename Id>
  Id Check(Id status, const std::string& what) const {
    if (status < 0) {
      throw IoError("cannot write '" + final_path_ + "': HDF5 failed to " + what + ": " +
                    Hdf5ErrorDescription());
    }
    return status;
  }

  hid_t VariableStringType() const {
    const hid_t type = Check(H5Tcopy(H5T_C_S1), "create a string type");
    if (H5Tset_size(type, H5T_VARIABLE) < 0 || H5Tset_cset(type, H5T_CSET_UTF8) < 0) {
      H5Tclose(type);
      Check(-1, "set up a string type");
    }
    return type;
  }

  Handle CreateGroup(hid_t parent, const std::string& name) const {
    return Handle(Check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                        "create group " + name),
                  H5Gclose);
  }

  void StringAttribute(hid_t loc, const std::string& name, const std::string& value) const {
    Handle type(VariableStringType(), H5Tclose);
    Handle space(Check(H5Screate(H5S_SCALAR), "create a dataspace"), H5Sclose);
    Handle attribute(
        Check(H5Acreate2(loc, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              "create attribute " + name),
        H5Aclose);
    const char* data = value.c_str();
    Check(H5Awrite(attribute.get(), type.get(), &data), "write attribute " + name);
  }

  void StringArrayAttribute(hid_t loc, const std::string& name,
                            const std::vector<std::string>& values) const {
    Handle type(VariableStringType(), H5Tclose);
    const hsize_t dims[1] = {values.size()};
    Handle space(Check(H5Screate_simple(1, dims, nullptr), "create a dataspace"), H5Sclose);
    Handle attribute(
        Check(H5Acreate2(loc, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              "create attribute " + name),
        H5Aclose);
    std::vector<const char*> data(values.size() + 1, "");  // never a null buffer
    for (size_t i = 0; i < values.size(); ++i) data[i] = values[i].c_str();
    Check(H5Awrite(attribute.get(), type.get(), data.data()), "write attribute " + name);
  }

  void DoubleAttribute(hid_t loc, const std::string& name, double value) const {
    Handle space(Check(H5Screate(H5S_SCALAR), "create a dataspace"), H5Sclose);
    Handle attribute(
        Check(H5Acreate2(loc, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              "create attribute " + name),
        H5Aclose);
    Check(H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
  }

  void IntegerAttribute(hid_t loc, const std::string& name, long long value) const {
    Handle space(Check(H5Screate(H5S_SCALAR), "create a dataspace"), H5Sclose);
    Handle attribute(
        Check(H5Acreate2(loc, name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              "create attribute " + name),
        H5Aclose);
    Check(H5Awrite(attribute.get(), H5T_NATIVE_LLONG, &value), "write attribute " + name);
  }

  // A float64 dataset of the given shape from row-major data, with `units` and
  // `description` attributes.
  void Dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
               const double* row_major, const char* units, const std::string& description,
               hid_t lcpl = H5P_DEFAULT, hid_t dcpl = H5P_DEFAULT) const {
    Handle space(Check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                       "create the dataspace of " + name),
                 H5Sclose);
    Handle dataset(Check(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, space.get(), lcpl,
                                    dcpl, H5P_DEFAULT),
                         "create dataset " + name),
                   H5Dclose);
    hsize_t count = 1;
    for (hsize_t d : dims) count *= d;
    if (count > 0) {
      Check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, row_major),
            "write dataset " + name);
    }
    StringAttribute(dataset.get(), "units", units);
    StringAttribute(dataset.get(), "description", description);
  }

  void Series(hid_t loc, const std::string& name, const std::vector<double>& values,
              const char* units, const std::string& description) const {
    Dataset(loc, name, {values.size()}, values.data(), units, description);
  }

  // samples x nodes, in C order like the matrix.
  void NodeMatrix(hid_t loc, const std::string& name, const SimulationResult::NodeHistory& m, size_t samples,
                  size_t nodes, const char* units, const std::string& description) const {
    const bool whole = static_cast<size_t>(m.rows()) == samples && static_cast<size_t>(m.cols()) == nodes;
    if (whole) {
      Dataset(loc, name, {samples, nodes}, m.data(), units, description);
      return;
    }
    const std::vector<double> zeros(samples * nodes, 0.0);  // a result without node histories
    Dataset(loc, name, {samples, nodes}, zeros.data(), units, description);
  }

 private:
  std::string final_path_;
};

void WriteContents(const Hdf5Writer& w, hid_t file, const SimulationResult& r,
                   const std::string& command_line) {
  const size_t samples = r.time_s.size();
  const size_t nodes = r.node_sigma.size();

  w.StringAttribute(file, "format", "cablefit-result");
  w.IntegerAttribute(file, "format_version", 1);
  w.StringAttribute(file, "case_name", r.spec.name);
  w.StringAttribute(file, "case_description", r.spec.description);
  w.StringAttribute(file, "case_path", r.spec.source_path);
  w.StringAttribute(file, "case_text", r.spec.source_text);
  w.StringAttribute(file, "cablefit_version", kVersion);
  w.StringAttribute(file, "git_commit", kGitCommit);
  w.StringAttribute(file, "command_line", command_line);
  w.StringAttribute(file, "created_utc", UtcTimestamp());
  w.DoubleAttribute(file, "wall_time_s", r.wall_time_s);
  w.DoubleAttribute(file, "initial_top_tension_N", r.initial_top_tension_N);
  w.DoubleAttribute(file, "slack_time_s", r.slack_time_s);
  w.DoubleAttribute(file, "first_slack_time_s", r.first_slack_time_s);
  w.DoubleAttribute(file, "max_node_y_m", r.max_node_y_m);
  w.StringAttribute(file, "end0", EndName(r.spec.end0));  // what the s = 0 end is: its group's name
  w.IntegerAttribute(file, "mesh_elements", r.spec.numerics.elements);
  w.IntegerAttribute(file, "mesh_degree", r.spec.numerics.Degree());
  w.StringArrayAttribute(file, "warnings", r.warnings);
  w.StringArrayAttribute(file, "input_sha256sum", InputSha256Lines(r.spec));

  // The table lists each group's channels together: one group per run of them.
  const size_t count = std::size(kChannels);
  for (size_t i = 0; i < count;) {
    const std::string name = GroupOf(kChannels[i], r);
    size_t end = i;
    while (end < count && GroupOf(kChannels[end], r) == name) ++end;
    if (name.empty()) {
      for (; i < end; ++i) w.Series(file, kChannels[i].name, r.*kChannels[i].values, kChannels[i].unit, Describe(kChannels[i], r));
      continue;
    }
    Handle group = w.CreateGroup(file, name);
    for (; i < end; ++i)
      w.Series(group.get(), kChannels[i].name, r.*kChannels[i].values, kChannels[i].unit, Describe(kChannels[i], r));
  }
  {
    Handle group = w.CreateGroup(file, "nodes");
    w.Series(group.get(), "sigma", r.node_sigma, "1",
             "mesh node coordinate sigma = s / lambda, node 0 = the " + std::string(EndName(r.spec.end0)) + " end");
    w.NodeMatrix(group.get(), "x_m", r.node_x_m, samples, nodes, "m",
                 "node position x, samples x nodes");
    w.NodeMatrix(group.get(), "y_m", r.node_y_m, samples, nodes, "m",
                 "node position y, samples x nodes");
    w.NodeMatrix(group.get(), "vx_m_s", r.node_vx_m_s, samples, nodes, "m/s",
                 "node velocity x, samples x nodes");
    w.NodeMatrix(group.get(), "vy_m_s", r.node_vy_m_s, samples, nodes, "m/s",
                 "node velocity y, samples x nodes");
    w.NodeMatrix(group.get(), "tension_N", r.node_tension_N, samples, nodes, "N",
                 "node effective tension, samples x nodes");
  }
  {
    // The prescribed end's motion, under its group as the other ends' is: the last node's
    // (HDF5 only: CSV columns stay as they were).
    Handle top(w.Check(H5Gopen2(file, "top", H5P_DEFAULT), "open group top"), H5Gclose);
    struct Motion {
      const char* name;
      const SimulationResult::NodeHistory* nodes;
      const char* unit;
      const char* description;
    };
    const Motion motion[] = {{"x_m", &r.node_x_m, "m", "prescribed (top) end position x"},
                             {"y_m", &r.node_y_m, "m", "prescribed (top) end position y"},
                             {"vx_m_s", &r.node_vx_m_s, "m/s", "prescribed (top) end velocity x"},
                             {"vy_m_s", &r.node_vy_m_s, "m/s", "prescribed (top) end velocity y"}};
    for (const Motion& m : motion) {
      std::vector<double> column(samples, 0.0);
      if (nodes > 0 && static_cast<size_t>(m.nodes->rows()) == samples) {
        const Eigen::Index last = static_cast<Eigen::Index>(nodes) - 1;
        for (size_t i = 0; i < samples; ++i) column[i] = (*m.nodes)(static_cast<Eigen::Index>(i), last);
      }
      w.Series(top.get(), m.name, column, m.unit, m.description);
    }
  }
  {
    Handle integrator = w.CreateGroup(file, "integrator");
    const IntegratorStats& s = r.stats;
    w.StringAttribute(integrator.get(), "name", internal::SchemeName(r.spec.numerics.integrator));
    w.IntegerAttribute(integrator.get(), "steps", s.steps);
    w.IntegerAttribute(integrator.get(), "rejected_steps", s.rejected_steps);
    w.IntegerAttribute(integrator.get(), "rhs_evaluations", s.rhs_evaluations);
    w.IntegerAttribute(integrator.get(), "jacobian_evaluations", s.jacobian_evaluations);
    w.IntegerAttribute(integrator.get(), "lu_factorizations", s.lu_factorizations);
    w.IntegerAttribute(integrator.get(), "newton_iterations", s.newton_iterations);
    w.DoubleAttribute(integrator.get(), "min_step_s", s.min_step_s);
    w.DoubleAttribute(integrator.get(), "max_step_s", s.max_step_s);
  }
}

// The shortest text that reads back as x exactly (0.03, not 0.029999999999999999).
void AppendNumber(std::string* out, double x) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  if (ec != std::errc()) throw std::logic_error("to_chars failed");  // 32 chars always suffice
  out->append(buffer, end);
}

}  // namespace

// From the system clock by calendar arithmetic (std::chrono's civil calendar): glibc's
// gmtime_r reads and parses /etc/localtime first (tzset), 0.1 ms of a short simulate.
std::string UtcTimestamp() { return UtcTimestamp(std::chrono::system_clock::now()); }

std::string UtcTimestamp(std::chrono::system_clock::time_point t) {
  using namespace std::chrono;
  const auto now = floor<seconds>(t);
  const auto day = floor<days>(now);
  const year_month_day date{day};
  const hh_mm_ss<seconds> time{now - day};
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%04d-%02u-%02uT%02d:%02d:%02dZ", static_cast<int>(date.year()),
                static_cast<unsigned>(date.month()), static_cast<unsigned>(date.day()),
                static_cast<int>(time.hours().count()), static_cast<int>(time.minutes().count()),
                static_cast<int>(time.seconds().count()));
  return buffer;
}

void CheckResultShapes(const SimulationResult& r) {
  const size_t n = r.time_s.size();
  for (const Channel& c : kChannels) CheckLength(CsvColumn(c, r).c_str(), (r.*c.values).size(), n);
  const size_t m = r.node_sigma.size();
  CheckMatrix("node_x_m", r.node_x_m, n, m);
  CheckMatrix("node_y_m", r.node_y_m, n, m);
  CheckMatrix("node_vx_m_s", r.node_vx_m_s, n, m);
  CheckMatrix("node_vy_m_s", r.node_vy_m_s, n, m);
  CheckMatrix("node_tension_N", r.node_tension_N, n, m);
}

namespace {

// Writes an HDF5 file atomically: `contents(writer, file)` fills a new file under a
// temporary name, which is flushed, closed and renamed over path.
template <typename Contents>
void WriteHdf5Atomically(const std::string& path, Contents&& contents) {
  WriteFileAtomically(path, [&](const std::string& temporary) {
    ScopedSilentHdf5Errors silent;
    const Hdf5Writer w(path);
    Handle file(w.Check(H5Fcreate(temporary.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT),
                        "create temporary file '" + temporary + "'"),
                H5Fclose);
    contents(w, file.get());
    w.Check(H5Fflush(file.get(), H5F_SCOPE_LOCAL), "flush the file");
    w.Check(file.Close(), "close the file");
  });
}

}  // namespace

void WriteResultHdf5(const SimulationResult& result, const std::string& path,
                     const std::string& command_line) {
  CheckResultShapes(result);
  WriteHdf5Atomically(path, [&](const Hdf5Writer& w, hid_t file) { WriteContents(w, file, result, command_line); });
}

std::string HistoryGroupName(const std::string& label) {
  std::string name = label;
  for (char& c : name)
    if (c == '/') c = '_';
  return name.empty() || name == "." ? "_" : name;
}

void WriteResultsHdf5(const std::vector<ResultGroup>& results, const std::string& path,
                      const std::string& command_line,
                      const std::vector<std::pair<std::string, std::string>>& root_attributes) {
  for (const ResultGroup& g : results) {
    if (g.name.empty() || g.name.find('/') != std::string::npos || g.name == ".")
      throw std::invalid_argument("result group name '" + g.name + "' is empty or contains '/'");
    CheckResultShapes(g.result);
  }
  WriteHdf5Atomically(path, [&](const Hdf5Writer& w, hid_t file) {
    w.StringAttribute(file, "format", "cablefit-results");
    w.IntegerAttribute(file, "format_version", 1);
    w.StringAttribute(file, "cablefit_version", kVersion);
    w.StringAttribute(file, "git_commit", kGitCommit);
    w.StringAttribute(file, "command_line", command_line);
    w.StringAttribute(file, "created_utc", UtcTimestamp());
    for (const auto& [key, value] : root_attributes) w.StringAttribute(file, key, value);
    for (const ResultGroup& g : results) {
      Handle group = w.CreateGroup(file, g.name);
      WriteContents(w, group.get(), g.result, command_line);
      for (const ExtraSeries& x : g.extra) {
        // Intermediate groups as needed (the link creation property creates them).
        Handle lcpl(w.Check(H5Pcreate(H5P_LINK_CREATE), "create a link property list"), H5Pclose);
        w.Check(H5Pset_create_intermediate_group(lcpl.get(), 1), "set intermediate group creation");
        hid_t sub = H5Gopen2(group.get(), x.group.c_str(), H5P_DEFAULT);
        if (sub < 0) sub = w.Check(H5Gcreate2(group.get(), x.group.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                                   "create group " + x.group);
        Handle subgroup(sub, H5Gclose);
        w.Series(subgroup.get(), x.name, x.values, x.unit.c_str(), x.description);
      }
    }
  });
}

void WriteTablesHdf5(const std::string& path, const std::vector<std::pair<std::string, std::string>>& root_attributes,
                     const std::vector<TableDataset>& datasets) {
  for (const TableDataset& d : datasets) {
    size_t count = 1;
    for (size_t n : d.dims) count *= n;
    if (d.path.empty() || d.path.front() == '/' || d.path.back() == '/')
      throw std::invalid_argument("dataset path '" + d.path + "' is empty or starts or ends with '/'");
    if (d.strings.empty() && count != d.values.size())
      throw std::invalid_argument("dataset " + d.path + ": " + std::to_string(d.values.size()) + " values for " +
                                  std::to_string(count) + " elements");
  }
  WriteHdf5Atomically(path, [&](const Hdf5Writer& w, hid_t file) {
    for (const auto& [key, value] : root_attributes) w.StringAttribute(file, key, value);
    // No modification times in the objects' headers, so that equal tables give equal bytes.
    Handle lcpl(w.Check(H5Pcreate(H5P_LINK_CREATE), "create a link property list"), H5Pclose);
    w.Check(H5Pset_create_intermediate_group(lcpl.get(), 1), "set intermediate group creation");
    Handle dcpl(w.Check(H5Pcreate(H5P_DATASET_CREATE), "create a dataset property list"), H5Pclose);
    w.Check(H5Pset_obj_track_times(dcpl.get(), 0), "turn off time tracking");
    Handle gcpl(w.Check(H5Pcreate(H5P_GROUP_CREATE), "create a group property list"), H5Pclose);
    w.Check(H5Pset_obj_track_times(gcpl.get(), 0), "turn off time tracking");
    std::set<std::string> groups;
    for (const TableDataset& d : datasets) {
      for (size_t slash = d.path.find('/'); slash != std::string::npos; slash = d.path.find('/', slash + 1)) {
        const std::string group = d.path.substr(0, slash);
        if (!groups.insert(group).second) continue;
        Handle created(w.Check(H5Gcreate2(file, group.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                               "create group " + group),
                       H5Gclose);
      }
      if (d.strings.empty()) {
        const std::vector<hsize_t> dims(d.dims.begin(), d.dims.end());
        w.Dataset(file, d.path, dims, d.values.data(), d.unit.c_str(), d.description, lcpl.get(), dcpl.get());
        continue;
      }
      Handle type(w.VariableStringType(), H5Tclose);
      const hsize_t dims[1] = {d.strings.size()};
      Handle space(w.Check(H5Screate_simple(1, dims, nullptr), "create the dataspace of " + d.path), H5Sclose);
      Handle dataset(w.Check(H5Dcreate2(file, d.path.c_str(), type.get(), space.get(), lcpl.get(), dcpl.get(),
                                        H5P_DEFAULT),
                             "create dataset " + d.path),
                     H5Dclose);
      std::vector<const char*> data;
      for (const std::string& text : d.strings) data.push_back(text.c_str());
      w.Check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write dataset " + d.path);
      w.StringAttribute(dataset.get(), "units", d.unit);
      w.StringAttribute(dataset.get(), "description", d.description);
    }
  });
}

std::vector<std::string> InputSha256Lines(const CaseSpec& spec) {
  std::vector<std::string> lines;
  for (const InputDigest& input : spec.inputs) {
    std::error_code ec;
    const std::filesystem::path absolute = std::filesystem::absolute(input.path, ec);
    lines.push_back(input.sha256 + "  " + (ec ? input.path : absolute.lexically_normal().string()));
  }
  return lines;
}

void WriteResultCsv(const SimulationResult& r, const std::string& path,
                    const std::string& command_line) {
  CheckResultShapes(r);
  // Provenance as comment lines; a newline inside the command line must not end one.
  auto comment = [](const std::string& line) {
    std::string text = "# ";
    for (char c : line) text += (c == '\n' || c == '\r') ? ' ' : c;
    return text + "\n";
  };
  // Always kCsvCommentLines of them, so that a reader can skip a fixed number
  // (numpy.genfromtxt(..., names=True, skip_header=3)): the inputs share one line.
  std::string text = comment(std::string("cablefit ") + kVersion + " (commit " + kGitCommit + ")");
  text += comment("command_line: " + (command_line.empty() ? std::string("(not recorded)") : command_line));
  std::string inputs;
  for (const std::string& line : InputSha256Lines(r.spec)) inputs += (inputs.empty() ? "" : "; ") + line;
  text += comment("inputs (sha256  path): " + (inputs.empty() ? std::string("(none recorded)") : inputs));
  std::vector<const std::vector<double>*> columns;
  for (const Channel& c : kChannels) {
    if (!columns.empty()) text += ',';
    text += CsvColumn(c, r);
    columns.push_back(&(r.*c.values));
  }
  text += '\n';
  text.reserve(text.size() + r.time_s.size() * columns.size() * 25);
  for (size_t i = 0; i < r.time_s.size(); ++i) {
    bool first = true;
    for (const std::vector<double>* column : columns) {
      if (!first) text += ',';
      first = false;
      AppendNumber(&text, (*column)[i]);
    }
    text += '\n';
  }
  WriteFileAtomically(path, std::string_view(text));
}

}  // namespace cablefit
