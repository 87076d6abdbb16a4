// The stop handler for Ctrl-C and SIGTERM (see interrupt.h).
#include "apps/interrupt.h"

#include <unistd.h>

#include <cerrno>

namespace cablefit::app {

std::atomic<bool> g_stop_requested{false};
namespace {
std::atomic<int> g_stop_signal{0};  // the signal that asked, for the exit code 128 + signal
}  // namespace
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free flags");

extern "C" void RequestStop(int signal_number) {
  const int saved_errno = errno;  // write(2) may change it under the interrupted code
  g_stop_signal.store(signal_number);
  g_stop_requested.store(true);
  constexpr char kMessage[] =
      "\ncablefit: interrupted: stopping after this iteration (Ctrl-C again to abort)\n";
  [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
  errno = saved_errno;
}

int InterruptedExitCode() { return 128 + g_stop_signal.load(); }

namespace {

void Install(int signal_number, struct sigaction* previous) {
  ::sigaction(signal_number, nullptr, previous);
  if (previous->sa_handler == SIG_IGN) return;
  struct sigaction action {};
  action.sa_handler = RequestStop;
  sigemptyset(&action.sa_mask);
  // The second signal takes the default action; a write to a full pipe is resumed, not
  // failed with EINTR (which would leave std::cout bad and lose the summary).
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  ::sigaction(signal_number, &action, nullptr);
}

}  // namespace

StopOnInterrupt::StopOnInterrupt() {
  Install(SIGINT, &previous_int_);
  Install(SIGTERM, &previous_term_);
}

StopOnInterrupt::~StopOnInterrupt() {
  ::sigaction(SIGINT, &previous_int_, nullptr);
  ::sigaction(SIGTERM, &previous_term_, nullptr);
}

}  // namespace cablefit::app
