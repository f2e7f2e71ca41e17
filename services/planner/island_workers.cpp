#include "island_workers.hpp"

namespace uavplan::planner {

IslandWorkers::IslandWorkers(std::size_t max_threads, std::size_t max_queued)
    : max_threads_(max_threads < 1 ? 1 : max_threads), max_queued_(max_queued) {}

IslandWorkers::~IslandWorkers() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

bool IslandWorkers::submit(std::function<void()> island) {
  std::lock_guard lock(mutex_);
  // Threads idle or starting take queued work without a new thread; once each has its item, start one or queue.
  const std::size_t takers = idle_ + starting_;
  if (queue_.size() >= takers) {
    if (threads_.size() < max_threads_) {
      threads_.emplace_back([this] { work(); });
      ++starting_;
    } else if (queue_.size() - takers >= max_queued_) {
      return false;
    }
  }
  queue_.push_back(std::move(island));
  wake_.notify_one();
  return true;
}

std::size_t IslandWorkers::threads() const {
  std::lock_guard lock(mutex_);
  return threads_.size();
}

void IslandWorkers::work() {
  std::unique_lock lock(mutex_);
  --starting_;
  for (;;) {
    ++idle_;
    wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    --idle_;
    if (stopping_) return;
    auto island = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    island();
    lock.lock();
  }
}

}  // namespace uavplan::planner
