#include "society/shutdown_signal.hpp"

#include <csignal>
#include <ctime>

namespace ihu {
namespace {

sigset_t shutdown_set() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  const sigset_t set = shutdown_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

bool ShutdownSignal::wait_for(std::chrono::milliseconds timeout) {
  if (received_) return true;
  const sigset_t set = shutdown_set();
  timespec ts;
  ts.tv_sec = static_cast<time_t>(timeout.count() / 1000);
  ts.tv_nsec = static_cast<long>((timeout.count() % 1000) * 1000000);
  if (sigtimedwait(&set, nullptr, &ts) > 0) received_ = true;
  return received_;
}

}  // namespace ihu
