#pragma once
// The energy estimator's waiting room (issue 27): requests the pool cannot
// run yet wait here in order, bounded in all and per client, and leave it
// in turns, one client after the other (round robin), so that one client's
// flood cannot starve another. Knows nothing of DDS.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace uavplan::estimator {

struct QueueLimits {
  std::size_t max_queued = 128;               ///< requests waiting in all
  std::size_t max_per_client = 32;            ///< requests one client identity may have waiting
  std::chrono::milliseconds max_wait{30000};  ///< the longest a request waits for admission
};

class AdmissionQueue {
 public:
  using Clock = std::chrono::steady_clock;

  struct Entry {
    std::string id;      ///< the request id
    std::string client;  ///< who asked: the quota and the turns are per client identity
    Clock::time_point arrived;
    Clock::time_point give_up;  ///< answered BUSY if not admitted by then
    bool ready = true;          ///< false while it waits for something else (its world): not admitted, still counted
  };

  enum class Verdict { queued, queue_full, client_full };

  explicit AdmissionQueue(QueueLimits limits) : limits_(limits) {}

  /// Queues `entry` (its `give_up` is at most limits.max_wait after
  /// `arrived`), or says why not.
  Verdict push(Entry entry);
  /// The next request to admit: the oldest ready one of the next client in
  /// turn, when `fits` says the pool can take it now. Nothing when it cannot
  /// (no overtaking: a large request is not starved by small ones).
  std::optional<Entry> pop(const std::function<bool(const Entry&)>& fits);
  /// Entries whose give_up time has passed: removed and returned.
  std::vector<Entry> expire(Clock::time_point now);
  /// Removes a request (canceled, or refused once its world came); false if absent.
  bool remove(const std::string& id);
  /// Marks `id` ready (or not) for admission.
  void set_ready(const std::string& id, bool ready);
  /// Where `id` stands: 1 is admitted next; 0 when not queued.
  [[nodiscard]] std::size_t position(const std::string& id) const;
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t queued_by(const std::string& client) const;
  /// Every ready entry, in the order they would be admitted.
  [[nodiscard]] std::vector<const Entry*> in_order() const;
  [[nodiscard]] const QueueLimits& limits() const { return limits_; }

 private:
  QueueLimits limits_;
  std::map<std::string, std::deque<Entry>> by_client_;  ///< each client's requests, oldest first
  std::string last_served_;                             ///< the turns go on after this client
  std::size_t size_ = 0;
};

}  // namespace uavplan::estimator
