#pragma once
// Runs tasks one at a time on whichever thread hands one in (a DDS listener thread, usually):
// the first caller drains the queue, later or re-entrant callers only enqueue. No extra thread
// and no hand-off on the hot path, yet node logic never runs concurrently or re-entrantly.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <set>

namespace ihu::dds {

class SerialExecutor {
 public:
  // Runs `task` (tagged with the owner `id`) now or after the ones queued before it.
  void run(uint64_t id, std::function<void()> task);
  // Drops queued tasks of `id` and refuses new ones; waits for a running task to end.
  // Never call it from inside a task.
  void close(uint64_t id);
  // Waits until `done()` holds (evaluated between tasks) or the timeout passes.
  bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout);

 private:
  struct Item {
    uint64_t id;
    std::function<void()> task;
  };
  std::mutex queue_mutex_;
  std::condition_variable progressed_;
  std::deque<Item> queue_;
  std::set<uint64_t> closed_;
  bool draining_ = false;
  uint64_t completed_ = 0;
  std::mutex run_mutex_;  // held while a task runs
};

}  // namespace ihu::dds
