#pragma once
// Request and job ids a service has seen, each until a replay of it would be
// stale anyway: each request answered (or run) once.
//
// Why its own memory pool: these entries outlive the request that made them
// by a minute or more, and allocated among each request's short-lived buffers
// they pinned the heap between them (the planner grew 2 kB a plan until the
// first ids expired; flat with the pool). Why a capacity: a flood of ids must
// not grow a service without bound; past it the entry nearest its expiry goes.
#include <chrono>
#include <cstddef>
#include <map>
#include <memory_resource>
#include <string>
#include <string_view>

namespace uavplan::dds {

class RecentIds {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RecentIds(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  bool contains(std::string_view id) const { return until_.find(id) != until_.end(); }

  /// Remembers `id` until `until` (the later of the two when it is already known).
  void remember(std::string_view id, Clock::time_point until) {
    if (const auto it = until_.find(id); it != until_.end()) {
      if (it->second < until) it->second = until;
      return;
    }
    if (until_.size() >= capacity_) forget_expired(Clock::now());
    if (until_.size() >= capacity_) forget_soonest();
    until_.emplace(std::pmr::string(id, &pool_), until);
  }

  void forget_expired(Clock::time_point now) {
    for (auto it = until_.begin(); it != until_.end();) it = it->second <= now ? until_.erase(it) : std::next(it);
  }

  std::size_t size() const { return until_.size(); }

 private:
  void forget_soonest() {
    auto soonest = until_.begin();
    for (auto it = until_.begin(); it != until_.end(); ++it)
      if (it->second < soonest->second) soonest = it;
    until_.erase(soonest);
  }

  std::size_t capacity_;
  std::pmr::unsynchronized_pool_resource pool_;  // before until_: outlives its entries
  std::pmr::map<std::pmr::string, Clock::time_point, std::less<>> until_{&pool_};
};

}  // namespace uavplan::dds
