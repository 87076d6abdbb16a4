// Atomic replacement of output files (see atomic_file.h): temporary in the same
// directory, fsync, rename(2), fsync of the directory; the temporary is removed on error.
#include "src/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace cablefit {
namespace {

std::string Quoted(const std::string& s) {
  return "'" + s + "'";
}

[[noreturn]] void ThrowIo(const std::string& path, const std::string& what, int error) {
  std::string message = "cannot write " + Quoted(path);
  if (!what.empty()) message += ": " + what;
  if (error != 0) message += ": " + std::string(std::strerror(error));
  throw IoError(message);
}

// The directory that holds path ("." for a bare file name).
std::string DirectoryOf(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

void FsyncPath(const std::string& final_path, const std::string& path, int flags,
               const char* what) {
  int fd;
  do {
    fd = ::open(path.c_str(), flags | O_CLOEXEC);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) ThrowIo(final_path, std::string(what) + " " + Quoted(path), errno);
  if (::fsync(fd) != 0 && errno != EINVAL) {  // EINVAL: a file system without fsync
    const int error = errno;
    ::close(fd);
    ThrowIo(final_path, std::string("fsync of ") + what + " " + Quoted(path), error);
  }
  if (::close(fd) != 0) {
    ThrowIo(final_path, std::string("close of ") + what + " " + Quoted(path), errno);
  }
}

}  // namespace

std::string TemporaryPathFor(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

void CheckOutputPath(const std::string& path) {
  if (path.empty()) throw IoError("cannot write '': empty output path");
  if (path.back() == '/') ThrowIo(path, "", EISDIR);
  const std::string directory = DirectoryOf(path);
  struct stat st;
  if (::stat(directory.c_str(), &st) != 0) {
    ThrowIo(path, "directory " + Quoted(directory), errno);
  }
  if (!S_ISDIR(st.st_mode)) ThrowIo(path, Quoted(directory), ENOTDIR);
  if (::access(directory.c_str(), W_OK | X_OK) != 0) {
    ThrowIo(path, "directory " + Quoted(directory), errno);
  }
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) ThrowIo(path, "", EISDIR);
}

void CheckOutputDirectory(const std::string& dir) {
  if (dir.empty()) throw IoError("cannot write into '': empty output directory");
  std::filesystem::path existing = std::filesystem::path(dir).lexically_normal();
  std::error_code ec;
  while (!std::filesystem::exists(existing, ec)) {  // the part that would be created
    if (!existing.has_parent_path() || existing.parent_path() == existing) {
      existing = ".";
      break;
    }
    existing = existing.parent_path();
  }
  const std::string shown = existing.string();
  struct stat st;
  if (::stat(shown.c_str(), &st) != 0) ThrowIo(dir, "directory " + Quoted(shown), errno);
  if (!S_ISDIR(st.st_mode)) ThrowIo(dir, Quoted(shown), ENOTDIR);
  if (::access(shown.c_str(), W_OK | X_OK) != 0) ThrowIo(dir, "directory " + Quoted(shown), errno);
}

void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temporary_path)>& write) {
  CheckOutputPath(path);
  const std::string temporary = TemporaryPathFor(path);
  // A leftover of a crashed process that had our pid: it is no one's file any more.
  ::unlink(temporary.c_str());
  try {
    write(temporary);
    FsyncPath(path, temporary, O_RDONLY, "temporary");
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
      ThrowIo(path, "rename from " + Quoted(temporary), errno);
    }
  } catch (...) {
    ::unlink(temporary.c_str());
    throw;
  }
  // The new name must be durable too. (The file is already in place if this fails.)
  FsyncPath(path, DirectoryOf(path), O_RDONLY | O_DIRECTORY, "directory");
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  WriteFileAtomically(path, [&path, contents](const std::string& temporary) {
    int fd;
    do {
      fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    } while (fd < 0 && errno == EINTR);
    if (fd < 0) ThrowIo(path, "temporary " + Quoted(temporary), errno);
    std::string_view rest = contents;
    while (!rest.empty()) {
      const ssize_t n = ::write(fd, rest.data(), rest.size());
      if (n < 0) {
        if (errno == EINTR) continue;
        const int error = errno;
        ::close(fd);
        ThrowIo(path, "writing temporary " + Quoted(temporary), error);
      }
      rest.remove_prefix(static_cast<size_t>(n));
    }
    if (::close(fd) != 0) ThrowIo(path, "closing temporary " + Quoted(temporary), errno);
  });
}

}  // namespace cablefit
