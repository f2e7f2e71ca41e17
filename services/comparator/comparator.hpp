#pragma once
// uavplan-comparator: for each request that asks for a comparison (every
// request with --always), waits for the pool's result, runs OMPL RRT*,
// informed RRT* and BIT* on the same mission with the wall time the pool took
// (or --budget) each, in the world and in the trees widened by the pool's
// planning margin, scores them with the same cost model, and publishes one
// ComparisonReport.
//
// It waits for the result rather than racing the pool: then the budget is
// the pool's real wall time, and the OMPL runs do not take CPU from the
// islands of a pool member on the same host. They share --jobs threads (one
// per core by default), each run a thread for its whole budget.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "service_heartbeat.hpp"
#include "stale.hpp"
#include "topics.hpp"
#include "uavplan.h"
#include "uavplan/optim/termination.hpp"
#include "uavplanPubSubTypes.h"
#include "world_store.hpp"

namespace uavplan::comparator {

struct ComparatorOptions {
  bool always = false;             ///< compare every request, asked or not
  std::optional<double> budget_s;  ///< each OMPL run's budget; default: the pool's wall time
  unsigned workers = 0;            ///< threads for the OMPL runs; 0: one per core
};

class Comparator {
 public:
  Comparator(const dds::NodeOptions& node, const ComparatorOptions& options);
  ~Comparator();
  Comparator(const Comparator&) = delete;
  Comparator& operator=(const Comparator&) = delete;
  /// Heartbeats and expires waiting requests until a stop is requested.
  void run();

 private:
  using Clock = std::chrono::steady_clock;
  struct Job {
    msg::PlanRequest request;
    std::optional<msg::PlanResult> pool;  ///< set once the pool answered
    Clock::time_point expires;            ///< give up waiting for the pool (or the world) then
  };

  void on_request(const msg::PlanRequest& request, const dds::fdds::SampleInfo& info);
  void on_result(const msg::PlanResult& result);
  void on_cancel(const msg::CancelRequest& cancel);
  void on_world(const msg::WorldSnapshot& snapshot);

  /// Moves waiting jobs whose pool result and world are here to the queue;
  /// reports those that waited too long. Mutex held.
  void promote_ready();
  std::shared_ptr<const msg::WorldSnapshot> world_for(const msg::PlanRequest& request);  // mutex held
  void work();                                                                           // the RRT* thread
  void compare(const Job& job, const msg::WorldData& world, const optim::Termination& termination);
  /// A report on `request` with `code` and nothing else filled in.
  static msg::ComparisonReport report_for(const msg::PlanRequest& request, msg::ErrorCode code);
  void report(const msg::PlanRequest& request, msg::ErrorCode code, const std::string& message);
  void publish(msg::ComparisonReport report);

  dds::NodeOptions node_options_;
  ComparatorOptions options_;
  dds::StaleFilter stale_;
  std::mutex mutex_;
  std::condition_variable queued_;
  dds::WorldStore worlds_{2 * msg::MAX_WORLDS};           ///< the worlds served, by version (their content)
  std::map<std::string, Job> waiting_;                    ///< for the pool's result or the world
  std::map<std::string, msg::PlanResult> early_results_;  ///< results whose request we have not seen yet
  std::deque<std::pair<Job, msg::WorldData>> queue_;
  std::string running_;  ///< request id RRT* is on now
  optim::Termination running_termination_;
  std::atomic<std::uint64_t> compared_{0};  ///< reports published
  bool stopping_ = false;
  dds::Node node_;
  dds::Writer<msg::ComparisonReport> reports_;
  dds::ServiceHeartbeat heartbeat_;
  std::thread worker_;
};

}  // namespace uavplan::comparator
