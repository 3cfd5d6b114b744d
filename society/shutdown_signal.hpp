#pragma once
// SIGINT / SIGTERM as an event a main loop waits on. Construct it first in main(), before
// any thread starts, so every thread inherits the blocked mask and only sigtimedwait sees
// the signals.

#include <chrono>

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

}  // namespace ihu
