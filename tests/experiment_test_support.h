// Helpers shared by the tests of the experiment-file and history-CSV readers
// (experiment_test, history_csv_test, experiment_errors_test): scratch files under the
// test temp dir, text replacement, a small valid tension CSV and the options that read it.
// In namespace cablefit itself, so that the tests call them as they did their own.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>

#include "fit/history_csv.h"

namespace cablefit {

inline const std::string kSourceDir = CABLEFIT_SOURCE_DIR;
inline constexpr double kLbf_N = 4.4482216152605;

inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A fresh directory under the test temp dir.
inline std::filesystem::path ScratchDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("cablefit_experiment_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

inline constexpr char kPlainCsv[] =
    "time_s,top_tension_N\n"
    "0.1,4.38\n"
    "0.2,4.37\n"
    "0.35,4.3\n";

inline HistoryCsvOptions TensionColumn(const std::string& column = "top_tension_N") {
  HistoryCsvOptions options;
  options.value_column = column;
  options.value_dimension = Dimension::kForce;
  return options;
}

}  // namespace cablefit
