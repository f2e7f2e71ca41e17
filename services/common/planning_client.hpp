#pragma once
// The GCS client's side of the system: name the mission's world by its
// content (pushing it when it is not served), send a plan request, follow
// its place in the estimator's queue and its islands' feedback, cancel it,
// and wait (never without a bound) for its one result.
#include <algorithm>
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
  /// Set when the world model planned in its own world of the field, not the
  /// mission's copy: what differs (the world model's reply).
  std::string world_note;
};

/// What a request asks for besides the mission.
struct RequestOptions {
  bool energy_ignored = false;  ///< plan with p_energy = 0
  bool compare = false;         ///< ask the comparator for an RRT* comparison
  double max_queue_s = 0;       ///< the longest it may wait for admission (0: the estimator's bound)
};

/// Where a request stands (the estimator's PlanStatus): called when it changes.
using QueueFn = std::function<void(const msg::PlanStatus&)>;

/// The world a request names: its version, and why it is not the
/// mission's own when it is not (the world model serves another world of
/// the mission's name), else "".
struct WorldPlannedIn {
  std::uint64_t version = 0;
  std::string note;
};

struct PoolView {
  std::vector<msg::PlannerStatus> planners;
  std::vector<msg::ServiceStatus> services;
  std::optional<std::string> default_planner;
};

class PoolClient {
 public:
  explicit PoolClient(const NodeOptions& options);
  ~PoolClient() { node_.stop_watching(); }
  PoolClient(const PoolClient&) = delete;
  PoolClient& operator=(const PoolClient&) = delete;

  /// Plans `mission` through the running services. `progress(iteration,
  /// iterations, best)` follows the slowest island; `queued` the request's
  /// place in the estimator's queue. Raising `cancel` sends a cancel and
  /// waits for its CANCELED. Gives a TIMEOUT result (code set here, the
  /// message says what was last heard) when nothing answers in time: the
  /// deadline plus `slack` after admission, the queue bound the estimator
  /// gave before it.
  PlanOutcome plan(const mission::Mission& mission, const RequestOptions& options,
                   const std::function<void(int, int, double)>& progress, const std::atomic<bool>& cancel,
                   const QueueFn& queued = {}, std::chrono::milliseconds slack = std::chrono::seconds(5));

  /// Sends `request` as it is (tests send malformed ones) and waits for its
  /// result, as plan does; a TIMEOUT result (code set here) if none came.
  msg::PlanResult send(const msg::PlanRequest& request, const std::function<void(int, int, double)>& progress,
                       const std::atomic<bool>& cancel, const QueueFn& queued = {},
                       std::chrono::milliseconds slack = std::chrono::seconds(5));

  /// A request for `mission` with a fresh id, naming the world to plan in
  /// (pushed when it is not served): what plan sends.
  /// `world_note` (when given) receives why the world planned in is not the
  /// mission's own (the world model serves another of its name), else "".
  msg::PlanRequest request_for(const mission::Mission& mission, const RequestOptions& options,
                               std::string* world_note = nullptr);
  /// Writes `request` and returns at once (a load of many requests): false,
  /// with `why`, when no estimator can take it.
  bool submit(const msg::PlanRequest& request, std::string& why);
  /// The results of submitted requests among `ids` that are here: waits
  /// until one is, or `until`. Each is taken once.
  std::map<std::string, msg::PlanResult> collect(const std::set<std::string>& ids,
                                                 std::chrono::steady_clock::time_point until);

  /// Plans a mission of several legs through the estimator, as one
  /// MissionRequest (the estimator fans its legs out; mission_client.cpp).
  /// `progress` gets each leg sent and planned; raising `cancel` cancels the
  /// mission, every leg of it. A TIMEOUT result (code set here) when no word
  /// of it came for a leg's deadline, the queue's bound and `slack`.
  msg::MissionResult plan_mission(const mission::Mission& mission, const RequestOptions& options,
                                  const std::function<void(const msg::MissionProgress&)>& progress,
                                  const std::atomic<bool>& cancel, WorldPlannedIn& world,
                                  std::chrono::milliseconds slack = std::chrono::seconds(35));

  /// Writes a mission request and returns at once (a load of many
  /// missions): false, with `why`, when no estimator reads missions.
  bool submit_mission(const msg::MissionRequest& request, std::string& why,
                      std::chrono::milliseconds slack = std::chrono::seconds(35));
  /// The results of submitted missions among `ids` that are here: waits
  /// until one is, or `until`. Each is taken once; a second answer to a
  /// mission counts in stray_results.
  std::map<std::string, msg::MissionResult> collect_missions(const std::set<std::string>& ids,
                                                             std::chrono::steady_clock::time_point until);

  /// Waits up to `timeout` for the comparator's report on `request_id`.
  std::optional<msg::ComparisonReport> comparison(const std::string& request_id, std::chrono::milliseconds timeout);

  /// True when a service of kind `service` (e.g. "comparator") sends
  /// heartbeats within `timeout`.
  bool wait_for_service(const std::string& service, std::chrono::milliseconds timeout);

  /// Results addressed to this client for a request id it never sent, or a
  /// second one for a request: each is counted, and never returned.
  [[nodiscard]] int stray_results() const { return stray_results_.load(); }

  /// Asks the world model to serve `world` (`owner`: as the operator's
  /// update of its own); the reply (code set here to TIMEOUT when none came).
  msg::SetWorldReply push_world(const msg::WorldData& world, std::chrono::milliseconds timeout, bool owner = false);

  /// Asks the world model for the exact (closed-form) clearance of `path` in
  /// world `world_version` (0: its own); the reply (code set here to TIMEOUT
  /// when none came).
  msg::ClearanceReply clearance(const Path& path, double safety_radius_m, std::chrono::milliseconds timeout,
                                std::uint64_t world_version = 0);

  /// What is alive: listens for heartbeats for `listen`.
  PoolView view(std::chrono::milliseconds listen);

  /// Asks the estimator to make `algorithm` the pool's default; true when the
  /// latched default says so within `timeout`.
  bool set_default_planner(const std::string& algorithm, std::chrono::milliseconds timeout);

  [[nodiscard]] const std::string& client_id() const { return client_id_; }

 private:
  /// The version to plan `world` in: its own when served (else pushed), or
  /// the world model's own for the field (then `note` says what differs).
  std::uint64_t ensure_world(const msg::WorldData& world, bool& pushed, std::string& note);
  /// Waits until the estimator can take a request: its heartbeat, and its
  /// reader matched. Empty when it can; else why not, in words.
  std::string wait_for_estimator();
  /// Writes `request` with a fresh id and waits until `replies` has that id:
  /// the request/reply pattern of the world-set and clearance topics.
  template <class Reply, class Request>
  Reply ask(Writer<Request>& writer, Request request, const std::map<std::string, Reply>& replies,
            std::chrono::milliseconds timeout);
  std::string next_request_id();
  /// Writes this client's cancel of `request_id` (mutex not held).
  void send_cancel(const std::string& request_id);
  void on_result(const msg::PlanResult& result, const fdds::SampleInfo& info);
  /// With `lock` (of the mutex) held: waits until `ready` has one of `ids`,
  /// or `until`, and takes those it has out of it.
  template <class Result>
  std::map<std::string, Result> take_ready(std::unique_lock<std::mutex>& lock, std::map<std::string, Result>& ready,
                                           const std::set<std::string>& ids,
                                           std::chrono::steady_clock::time_point until) {
    changed_.wait_until(lock, until, [&] {
      return std::any_of(ids.begin(), ids.end(), [&](const auto& id) { return ready.count(id) > 0; });
    });
    std::map<std::string, Result> got;
    for (const auto& id : ids)
      if (auto it = ready.find(id); it != ready.end()) {
        got.emplace(id, std::move(it->second));
        ready.erase(it);
      }
    return got;
  }
  /// Under the mutex: `apply(into)`, then wake the waiters.
  template <class Into, class Apply>
  void keep(Into& into, Apply&& apply);
  /// Readers made on first use (see the constructor).
  void watch_pool();
  void watch_comparisons();
  void watch_missions();
  /// Seconds since the estimator's last heartbeat (infinity: never heard). Mutex held.
  [[nodiscard]] double estimator_silence_s() const;

  std::string client_id_;
  std::atomic<int> counter_{0};
  std::atomic<int> stray_results_{0};
  std::mutex mutex_;
  std::condition_variable changed_;
  std::set<std::string> sent_;       ///< plan requests written, awaiting a result
  std::set<std::string> received_;   ///< plan requests answered
  std::set<std::string> abandoned_;  ///< plan requests given up on (TIMEOUT here): a late answer is not stray
  std::map<std::string, msg::PlanRequest> unanswered_;  ///< sent and not answered: written again after a rejoin
  std::map<std::uint64_t, msg::WorldSnapshot> worlds_;
  std::map<std::string, msg::SetWorldReply> set_replies_;
  std::map<std::string, msg::PlanResult> results_;
  std::map<std::string, msg::PlanStatus> statuses_;
  std::map<std::string, std::map<std::uint32_t, std::pair<std::uint32_t, double>>>
      feedback_;  // request -> island -> (it, best)
  std::map<std::string, msg::PlannerStatus> planners_;
  std::map<std::string, msg::ServiceStatus> services_;
  std::map<std::string, std::chrono::steady_clock::time_point> heard_;  ///< service instance -> when
  std::optional<msg::DefaultPlanner> default_;
  Node node_;
  Writer<msg::SetWorld> set_world_;
  Writer<msg::PlanRequest> requests_;
  Writer<msg::CancelRequest> cancels_;
  std::once_flag pool_watched_, comparisons_watched_, clearance_watched_, set_default_made_;
  std::optional<Writer<msg::SetDefaultPlanner>> set_default_;
  std::optional<Writer<msg::ClearanceRequest>> clearance_requests_;
  std::map<std::string, msg::ClearanceReply> clearance_replies_;
  std::map<std::string, msg::ComparisonReport> comparisons_;
  std::once_flag missions_watched_;
  std::optional<Writer<msg::MissionRequest>> mission_requests_;
  std::set<std::string> missions_sent_;
  std::set<std::string> missions_collected_;  ///< answered and taken by collect_missions
  std::map<std::string, msg::MissionResult> mission_results_;
  std::map<std::string, std::vector<msg::MissionProgress>> mission_progress_;  ///< not yet passed on
};

}  // namespace uavplan::dds
