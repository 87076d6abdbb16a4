// Ctrl-C during a fit: the first SIGINT (or SIGTERM) asks the fit to stop after the
// iteration under way and write the best parameters so far, marked as interrupted; the
// handler then restores the default action, so a second Ctrl-C ends the process at once
// (the outputs are written atomically, so that leaves no partial file either).
#pragma once

#include <signal.h>

#include <atomic>

namespace cablefit::app {

// Set by the handler; a fit polls it (FitSettings::stop_requested).
extern std::atomic<bool> g_stop_requested;

// 128 + the signal (130 for SIGINT, 143 for SIGTERM), the shells' convention.
int InterruptedExitCode();

// Installs the stop handler for SIGINT and SIGTERM while it lives, except for a signal the
// process was started with ignored (nohup, a background job): that one stays ignored.
class StopOnInterrupt {
 public:
  StopOnInterrupt();
  ~StopOnInterrupt();
  StopOnInterrupt(const StopOnInterrupt&) = delete;
  StopOnInterrupt& operator=(const StopOnInterrupt&) = delete;

 private:
  struct sigaction previous_int_ {}, previous_term_ {};
};

}  // namespace cablefit::app
