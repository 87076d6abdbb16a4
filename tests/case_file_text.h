// Case-file text for the reader tests (case_file_test, case_file_errors_test): a minimal
// valid case to edit into bad ones, the edits, and scratch files.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace cablefit::case_file_text {

inline const std::string kSourceDir = CABLEFIT_SOURCE_DIR;

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A fresh directory under the test temp dir.
inline std::filesystem::path ScratchDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("cablefit_case_file_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// ---------------------------------------------------------------------------------------
// A minimal valid case, edited into bad ones.

inline constexpr char kBase[] = R"([case]
name = "base"

[cable]
diameter_m = 0.00404
mass_per_length_kg_m = 0.0137
EA_N = 9.0
Cn = 1.35
Ct = 0.0
Cm = 1.0

[sphere]
diameter_m = 0.0508
weight_in_water_N = 4.369374
CD = 0.5
CLm = 0.5

[winch]
initial_length_m = 1.52
kind = "ramp"
speed_m_s = 0.61
rise_time_s = 0.7

[numerics]
duration_s = 5.0
)";

inline constexpr char kSphereTable[] = R"([sphere]
diameter_m = 0.0508
weight_in_water_N = 4.369374
CD = 0.5
CLm = 0.5
)";

inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Inserts `line` just after the header `[table]`, appending the table if absent.
inline std::string AddLine(std::string text, const std::string& table, const std::string& line) {
  const std::string header = "[" + table + "]\n";
  const std::size_t at = text.find(header);
  if (at == std::string::npos) return text + "\n" + header + line + "\n";
  return text.insert(at + header.size(), line + "\n");
}

// 1-based line of the first occurrence of `marker`.
inline int LineOf(const std::string& text, const std::string& marker) {
  const std::size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << marker;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

}  // namespace cablefit::case_file_text
