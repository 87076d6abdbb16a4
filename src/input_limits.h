// Size limits on input files, checked before a file is read. Case and experiment files
// are a few kB and a digitized tank history a few hundred kB; a file far beyond that is a
// wrong file (a log, an image, /dev/zero) or one that would take minutes and gigabytes to
// fit. Refusing it with its size is better than parsing it whole (docs/bad-inputs.md).
#pragma once

#include <cstdint>

namespace cablefit {

// Case and experiment files (TOML). Long schedules belong in a CSV table.
inline constexpr std::uintmax_t kMaxTomlFileBytes = std::uintmax_t{4} << 20;

// Measured histories and schedule tables (CSV): ~2 million rows of two 15-digit numbers.
inline constexpr std::uintmax_t kMaxCsvFileBytes = std::uintmax_t{64} << 20;

}  // namespace cablefit
