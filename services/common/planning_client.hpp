#pragma once
// The GCS client's side of the system: push the mission's world when it
// differs from the served one, send a plan request, follow its feedback,
// cancel it, and wait (never without a deadline) for its one result.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "topics.hpp"
#include "uavplan.h"
#include "uavplan/mission/mission.hpp"
#include "uavplanPubSubTypes.h"

namespace uavplan::dds {

struct PlanOutcome {
  msg::PlanResult result;  ///< code NONE / NO_VALID_PATH carry a path
  std::uint64_t world_version = 0;
  bool pushed_world = false;
};

/// What a request asks for besides the mission.
struct RequestOptions {
  bool energy_ignored = false;  ///< plan with p_energy = 0
  bool compare = false;         ///< ask the comparator for an RRT* comparison
};

struct PoolView {
  std::vector<msg::PlannerStatus> planners;
  std::vector<msg::ServiceStatus> services;
  std::optional<std::string> default_planner;
};

class PoolClient {
 public:
  explicit PoolClient(const NodeOptions& options);

  /// Plans `mission` through the running services. `progress(iteration,
  /// iterations, best)` follows the slowest island. Raising `cancel` sends a
  /// cancel and waits for its CANCELED. Gives a TIMEOUT result (code set
  /// here) when nothing answers by the request deadline plus `slack`.
  PlanOutcome plan(const mission::Mission& mission, const RequestOptions& options,
                   const std::function<void(int, int, double)>& progress, const std::atomic<bool>& cancel,
                   std::chrono::milliseconds slack = std::chrono::seconds(5));

  /// Sends `request` as it is (tests send malformed ones) and waits for its
  /// result until `timeout`; a TIMEOUT result (code set here) if none came.
  msg::PlanResult send(const msg::PlanRequest& request, std::chrono::milliseconds timeout,
                       const std::function<void(int, int, double)>& progress, const std::atomic<bool>& cancel);

  /// Waits up to `timeout` for the comparator's report on `request_id`.
  std::optional<msg::ComparisonReport> comparison(const std::string& request_id, std::chrono::milliseconds timeout);

  /// True when a service of kind `service` (e.g. "comparator") sends
  /// heartbeats within `timeout`.
  bool wait_for_service(const std::string& service, std::chrono::milliseconds timeout);

  /// Results this client received for a request id it never sent, or twice.
  [[nodiscard]] int stray_results() const { return stray_results_.load(); }

  /// Asks the world model to serve `world`; the reply (code set here to
  /// TIMEOUT when none came).
  msg::SetWorldReply push_world(const msg::WorldData& world, std::chrono::milliseconds timeout);

  /// Asks the world model for the exact (closed-form) clearance of `path`; the reply
  /// (code set here to TIMEOUT when none came).
  msg::ClearanceReply clearance(const Path& path, double safety_radius_m, std::chrono::milliseconds timeout);

  /// What is alive: listens for heartbeats for `listen`.
  PoolView view(std::chrono::milliseconds listen);

  /// Asks the estimator to make `algorithm` the pool's default; true when the
  /// latched default says so within `timeout`.
  bool set_default_planner(const std::string& algorithm, std::chrono::milliseconds timeout);

  [[nodiscard]] const std::string& client_id() const { return client_id_; }

 private:
  std::uint64_t ensure_world(const msg::WorldData& world, bool& pushed);
  /// Writes `request` with a fresh id and waits until `replies` has that id:
  /// the request/reply pattern of the world-set and clearance topics.
  template <class Reply, class Request>
  Reply ask(Writer<Request>& writer, Request request, const std::map<std::string, Reply>& replies,
            std::chrono::milliseconds timeout);
  std::string next_request_id();

  std::string client_id_;
  std::atomic<int> counter_{0};
  std::atomic<int> stray_results_{0};
  std::set<std::string> sent_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<msg::WorldSnapshot> world_;
  std::map<std::string, msg::SetWorldReply> set_replies_;
  std::map<std::string, msg::PlanResult> results_;
  std::map<std::string, std::map<std::uint32_t, std::pair<std::uint32_t, double>>>
      feedback_;  // request -> island -> (it, best)
  std::map<std::string, msg::PlannerStatus> planners_;
  std::map<std::string, msg::ServiceStatus> services_;
  std::optional<msg::DefaultPlanner> default_;
  Node node_;
  Writer<msg::SetWorld> set_world_;
  Writer<msg::PlanRequest> requests_;
  Writer<msg::CancelRequest> cancels_;
  Writer<msg::SetDefaultPlanner> set_default_;
  Writer<msg::ClearanceRequest> clearance_requests_;
  std::map<std::string, msg::ClearanceReply> clearance_replies_;
  std::map<std::string, msg::ComparisonReport> comparisons_;
};

}  // namespace uavplan::dds
