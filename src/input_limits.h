// Size limits on input files, checked before a file is read. Case and experiment files
// are a few kB and a digitized tank history a few hundred kB; a file far beyond that is a
// wrong file (a log, an image, /dev/zero) or one that would take minutes and gigabytes to
// fit. Refusing it with its size is better than parsing it whole (docs/bad-inputs.md).
#pragma once

#include <cstdint>
#include <filesystem>

namespace cablefit {

// Case and experiment files (TOML). Long schedules belong in a CSV table.
inline constexpr std::uintmax_t kMaxTomlFileBytes = std::uintmax_t{4} << 20;

// Measured histories and schedule tables (CSV): ~2 million rows of two 15-digit numbers.
inline constexpr std::uintmax_t kMaxCsvFileBytes = std::uintmax_t{64} << 20;

// What stands in the way of reading an input file, checked in one place for every reader
// (each words its own message): absent, a directory, or over its size limit (`bytes` then
// holds the size; a file whose size cannot be taken, a device, is read up to the limit).
enum class FileProblem { kNone, kMissing, kDirectory, kTooLarge };
struct FileCheck {
  FileProblem problem = FileProblem::kNone;
  std::uintmax_t bytes = 0;
};

inline FileCheck CheckInputFile(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) return {FileProblem::kMissing, 0};
  if (std::filesystem::is_directory(status)) return {FileProblem::kDirectory, 0};
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > max_bytes) return {FileProblem::kTooLarge, bytes};
  return {FileProblem::kNone, ec ? 0 : bytes};  // bytes 0: no size to be had (a device, a pipe)
}

}  // namespace cablefit
