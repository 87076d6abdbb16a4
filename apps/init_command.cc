// cablefit init KIND --out DIR: copies the template of a kind of test (data/templates/KIND:
// a commented case file, an experiment file and its example record, made by
// scripts/make-template-data.py) into DIR, where they simulate, check and fit as they
// stand. Runs in the light `cablefit` (no Ceres).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <iostream>
#include <string>
#include <vector>

#include "apps/command_line.h"
#include "apps/commands.h"
#include "src/atomic_file.h"
#include "src/error.h"

namespace cablefit::app {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Kinds(const fs::path& templates) {
  std::vector<std::string> kinds;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(templates, ec))
    if (e.is_directory()) kinds.push_back(e.path().filename().string());
  std::sort(kinds.begin(), kinds.end());
  return kinds;
}

}  // namespace

void RunInit(const InitOptions& options, const std::string&) {
  const fs::path templates = fs::path(options.templates_dir);
  const std::vector<std::string> kinds = Kinds(templates);
  std::string list;
  for (const std::string& k : kinds) list += (list.empty() ? "" : ", ") + k;
  if (kinds.empty()) throw InputError(templates.string() + ": no templates here (is the data directory installed?)");
  if (std::find(kinds.begin(), kinds.end(), options.kind) == kinds.end())
    throw UsageError("init: unknown kind of test '" + options.kind + "' (one of " + list + ")");
  const fs::path from = templates / options.kind, to = options.out_dir;
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(from))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::error_code ec;
  for (const fs::path& f : files)
    if (fs::exists(to / f.filename(), ec))
      throw IoError("init: " + (to / f.filename()).string() + " exists; not overwritten (choose another --out)");
  CheckOutputDirectory(to.string());
  fs::create_directories(to);
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    WriteFileAtomically((to / f.filename()).string(), text);
    std::cout << "wrote " << (to / f.filename()).string() << "\n";
  }
  const std::string d = to.string();
  std::cout << "a " << options.kind << " test that simulates and fits as it stands; replace the values marked YOURS\n"
            << "and the CSV with your test's, then:\n"
            << "  cablefit simulate " << d << "/case.toml --csv " << d << "/simulated.csv\n"
            << "  cablefit check " << d << "/experiment.toml\n"
            << "  cablefit fit " << d << "/experiment.toml --out " << d << "/fit\n"
            << "  cablefit report " << d << "/fit --out " << d << "/report\n"
            << "(docs/tutorial.md walks through the steps)\n";
}

}  // namespace cablefit::app
