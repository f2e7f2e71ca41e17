#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>

#include "island_workers.hpp"

namespace uavplan::planner {
namespace {

// Islands that wait until the test lets them go.
struct Gate {
  std::mutex mutex;
  std::condition_variable cv;
  bool open = false;
  void wait() {
    std::unique_lock lock(mutex);
    cv.wait(lock, [&] { return open; });
  }
  void release() {
    {
      std::lock_guard lock(mutex);
      open = true;
    }
    cv.notify_all();
  }
};

TEST(IslandWorkers, ReusesItsThreadsForOneIslandAfterAnother) {
  IslandWorkers workers(4, 4);
  std::atomic<int> ran{0};
  for (int i = 0; i < 200; ++i) {
    ASSERT_TRUE(workers.submit([&] { ++ran; }));
    while (ran.load() <= i) std::this_thread::yield();
  }
  EXPECT_EQ(ran.load(), 200);
  EXPECT_LE(workers.threads(), 2u);  // one at a time needs one thread (two if one was still going idle)
}

TEST(IslandWorkers, BoundsThreadsAndQueueAndRunsWhatItTook) {
  Gate gate;
  std::atomic<int> ran{0};
  {
    IslandWorkers workers(2, 3);
    int taken = 0;
    for (int i = 0; i < 20; ++i)
      taken += workers.submit([&] {
        gate.wait();
        ++ran;
      });
    EXPECT_EQ(taken, 5);  // two running, three waiting, the rest refused
    EXPECT_EQ(workers.threads(), 2u);
    gate.release();
    while (ran.load() < 5) std::this_thread::yield();
  }
  EXPECT_EQ(ran.load(), 5);
}

TEST(IslandWorkers, StopsWithIslandsStillQueuedAndWaitsForTheRunningOne) {
  std::atomic<bool> started{false}, finished{false};
  std::atomic<int> queued_ran{0};
  {
    IslandWorkers workers(1, 4);
    ASSERT_TRUE(workers.submit([&] {
      started = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      finished = true;
    }));
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(workers.submit([&] { ++queued_ran; }));
    while (!started) std::this_thread::yield();
  }  // the queued are dropped (or run, if the thread got to them first); the running one ends first
  EXPECT_TRUE(finished.load());
  EXPECT_LE(queued_ran.load(), 4);
}

}  // namespace
}  // namespace uavplan::planner
