#pragma once
// uavplan-energy-estimator: takes plan requests, checks them against the
// served world and the live pool, assigns islands to pool members, scores
// every candidate the islands send (cost model in full, exact closed-form clearance,
// battery margin) and publishes exactly one result per request.
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "service_heartbeat.hpp"
#include "stale.hpp"
#include "topics.hpp"
#include "uavplan.h"
#include "uavplan/mission/mission.hpp"
#include "uavplanPubSubTypes.h"

namespace uavplan::estimator {

class Estimator {
 public:
  /// `state_file`: where the default planner is kept across restarts
  /// (empty: not kept; every start begins with `default_planner`).
  /// `default_planner`: an algorithm or a preset, for requests that name no
  /// algorithm, unless `state_file` holds another.
  Estimator(const dds::NodeOptions& options, std::string state_file, std::string default_planner);
  /// Watches deadlines and members, heartbeats, until a stop is requested.
  void run();

 private:
  using Clock = std::chrono::steady_clock;
  struct Member {
    std::uint32_t islands = 0;
    std::set<std::string> algorithms;
    Clock::time_point last_seen;
    /// Heard from within kMemberTimeout of `now`.
    [[nodiscard]] bool live(Clock::time_point now) const { return now - last_seen <= dds::topics::kMemberTimeout; }
  };
  struct Pending {
    msg::PlanRequest request;
    mission::Mission mission;
    std::map<int, std::string> island_owner;  // island -> member expected to send it
    std::map<int, msg::IslandCandidate> candidates;
    Clock::time_point started;
    Clock::time_point deadline;
  };

  void on_request(const msg::PlanRequest& request, const dds::fdds::SampleInfo& info);
  void on_candidate(const msg::IslandCandidate& candidate);
  void on_cancel(const msg::CancelRequest& cancel);
  void on_status(const msg::PlannerStatus& status);
  void on_set_default(const msg::SetDefaultPlanner& request, const dds::fdds::SampleInfo& info);

  /// The check, in the order of the error codes; nullopt = accepted.
  std::optional<std::pair<msg::ErrorCode, std::string>> admit(msg::PlanRequest& request);
  void assign(const msg::PlanRequest& request);
  void finish(const std::string& request_id);  // mutex held
  void reject(const msg::PlanRequest& request, msg::ErrorCode code, const std::string& message);
  void sweep();                                     // deadlines, lost members, held requests
  void admit_and_assign(msg::PlanRequest request);  // mutex held
  /// How long `request` may be held for what we have not seen yet; nullopt: not held. Mutex held.
  [[nodiscard]] std::optional<Clock::duration> hold_for(const msg::PlanRequest& request) const;
  [[nodiscard]] bool any_live_member(const std::string& algorithm) const;  // mutex held
  /// Members' silence counts in this estimator's own running time: after it
  /// was itself stopped (SIGSTOP, a stalled host) for longer than
  /// kMemberTimeout, their heartbeats are still queued, and the first request
  /// after it would find every planner "silent". Mutex held.
  void discount_own_pause(Clock::time_point now);
  /// The preset or algorithm a request that names no algorithm gets: the
  /// preset it names, or the pool's default. Mutex held.
  [[nodiscard]] std::string planner_name_for(const msg::PlanRequest& request) const;
  /// The algorithm `request` runs: the one it names, or the pool's default's.
  [[nodiscard]] std::string algorithm_for(const msg::PlanRequest& request) const;  // mutex held
  /// A request that names no algorithm gets the pool's default planner: an
  /// algorithm, or a preset (its algorithm, and its options under the
  /// request's own). Mutex held.
  void apply_default_planner(msg::PlanRequest& request) const;
  void restore_default_planner();
  void save_default_planner() const;  // mutex held

  dds::NodeOptions options_;
  std::string state_file_;
  dds::StaleFilter stale_;
  std::mutex mutex_;
  std::optional<msg::WorldSnapshot> world_;
  std::map<std::string, Member> members_;
  std::map<std::string, Pending> pending_;
  std::set<std::string> done_;  // every request answered, so that each gets one result
  // Requests held for what this estimator has not seen yet (hold_for):
  // a world newer than ours (the client saw the snapshot first), or, just
  // after start, any planner. With the time each was first held.
  std::map<std::string, std::pair<msg::PlanRequest, Clock::time_point>> held_;
  Clock::time_point started_ = Clock::now();     // or the end of a pause (discount_own_pause)
  Clock::time_point last_awake_ = Clock::now();  // discount_own_pause
  /// An algorithm or a preset name (planning/presets.hpp).
  std::string default_planner_name_;
  std::uint64_t default_version_ = 0;
  dds::Node node_;
  dds::Writer<msg::PlanAssignment> assignments_;
  dds::Writer<msg::PlanResult> results_;
  dds::Writer<msg::DefaultPlanner> default_planner_;
  dds::ServiceHeartbeat heartbeat_;
};

}  // namespace uavplan::estimator
