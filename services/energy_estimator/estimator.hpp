#pragma once
// uavplan-energy-estimator: the pool's planner server (Nav2's). It takes
// plan requests, checks them (the one place where errors become codes:
// admission.cpp), queues what the pool cannot run yet (admission_queue.hpp),
// admits each request with its share of the islands, prepares its plan once
// (routes, margin: planning/swarm_plan.hpp), assigns the islands to pool
// members, scores every candidate they send and publishes exactly one result
// per request: a plan, or a typed error (BUSY when the queue is full).
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "admission_queue.hpp"
#include "recent_ids.hpp"
#include "service_heartbeat.hpp"
#include "stale.hpp"
#include "topics.hpp"
#include "uavplan.h"
#include "uavplan/planning/mission_legs.hpp"
#include "uavplan/planning/swarm_plan.hpp"
#include "uavplanPubSubTypes.h"
#include "validation.hpp"
#include "world_store.hpp"

namespace uavplan::estimator {

struct EstimatorOptions {
  /// Where the default planner is kept across restarts (empty: not kept;
  /// every start begins with `default_planner`).
  std::string state_file;
  /// An algorithm or a preset, for requests that name no algorithm, unless
  /// `state_file` holds another.
  std::string default_planner;
  QueueLimits queue;
  /// Missions of several legs planned at once (a thread each); beyond it a
  /// mission is answered BUSY at once and the client sends it again.
  std::size_t max_missions = 8;
};

class Estimator {
 public:
  Estimator(const dds::NodeOptions& node, EstimatorOptions options);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;
  /// Watches deadlines, members and the queue, heartbeats, until a stop is requested.
  void run();

 private:
  using Clock = std::chrono::steady_clock;
  struct Member {
    std::uint32_t islands = 0;
    std::set<std::string> algorithms;
    Clock::time_point last_seen;
    int busy = 0;  ///< islands of admitted requests on it
    /// Heard from within kMemberTimeout of `now`.
    [[nodiscard]] bool live(Clock::time_point now) const { return now - last_seen <= dds::topics::kMemberTimeout; }
  };
  enum class Stage { queued, preparing, running, scoring };
  /// What one round of islands gave: the result it would make.
  struct Round {
    planning::ScoredPath best;
    std::vector<double> convergence;
    std::uint64_t evaluations = 0;
    std::string stop_reason;
    std::string stopped_by;  ///< partial: what else stopped the islands that answered (deadline, canceled)
    std::vector<std::uint32_t> answered;
    std::uint32_t assigned = 0;
    std::string member;  ///< of the best island
    double wall_s = 0;
    double migration_wait_ms_per_epoch = 0;
  };
  /// A request from its arrival to its one answer.
  struct Request {
    msg::PlanRequest request;  ///< the pool's default planner applied
    std::string client;        ///< the identity the quota counts (the sender's DDS participant)
    Stage stage = Stage::queued;
    Clock::time_point arrived, admitted, deadline;
    Clock::time_point world_wait_until;  ///< queued for a world not yet here: NO_WORLD then
    std::shared_ptr<const msg::WorldSnapshot> world;
    std::map<std::string, int> slots;                 ///< member -> islands held for it
    int islands = 0;                                  ///< held in all
    std::shared_ptr<const planning::SwarmPlan> plan;  ///< the round running
    std::string job;                                  ///< that round's job id (assignments, candidates, migrants)
    int round = 0;                                    ///< 1: with the planning margin; 2: at the hard radius
    Clock::time_point round_started;
    std::map<int, std::string> awaited;  ///< island -> member, for islands whose candidate has not come
    std::map<int, std::string> owner;    ///< every island of the round -> its member
    std::map<int, msg::IslandCandidate> candidates;
    std::set<std::string> lost;  ///< members given up on in this round (silent past kMemberTimeout)
    std::optional<Round> first;  ///< the margin round, while the hard one runs
    Clock::time_point last_status;
  };

  /// A mission of several legs in flight (missions.cpp): its thread plans
  /// the legs as requests of this estimator's own.
  struct MissionRun;

  // DDS handlers (Fast DDS's listener threads).
  void on_request(const msg::PlanRequest& request, const dds::fdds::SampleInfo& info);
  void on_mission(const msg::MissionRequest& request, const dds::fdds::SampleInfo& info);
  void on_candidate(const msg::IslandCandidate& candidate);
  void on_cancel(const msg::CancelRequest& cancel);
  void on_status(const msg::PlannerStatus& status);
  void on_world(const msg::WorldSnapshot& snapshot);
  void on_set_default(const msg::SetDefaultPlanner& request, const dds::fdds::SampleInfo& info);

  /// Takes a request into the queue, or answers it at once (mutex held):
  /// a client's, or a mission's leg (`client` the mission's sender).
  void accept(msg::PlanRequest r, const std::string& client, Clock::time_point now, double queue_s);
  /// A result leaves: to the leg's mission when it is one, else on DDS (mutex held).
  void publish(const msg::PlanResult& result);

  // missions.cpp: the order, the legs fanned out, the result (a thread per mission).
  void run_mission(const std::shared_ptr<MissionRun>& run);
  std::vector<planning::PlanResult> plan_legs_in_pool(MissionRun& run, const std::vector<planning::LegRequest>& legs);
  void finish_mission(MissionRun& run, msg::MissionResult result);
  void cancel_mission(const std::string& id, const std::string& client);  // mutex held
  void join_finished_missions();                                          // mutex held
  /// Cancels `missions` and waits for their threads (mutex not held).
  void stop_missions(const std::map<std::string, std::shared_ptr<MissionRun>>& missions);

  // admission.cpp: every check, in the order of the error codes (mutex held).
  /// What does not need the world: the request, the planner, its options.
  std::optional<dds::Rejection> check_alone(msg::PlanRequest& request) const;
  /// What needs it: the endpoints and the mission file's limits.
  std::optional<dds::Rejection> check_in_world(const msg::PlanRequest& request, const msg::WorldData& world) const;
  /// The Rejection a core exception means (NoRouteError: NO_VALID_PATH, ...).
  static dds::Rejection rejection_for(const std::exception_ptr& error);
  void apply_default_planner(msg::PlanRequest& r) const;
  [[nodiscard]] std::string planner_name_for(const msg::PlanRequest& request) const;
  [[nodiscard]] std::string algorithm_for(const msg::PlanRequest& request) const;
  void restore_default_planner();
  void save_default_planner() const;

  // The queue and the islands (mutex held).
  void sweep();
  void drop_lost_members(Clock::time_point now);
  void settle_world_waits(Clock::time_point now);
  void admit_queued(Clock::time_point now);
  void send_queue_status(Clock::time_point now);
  [[nodiscard]] int free_islands(const std::string& algorithm, Clock::time_point now) const;
  [[nodiscard]] int capacity(const std::string& algorithm, Clock::time_point now) const;
  /// Holds `request`'s islands on the live members with free ones.
  void hold_islands(Request& request, Clock::time_point now);
  void release_islands(Request& request);
  void discount_own_pause(Clock::time_point now);

  // rounds.cpp: preparing, assigning and scoring a round; workers run the
  // heavy part without the mutex.
  void prepare(const std::string& id, bool hard);
  void assign(Request& request, std::shared_ptr<const planning::SwarmPlan> plan);  // mutex held
  void score(const std::string& id);                                               // mutex held
  void finish_round(const std::string& id, const std::string& job, Round round);
  void run_on_worker(std::function<void()> task);
  void work();

  // Answers (mutex held): each erases the request and remembers its id.
  void answer(const std::string& id, Round round, bool margin_dropped);  // a copy: it may be the request's own
  void reject(const msg::PlanRequest& request, msg::ErrorCode code, const std::string& message,
              std::uint32_t queued = 0);
  void reject(const std::string& id, msg::ErrorCode code, const std::string& message);
  void remember_answered(const msg::PlanRequest& request);

  dds::NodeOptions node_options_;
  EstimatorOptions options_;
  dds::StaleFilter stale_;
  std::mutex mutex_;
  dds::WorldStore worlds_{2 * msg::MAX_WORLDS};
  std::map<std::string, Member> members_;
  std::map<std::string, Request> requests_;  ///< every request not answered yet
  AdmissionQueue queue_;
  /// Answered request ids, until a replay of them would be stale anyway.
  dds::RecentIds answered_{65536};
  std::uint64_t jobs_ = 0;
  /// When a live planner last ran each algorithm (NO_PLANNERS after kDiscoveryGrace without).
  std::map<std::string, Clock::time_point> capacity_seen_;
  Clock::time_point started_ = Clock::now();     // or the end of a pause (discount_own_pause)
  Clock::time_point last_awake_ = Clock::now();  // discount_own_pause
  std::string default_planner_name_;
  std::uint64_t default_version_ = 0;
  std::map<std::string, std::shared_ptr<MissionRun>> missions_;  ///< by the mission's request id
  /// A mission's legs in flight: leg request id -> where its result goes.
  std::map<std::string, std::function<void(const msg::PlanResult&)>> leg_results_;
  std::condition_variable leg_answered_;
  // Workers for route preparation and scoring.
  std::deque<std::function<void()>> tasks_;
  std::condition_variable task_ready_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
  dds::Node node_;
  dds::Writer<msg::PlanAssignment> assignments_;
  dds::Writer<msg::PlanResult> results_;
  dds::Writer<msg::PlanStatus> statuses_;
  dds::Writer<msg::DefaultPlanner> default_planner_;
  dds::Writer<msg::MissionResult> mission_results_;
  dds::Writer<msg::MissionProgress> mission_progress_;
  dds::Writer<msg::CancelRequest> leg_cancels_;  ///< the planners stop a mission's canceled legs
  dds::ServiceHeartbeat heartbeat_;
};

}  // namespace uavplan::estimator
