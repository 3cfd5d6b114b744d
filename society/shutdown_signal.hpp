#pragma once
// SIGINT / SIGTERM as an event a main loop waits on. Construct it first in main(), before
// any thread starts, so every thread inherits the blocked mask and only sigtimedwait sees
// the signals.

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace ihu {

class ShutdownSignal {
 public:
  ShutdownSignal();
  // True once SIGINT or SIGTERM arrived (waits at most `timeout` for one).
  bool wait_for(std::chrono::milliseconds timeout);
  bool received() const { return received_; }

 private:
  bool received_ = false;
};

// For a program whose work is a long computation rather than a loop that waits (the
// evolver): construct it first in main(); a thread of its own waits for SIGINT / SIGTERM and
// raises a flag that the work checks where it can stop (Farm::run, every 200 ms) by throwing
// Stopped, so that everything unwinds: DDS participants are deleted (their shared-memory files
// with them) and the run keeps its last checkpoint.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  // Whether a signal asked the program to stop (false when no StopOnSignal exists).
  static bool requested() { return flag().load(); }
  // The signal that asked (SIGINT or SIGTERM), 0 before one.
  static int signal_number() { return number().load(); }

 private:
  static std::atomic<bool>& flag();
  static std::atomic<int>& number();
  std::atomic<bool> done_{false};
  std::thread watcher_;
};

// Thrown where work stops because StopOnSignal::requested().
class Stopped : public std::runtime_error {
 public:
  Stopped() : std::runtime_error("stopped by a signal") {}
};

// A launcher's child stops with its launcher (issue 19, item 4): launch_scripts/lib.sh starts
// every process with IHU_PARENT_PID=<the launcher's pid>, and the child asks the kernel for a
// SIGTERM when its parent dies (PR_SET_PDEATHSIG), even by SIGKILL, so it stops in order (its
// ShutdownSignal or StopOnSignal) instead of evolving on as an orphan. A parent already gone
// when this is called gets the SIGTERM at once. Call it right after the ShutdownSignal or
// StopOnSignal; without IHU_PARENT_PID (a process started by hand) it does nothing.
void stop_with_launcher();

// The exit code of a program stopped by signal `number`: 128 + number, as shells report it.
inline int stopped_exit_code(int number) { return 128 + number; }

}  // namespace ihu
