#pragma once
// The threads a pool member runs its islands on: started when first needed
// and kept, at most a fixed number, with a bounded queue behind them.
//
// Why: a thread per island per assignment let any writer of assignments
// (a replay, a second estimator, a forged sample) start threads without
// bound; the estimator admits no more islands than a member offers, so in
// service the threads stay at that and the queue holds only overlaps.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace uavplan::planner {

class IslandWorkers {
 public:
  /// At most `max_threads` threads run islands at once; at most `max_queued`
  /// wait for one (what the estimator admits fits in the threads: the queue
  /// only takes the overlap of one request ending as the next begins).
  IslandWorkers(std::size_t max_threads, std::size_t max_queued);
  ~IslandWorkers();  // drops what is still queued, waits for what runs
  IslandWorkers(const IslandWorkers&) = delete;
  IslandWorkers& operator=(const IslandWorkers&) = delete;

  /// False (and nothing done) when the queue is full.
  bool submit(std::function<void()> island);
  std::size_t threads() const;

 private:
  void work();

  const std::size_t max_threads_;
  const std::size_t max_queued_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  std::vector<std::thread> threads_;
  std::size_t idle_ = 0;      // waiting for work
  std::size_t starting_ = 0;  // started, not yet waiting: each will take one queued island
  bool stopping_ = false;
};

}  // namespace uavplan::planner
