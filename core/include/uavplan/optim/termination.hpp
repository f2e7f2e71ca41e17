#pragma once
// When to stop early (OMPL's PlannerTerminationCondition): a cancel flag that
// another thread may raise, and a wall-clock deadline. Algorithms check it
// once per iteration.
#include <atomic>
#include <chrono>
#include <memory>
#include <string>

namespace uavplan::optim {

enum class StopReason { completed, canceled, deadline };

class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops early.
  Termination() : cancel_(std::make_shared<std::atomic<bool>>(false)) {}
  explicit Termination(Clock::time_point deadline) : Termination() { deadline_ = deadline; }

  /// The same cancel flag with another deadline (a leg of a mission of
  /// several: each leg its own time, one cancel for all).
  [[nodiscard]] Termination with_deadline(Clock::time_point deadline) const {
    Termination t = *this;
    t.deadline_ = deadline;
    return t;
  }

  void cancel() const { cancel_->store(true, std::memory_order_relaxed); }
  [[nodiscard]] bool canceled() const { return cancel_->load(std::memory_order_relaxed); }
  [[nodiscard]] bool deadline_passed() const { return Clock::now() >= deadline_; }
  /// What stops the run now, or `completed` when nothing does.
  [[nodiscard]] StopReason check() const {
    if (canceled()) return StopReason::canceled;
    if (deadline_passed()) return StopReason::deadline;
    return StopReason::completed;
  }
  [[nodiscard]] Clock::time_point deadline() const { return deadline_; }

 private:
  std::shared_ptr<std::atomic<bool>> cancel_;  // shared: copies cancel together
  Clock::time_point deadline_ = Clock::time_point::max();
};

const char* to_string(StopReason reason);
/// The inverse of to_string; anything else (e.g. "partial") is `completed`.
StopReason stop_reason_from_string(const std::string& text);

}  // namespace uavplan::optim
