// Atomic replacement of output files: a file is produced under a temporary name in the
// same directory ("NAME.tmp.<pid>"), flushed to disk with fsync, and renamed over NAME.
// rename(2) within one file system is atomic, so a reader (or a later run) sees either
// the old complete file or the new complete file, never a partial one: an interrupted or
// failed run leaves an existing NAME untouched. On any error the temporary is removed.
//
// Failures of the file system (missing directory, no permission, target is a directory,
// disk full) are IoError, whose message names the path and gives strerror(errno).
#pragma once

#include "src/error.h"

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cablefit {

// An output file could not be written. The command line maps it to kExitIo.

// The temporary name used for path: "path.tmp.<pid>".
std::string TemporaryPathFor(const std::string& path);

// Throws IoError unless a file could be created at path: its directory exists, is a
// directory and is writable, and path itself is not a directory. Cheap; the command line
// calls it before a long simulation so that a typo in --out fails at once.
void CheckOutputPath(const std::string& path);

// Throws IoError unless `dir` is a writable directory or could be created as one (its
// nearest existing ancestor is a writable directory). Creates nothing: `fit`, `report` and
// `validate` call it before their work, so that a bad --out fails at once.
void CheckOutputDirectory(const std::string& dir);

// Calls write(temporary_path), which must create and completely write that file (and
// close it); then fsyncs it, renames it over path and fsyncs the directory. If write
// throws, or any step fails, the temporary is removed and the exception propagates
// (file-system failures as IoError). write may use any API that takes a file name
// (HDF5, std::ofstream, ...).
void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temporary_path)>& write);

// Writes contents to path atomically with write(2) on the temporary.
void WriteFileAtomically(const std::string& path, std::string_view contents);

}  // namespace cablefit
