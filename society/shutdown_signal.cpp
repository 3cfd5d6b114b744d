#include "society/shutdown_signal.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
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

std::atomic<bool>& StopOnSignal::flag() {
  static std::atomic<bool> f{false};
  return f;
}

std::atomic<int>& StopOnSignal::number() {
  static std::atomic<int> n{0};
  return n;
}

StopOnSignal::StopOnSignal() {
  const sigset_t set = shutdown_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // every thread started after this inherits it
  watcher_ = std::thread([this] {
    const sigset_t wanted = shutdown_set();
    while (!done_.load()) {
      timespec ts{0, 200 * 1000 * 1000};
      const int got = sigtimedwait(&wanted, nullptr, &ts);
      if (got > 0 && !done_.load()) {
        number().store(got);
        flag().store(true);
        return;
      }
    }
  });
}

StopOnSignal::~StopOnSignal() {
  done_.store(true);
  if (watcher_.joinable()) {
    // wake the watcher now rather than at its next 200 ms timeout (every evolver_node command
    // used to take 0.2 s longer to exit): a SIGTERM aimed at that thread alone, which it takes
    // as the end, not as a stop
    pthread_kill(watcher_.native_handle(), SIGTERM);
    watcher_.join();
  }
}

void stop_with_launcher() {
  const char* parent = std::getenv("IHU_PARENT_PID");
  if (parent == nullptr || *parent == '\0') return;
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  // the launcher may have died before the request: then the parent is someone else now
  if (::getppid() != static_cast<pid_t>(std::atol(parent))) ::kill(::getpid(), SIGTERM);
}

}  // namespace ihu
