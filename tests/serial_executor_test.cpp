// The serial executor that runs node logic for Fast DDS listener threads. A listener calls
// run() while holding its reader's lock, and node logic may need that lock (creating a
// DataWriter matches it against every local reader): the bridge deadlocked that way when it
// replaced a writer poisoned by a killed IHU. Here a timed mutex stands in for the reader's
// lock, so a regression fails after two seconds instead of hanging.

#include "dds/serial_executor.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

namespace ihu::dds {
namespace {

using std::chrono::milliseconds;

TEST(SerialExecutorTest, AListenerHoldingItsReaderLockNeverWaitsForTheMainLoop) {
  SerialExecutor executor;
  std::timed_mutex reader_lock;  // the Fast DDS reader's lock
  std::promise<void> holding;
  std::atomic<bool> delivered{false};
  // a listener thread: takes its reader's lock, then hands a sample to the executor
  std::thread listener([&] {
    std::lock_guard<std::timed_mutex> lock(reader_lock);
    holding.set_value();
    std::this_thread::sleep_for(milliseconds(50));  // the main loop is in `done` by now
    executor.run(1, [&] { delivered = true; });
  });
  holding.get_future().wait();
  // the main loop: its step needs the reader's lock (it creates a writer)
  bool got_lock = false;
  const bool held = executor.wait_until(
      [&] {
        std::unique_lock<std::timed_mutex> lock(reader_lock, std::defer_lock);
        // until a system_clock time: GCC 12 waits for a steady_clock one with
        // pthread_mutex_clocklock, which ThreadSanitizer does not see (it then reports the
        // unlock as one of an unlocked mutex); pthread_mutex_timedlock it sees
        got_lock = lock.try_lock_until(std::chrono::system_clock::now() + milliseconds(2000));
        return true;
      },
      milliseconds(0));
  listener.join();
  EXPECT_TRUE(held);
  EXPECT_TRUE(got_lock) << "the listener waited for the main loop while holding its reader's lock";
  EXPECT_TRUE(delivered) << "the sample queued during the main loop's step was not run";
}

TEST(SerialExecutorTest, TasksFromManyThreadsRunOneAtATimeInTheirOrder) {
  SerialExecutor executor;
  constexpr int kThreads = 4, kTasks = 2000;
  std::atomic<int> running{0}, overlaps{0};
  std::vector<std::vector<int>> seen(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kTasks; ++i) {
        executor.run(1, [&, t, i] {
          if (running.fetch_add(1) != 0) ++overlaps;
          seen[t].push_back(i);  // unguarded: the executor is the guard
          running.fetch_sub(1);
        });
      }
    });
  }
  // the main loop polls meanwhile, as the nodes' main loops do
  int polls = 0;
  executor.wait_until(
      [&] {
        if (running.load() != 0) ++overlaps;
        ++polls;
        std::size_t n = 0;
        for (const auto& s : seen) n += s.size();
        return n == static_cast<std::size_t>(kThreads) * kTasks;
      },
      milliseconds(20000));
  for (auto& th : threads) th.join();
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_GT(polls, 0);
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(seen[t].size(), static_cast<std::size_t>(kTasks));
    for (int i = 0; i < kTasks; ++i) ASSERT_EQ(seen[t][i], i) << "thread " << t;
  }
}

TEST(SerialExecutorTest, AClosedOwnerHasNoTaskRunAndAFailingTaskLeavesTheQueueRunning) {
  SerialExecutor executor;
  int ran = 0;
  executor.close(7);
  executor.run(7, [&] { ++ran; });
  executor.run(8, [] { throw std::runtime_error("a bad sample"); });
  executor.run(8, [&] { ran += 10; });
  EXPECT_EQ(ran, 10);
  EXPECT_FALSE(executor.wait_until([] { return false; }, milliseconds(20)));
}

}  // namespace
}  // namespace ihu::dds
