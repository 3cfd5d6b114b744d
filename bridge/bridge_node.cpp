#include "bridge/bridge_node.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <iostream>
#include <stdexcept>

namespace ihu {

void set_fifo_priority(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error != 0) {
    throw std::runtime_error("--rt-priority " + std::to_string(priority) + ": cannot set SCHED_FIFO: " + std::strerror(error));
  }
}

void configure_safety(BridgeDriver& driver, const schema::Safety& safety, const std::string& name) {
  driver.set_safety({safety.watchdog_hold_ticks(), safety.watchdog_torque_off_ticks()});
  driver.set_event_log([name](const std::string& event) { std::cout << name << ": safety: " << event << std::endl; });
}

bool run_bridge_node(dds::DdsFabric& fabric, BridgeDriver& driver, ShutdownSignal& shutdown,
                     const std::string& name, std::size_t ihus, const std::function<std::string()>& summary,
                     std::chrono::milliseconds join_limit) {
  const bool real_time = driver.real_time();
  const auto started = std::chrono::steady_clock::now();
  bool announced = false;
  uint64_t lost = 0, replaced = 0;
  bool running = false;
  while (!shutdown.wait_for(std::chrono::milliseconds(real_time ? 0 : 10))) {
    if (real_time) {
      // sleep until the next frame or deadline, or until a sample moves it earlier
      std::chrono::steady_clock::time_point wake;
      fabric.spin_until([&] { wake = driver.next_wakeup(); return true; }, std::chrono::milliseconds(0));
      fabric.spin_until([&] { return std::chrono::steady_clock::now() >= wake || driver.next_wakeup() < wake; }, wake);
    }
    fabric.spin_until(
        [&] {
          driver.on_idle(std::chrono::steady_clock::now());
          if (real_time && driver.running() != running) {
            // real-time episodes take seconds: say when each begins and ends
            running = driver.running();
            std::cout << name << ": real-time episode " << (running ? "began" : "ended") << " ("
                      << driver.episodes() << " done)" << std::endl;
          }
          if (driver.lost_episodes() != lost) {
            lost = driver.lost_episodes();
            std::cout << name << ": " << driver.last_loss() << std::endl;
          }
          if (driver.replaced_episodes() != replaced) {
            replaced = driver.replaced_episodes();
            std::cout << name << ": the episode in hand was replaced by a newer request (" << replaced
                      << " so far)" << std::endl;
          }
          return true;
        },
        std::chrono::milliseconds(0));
    if (!announced && fabric.spin_until([&] { return driver.complete(); }, std::chrono::milliseconds(0))) {
      announced = true;
      std::cout << name << ": all " << ihus << " IHUs up" << std::endl;
    }
    if (!announced && join_limit.count() > 0 && std::chrono::steady_clock::now() - started > join_limit) {
      std::cout << name << ": not every one of the " << ihus << " IHUs heard within " << join_limit.count() / 1000
                << " s (a DDS-Security handshake left unfinished); stopping, to be started again" << std::endl;
      return false;
    }
  }
  fabric.spin_until(
      [&] {
        std::cout << name << ": " << driver.episodes() << " episodes, " << driver.ignored_samples()
                  << " samples ignored, " << driver.resent_frames() << " stalled frames re-sent, "
                  << driver.lost_episodes() << " episodes lost, " << driver.replaced_episodes() << " replaced"
                  << (summary ? ", " + summary() : "") << std::endl;
        return true;
      },
      std::chrono::milliseconds(0));
  return true;
}

}  // namespace ihu
