// Running the cablefit binary from a test: fork + execv (no shell, so arguments need no
// quoting), stdout and stderr captured to files, a wall-clock limit after which the child
// is killed (a hang is a test failure, not a stuck test), and the way it ended: an exit
// code or the signal that ended it. A Process can be signalled while it runs. Also the
// binary's and the source tree's paths, and a scratch directory removed afterwards.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace cablefit::testing_support {

// From the test build's compile definitions (tests/CMakeLists.txt).
inline std::filesystem::path SourceDir() { return CABLEFIT_SOURCE_DIR; }
inline std::string CablefitBinary() { return CABLEFIT_BINARY_DIR "/apps/cablefit"; }

// A fresh directory under $TMPDIR, removed with everything in it at destruction.
class ScratchDirectory {
 public:
  explicit ScratchDirectory(const std::string& prefix) {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + ".XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error(std::strerror(errno));
    path_ = pattern;
  }
  ~ScratchDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct ProcessResult {
  int exit_code = -1;     // -1 unless it exited
  int signal = 0;         // the signal that ended it, 0 if it exited
  bool timed_out = false; // killed by Wait() after the limit
  std::string out, err;
};

inline std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Process {
 public:
  // Starts program with args (argv[0] is program) in directory cwd; its output goes to
  // cwd/.stdout.<n> and cwd/.stderr.<n>, removed by Wait().
  Process(const std::string& program, const std::vector<std::string>& args,
          const std::filesystem::path& cwd) {
    const std::string n = std::to_string(Counter());
    out_path_ = cwd / (".stdout." + n);
    err_path_ = cwd / (".stderr." + n);
    std::vector<std::string> argv_strings = {program};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_strings) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string out = out_path_.string(), err = err_path_.string(), dir = cwd.string();
    pid_ = ::fork();
    if (pid_ == 0) {  // child: only async-signal-safe calls until exec
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0 || ::chdir(dir.c_str()) != 0)
        ::_exit(127);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }

  pid_t pid() const { return pid_; }
  // False once the child has ended (it is not reaped: Wait() still reports how).
  bool Running() const {
    siginfo_t info{};
    return ::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
           info.si_pid == 0;
  }
  // Waits until predicate() holds or the child ends or limit_s passes; returns predicate().
  template <typename Predicate>
  bool WaitUntil(Predicate predicate, double limit_s) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
    while (!predicate() && Running() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    return predicate();
  }
  bool started() const { return pid_ > 0; }
  void Signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);  // never kill(-1, ...): that is every process we own
  }
  // The child's stderr so far (for tests that wait for a line before signalling).
  std::string StderrSoFar() const { return ReadWholeFile(err_path_); }
  std::string StdoutSoFar() const { return ReadWholeFile(out_path_); }

  // Waits at most limit_s; kills the child (SIGKILL) if it is still running then.
  ProcessResult Wait(double limit_s) {
    ProcessResult r;
    if (pid_ <= 0) return r;  // fork failed
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
    while (true) {
      const pid_t done = ::waitpid(pid_, &status, WNOHANG);
      if (done == pid_) break;
      if (done < 0) return r;
      if (std::chrono::steady_clock::now() > deadline) {
        r.timed_out = true;
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    reaped_ = true;
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = ReadWholeFile(out_path_);
    r.err = ReadWholeFile(err_path_);
    std::error_code ec;
    std::filesystem::remove(out_path_, ec);
    std::filesystem::remove(err_path_, ec);
    return r;
  }

 private:
  static int Counter() {
    static int n = 0;
    return n++;
  }

  std::filesystem::path out_path_, err_path_;
  pid_t pid_ = -1;
  bool reaped_ = false;
};

inline ProcessResult RunProcess(const std::string& program, const std::vector<std::string>& args,
                                const std::filesystem::path& cwd, double limit_s) {
  Process p(program, args, cwd);
  if (!p.started()) return ProcessResult{};
  return p.Wait(limit_s);
}

}  // namespace cablefit::testing_support
