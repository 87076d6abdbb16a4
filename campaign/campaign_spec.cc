// Reading and checking campaign files (see campaign_spec.h).
#include "campaign/campaign_spec.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "fit/experiment.h"
#include "src/case_file.h"
#include "src/error.h"
#include "src/toml_section.h"

namespace cablefit {
namespace {

namespace fs = std::filesystem;

// A task or campaign name: it becomes part of directory names and HDF5 group names.
void CheckName(const TomlSection& s, std::string_view key, const std::string& name) {
  if (name.size() > 80) s.Fail(key, "is longer than 80 characters");
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      s.Fail(key, "may hold only letters, digits, '_', '-' and '.' (it names directories and HDF5 groups)");
  if (name == "." || name == "..") s.Fail(key, "is not a usable name");
}

// The strings of the non-empty array `key`.
std::vector<std::string> Strings(const TomlSection& s, std::string_view key, const std::string& what) {
  const toml::node* node = s.Node(key);
  if (node == nullptr) s.FailMissing(key);
  const toml::array* list = node->as_array();
  if (list == nullptr || list->empty()) s.Fail(key, "must be a non-empty list of " + what);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::optional<std::string> text = (*list)[i].value<std::string>();
    if (!text || text->empty()) s.FailElement(key, i, "must be a non-empty string (" + what + ")");
    out.push_back(*text);
  }
  return out;
}

// An input file named relative to the campaign file, as an absolute path; it must exist.
std::string InputPath(const TomlSection& s, std::string_view key, std::size_t i, const std::string& relative,
                      const fs::path& directory) {
  const fs::path path = (fs::path(relative).is_absolute() ? fs::path(relative) : directory / relative).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) s.FailElement(key, i, "no such file (paths are relative to the campaign file)");
  return fs::absolute(path).lexically_normal().string();
}

std::vector<std::string> ExperimentPaths(const TomlSection& s, const fs::path& directory, bool read) {
  std::vector<std::string> paths;
  const std::vector<std::string> names = Strings(s, "experiments", "experiment files");
  for (std::size_t i = 0; i < names.size(); ++i) {
    paths.push_back(InputPath(s, "experiments", i, names[i], directory));
    if (!read) continue;
    try {
      ReadExperimentFile(paths.back());
    } catch (const InputError& e) {
      s.FailElement("experiments", i, std::string("does not read: ") + e.what());
    }
  }
  return paths;
}

// The array of tables `name` (absent: none).
std::vector<const toml::table*> Tables(const std::string& file, const toml::table& root, const std::string& name) {
  std::vector<const toml::table*> tables;
  const toml::node* node = root.get(name);
  if (node == nullptr) return tables;
  const toml::array* array = node->as_array();
  if (array == nullptr || !array->is_array_of_tables())
    throw InputError(Position(file, node->source().begin) + ": " + name + " must be an array of tables ([[" + name + "]])");
  for (const toml::node& t : *array) tables.push_back(t.as_table());
  return tables;
}

}  // namespace

std::string CaseTextWithValue(const std::string& case_path, const std::string& key, double value,
                              const std::string& where) {
  toml::table root = ParseToml(ReadInputFile(case_path, "case file"), case_path);
  toml::node* node = root.at_path(key).node();
  if (node == nullptr)
    throw InputError(where + ": key '" + key + "' is not set in its case file " +
                     fs::path(case_path).filename().string() + " (a sweep changes a key the case file sets)");
  if (!AsNumber(*node))
    throw InputError(where + ": key '" + key + "' of its case file is " + TypeName(*node) +
                     ", not a number: it cannot be swept");
  if (node->is_integer() && value == std::floor(value) && std::fabs(value) < 9e15)
    *node->as_integer() = static_cast<int64_t>(value);
  else if (node->is_integer())
    throw InputError(where + ": key '" + key + "' of its case file is an integer; " + FormatDouble(value) +
                     " is not");
  else
    *node->as_floating_point() = value;
  std::ostringstream text;
  text << root << '\n';
  return text.str();
}

CampaignSpec ReadCampaignFile(const std::string& path_in, bool read_inputs) {
  CampaignSpec spec;
  std::error_code ec;
  spec.path = fs::absolute(fs::path(path_in), ec).lexically_normal().string();
  const std::string& file = path_in;
  const toml::table root = ParseToml(ReadInputFile(path_in, "campaign file"), file);
  RejectUnknownTables(file, root, {"campaign", "fit", "predict", "sweep"});
  const fs::path directory = fs::path(spec.path).parent_path();

  const TomlSection c = OpenSection(file, root, "campaign", /*required=*/true,
                                    {"name", "description", "results", "threads_per_task", "memory_per_task_mb",
                                     "minutes_per_task"});
  spec.name = c.RequiredString("name");
  CheckName(c, "name", spec.name);
  spec.description = c.String("description", "");
  if (c.Has("results")) {
    const fs::path results(c.RequiredString("results"));
    spec.results_dir = fs::absolute(results.is_absolute() ? results : directory / results, ec).lexically_normal().string();
  }
  spec.threads_per_task = c.Integer("threads_per_task", 1, 64, 1);
  spec.memory_per_task_mb = c.Integer("memory_per_task_mb", 64, 1 << 20, 2048);
  spec.minutes_per_task = c.Integer("minutes_per_task", 1, 100000, 60);

  std::set<std::string> names;
  auto unique = [&](const TomlSection& s, const std::string& name) {
    CheckName(s, "name", name);
    if (!names.insert(name).second) s.Fail("name", "names a second task group of that name (names must be unique)");
  };

  const std::vector<const toml::table*> fits = Tables(file, root, "fit");
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const TomlSection s(file, "fit[" + std::to_string(i + 1) + "]", fits[i],
                        {"name", "experiments", "free", "starts", "bootstrap", "max_iterations"});
    CampaignFit f;
    f.name = s.RequiredString("name");
    unique(s, f.name);
    f.experiment_paths = ExperimentPaths(s, directory, read_inputs);
    if (s.Has("free")) {
      f.free = Strings(s, "free", "coefficient names (" + CoefficientNameList() + ")");
      std::set<std::string> seen;
      for (std::size_t k = 0; k < f.free.size(); ++k) {
        bool known = false;
        for (const char* name : kCoefficientNames) known = known || f.free[k] == name;
        if (!known) s.FailElement("free", k, "is not a coefficient (one of " + CoefficientNameList() + ")");
        if (!seen.insert(f.free[k]).second) s.FailElement("free", k, "names " + f.free[k] + " twice");
      }
    }
    f.starts = s.Integer("starts", 1, 10000, 1);
    f.bootstrap = s.Integer("bootstrap", 0, 100000, 0);
    f.max_iterations = s.Integer("max_iterations", 1, 10000, 50);
    spec.fits.push_back(f);
  }

  const std::vector<const toml::table*> predictions = Tables(file, root, "predict");
  for (std::size_t i = 0; i < predictions.size(); ++i) {
    const TomlSection s(file, "predict[" + std::to_string(i + 1) + "]", predictions[i], {"name", "fit", "experiments"});
    CampaignPrediction p;
    p.name = s.RequiredString("name");
    unique(s, p.name);
    p.fit = s.RequiredString("fit");
    bool found = false;
    std::string known;
    for (const CampaignFit& f : spec.fits) {
      found = found || f.name == p.fit;
      known += (known.empty() ? "" : ", ") + f.name;
    }
    if (!found) s.Fail("fit", "names no [[fit]] of this campaign (" + (known.empty() ? "it has none" : known) + ")");
    p.experiment_paths = ExperimentPaths(s, directory, read_inputs);
    spec.predictions.push_back(p);
  }

  const std::vector<const toml::table*> sweeps = Tables(file, root, "sweep");
  for (std::size_t i = 0; i < sweeps.size(); ++i) {
    const TomlSection s(file, "sweep[" + std::to_string(i + 1) + "]", sweeps[i], {"name", "case", "key", "values"});
    CampaignSweep w;
    w.name = s.RequiredString("name");
    unique(s, w.name);
    const std::string relative = s.RequiredString("case");
    {
      const fs::path p = (fs::path(relative).is_absolute() ? fs::path(relative) : directory / relative).lexically_normal();
      if (!fs::is_regular_file(p, ec)) s.Fail("case", "no such file (paths are relative to the campaign file)");
      w.case_path = fs::absolute(p).lexically_normal().string();
    }
    w.key = s.RequiredString("key");
    const toml::node* values = s.Node("values");
    if (values == nullptr) s.FailMissing("values");
    if (values->as_array() == nullptr || values->as_array()->empty())
      s.Fail("values", "must be a non-empty list of numbers (the grid)");
    w.values = s.Numbers("values", TomlSection::Range::kFinite);
    for (std::size_t k = 0; k < w.values.size(); ++k) {
      for (std::size_t j = 0; j < k; ++j)
        if (w.values[j] == w.values[k]) s.FailElement("values", k, "repeats an earlier grid value");
      if (!read_inputs) continue;
      std::string where = s.At("key");  // appended: GCC 12's -Wrestrict misfires on a chain of +
      where.append(": sweep[").append(std::to_string(i + 1)).append("] (").append(w.name).append(")");
      const std::string text = CaseTextWithValue(w.case_path, w.key, w.values[k], where);
      try {
        ParseCaseText(text, w.case_path);
      } catch (const InputError& e) {
        s.FailElement("values", k, "the case file refuses " + w.key + " = " + FormatDouble(w.values[k]) + ": " + e.what());
      }
    }
    spec.sweeps.push_back(w);
  }
  if (spec.fits.empty() && spec.sweeps.empty())
    throw InputError(file + ": the campaign has no [[fit]] and no [[sweep]]: nothing to do");
  return spec;
}

}  // namespace cablefit
