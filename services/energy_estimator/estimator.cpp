#include "estimator.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "convert.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/planning/presets.hpp"

namespace uavplan::estimator {

namespace t = dds::topics;

namespace {
// After a world model is killed and restarted, discovering the new one can
// take a lease duration (3 s) and then some: measured up to ~6 s here. A
// request naming a world not here yet waits that long for it.
constexpr auto kWorldCatchUp = std::chrono::seconds(9);
// Just after this estimator starts (or thaws), the planners' heartbeats may
// not have reached it yet: discovery takes up to an announcement period or two.
constexpr auto kDiscoveryGrace = std::chrono::seconds(3);
// An answered id is remembered this long past the most its request could
// have waited: a replay of it after that is dropped as stale on arrival.
constexpr auto kReplaySlack = std::chrono::seconds(30);
constexpr auto kStatusPeriod = std::chrono::seconds(1);

template <class Rep, class Period>
double seconds(std::chrono::duration<Rep, Period> d) {
  return std::chrono::duration<double>(d).count();
}
std::chrono::steady_clock::duration duration_s(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

Estimator::Estimator(const dds::NodeOptions& node, EstimatorOptions options)
    : node_options_(node),
      options_(std::move(options)),
      queue_(options_.queue),
      default_planner_name_(options_.default_planner),
      node_(node),
      assignments_(node_.writer<msg::PlanAssignment, msg::PlanAssignmentPubSubType>(t::kPlanAssignment.name,
                                                                                    t::kPlanAssignment.qos)),
      results_(node_.writer<msg::PlanResult, msg::PlanResultPubSubType>(t::kPlanResult.name, t::kPlanResult.qos)),
      statuses_(node_.writer<msg::PlanStatus, msg::PlanStatusPubSubType>(t::kPlanStatus.name, t::kPlanStatus.qos)),
      default_planner_(node_.writer<msg::DefaultPlanner, msg::DefaultPlannerPubSubType>(t::kDefaultPlanner.name,
                                                                                        t::kDefaultPlanner.qos)),
      mission_results_(node_.writer<msg::MissionResult, msg::MissionResultPubSubType>(t::kMissionResult.name,
                                                                                      t::kMissionResult.qos)),
      mission_progress_(node_.writer<msg::MissionProgress, msg::MissionProgressPubSubType>(t::kMissionProgress.name,
                                                                                           t::kMissionProgress.qos)),
      leg_cancels_(
          node_.writer<msg::CancelRequest, msg::CancelRequestPubSubType>(t::kPlanCancel.name, t::kPlanCancel.qos)),
      heartbeat_(node_, node.name, "energy-estimator") {
  if (!planning::is_planner_name(default_planner_name_))
    throw std::invalid_argument("--default-planner: '" + default_planner_name_ +
                                "' is neither a registered algorithm nor a preset (" + planning::preset_names() + ")");
  restore_default_planner();
  msg::DefaultPlanner initial;
  initial.algorithm(default_planner_name_);
  default_planner_.write(initial);
  node_.on_rejoin([this] {  // the latched default, again from the new participant
    std::lock_guard lock(mutex_);
    msg::DefaultPlanner d;
    d.algorithm(default_planner_name_);
    d.version(default_version_);
    default_planner_.write(d);
  });
  // Routes and scoring, off the DDS threads: two, one per core.
  for (int i = 0; i < 2; ++i) workers_.emplace_back([this] { work(); });
  node_.reader<msg::WorldSnapshot, msg::WorldSnapshotPubSubType>(
      t::kWorld.name, t::kWorld.qos, [this](const msg::WorldSnapshot& w, const auto&) { on_world(w); });
  node_.reader<msg::PlannerStatus, msg::PlannerStatusPubSubType>(
      t::kPoolStatus.name, t::kPoolStatus.qos, [this](const msg::PlannerStatus& s, const auto&) { on_status(s); });
  node_.reader<msg::IslandCandidate, msg::IslandCandidatePubSubType>(
      t::kPlanCandidate.name, t::kPlanCandidate.qos,
      [this](const msg::IslandCandidate& c, const auto&) { on_candidate(c); });
  node_.reader<msg::CancelRequest, msg::CancelRequestPubSubType>(
      t::kPlanCancel.name, t::kPlanCancel.qos, [this](const msg::CancelRequest& c, const auto&) { on_cancel(c); });
  node_.reader<msg::SetDefaultPlanner, msg::SetDefaultPlannerPubSubType>(
      t::kSetDefaultPlanner.name, t::kSetDefaultPlanner.qos,
      [this](const msg::SetDefaultPlanner& r, const auto& info) { on_set_default(r, info); });
  node_.reader<msg::PlanRequest, msg::PlanRequestPubSubType>(
      t::kPlanRequest.name, t::kPlanRequest.qos,
      [this](const msg::PlanRequest& r, const auto& info) { on_request(r, info); });
  node_.reader<msg::MissionRequest, msg::MissionRequestPubSubType>(
      t::kMissionRequest.name, t::kMissionRequest.qos,
      [this](const msg::MissionRequest& r, const auto& info) { on_mission(r, info); });
}

Estimator::~Estimator() {
  node_.stop_watching();
  std::map<std::string, std::shared_ptr<MissionRun>> missions;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    missions = missions_;
  }
  task_ready_.notify_all();
  leg_answered_.notify_all();
  stop_missions(missions);
  for (auto& w : workers_) w.join();
}

void Estimator::on_world(const msg::WorldSnapshot& w) {
  if (dds::check_world(w.world())) return spdlog::warn("ignoring an invalid world snapshot");
  if (dds::world_version(w.world()) != w.version())
    return spdlog::warn("ignoring world snapshot v{}: its content has another version", w.version());
  std::lock_guard lock(mutex_);
  if (!worlds_.find(w.version()))
    spdlog::info("world '{}' v{} ({} obstacles{})", str(w.world().name()), w.version(), w.world().obstacles().size(),
                 w.owned() ? ", the world model's own" : "");
  worlds_.put(w);
  settle_world_waits(Clock::now());
}

void Estimator::on_status(const msg::PlannerStatus& s) {
  if (str(s.member_id()).empty() || s.islands() < 1 || s.islands() > mission::limits::kMaxIslandsPerMember) return;
  std::lock_guard lock(mutex_);
  auto& m = members_[str(s.member_id())];
  m.islands = s.islands();
  m.algorithms = {s.algorithms().begin(), s.algorithms().end()};
  m.last_seen = Clock::now();
}

void Estimator::on_request(const msg::PlanRequest& request, const dds::fdds::SampleInfo& info) {
  if (stale_.before_start(info)) return;  // history replayed to us: not a request to this estimator
  const auto now = Clock::now();
  const double queue_s = request.max_queue_s() > 0 && request.max_queue_s() < seconds(options_.queue.max_wait)
                             ? request.max_queue_s()
                             : seconds(options_.queue.max_wait);
  // A request nobody can still be waiting for (its client gave up long ago)
  // is history too; a deadline of 0 (or less) is a bad request, answered.
  if (std::isfinite(queue_s + request.deadline_s()) && request.deadline_s() > 0 &&
      dds::StaleFilter::expired(info, queue_s + request.deadline_s() + seconds(kReplaySlack)))
    return;
  std::lock_guard lock(mutex_);
  discount_own_pause(now);
  accept(request, dds::sender_identity(info), now, queue_s);
}

void Estimator::accept(msg::PlanRequest r, const std::string& client, Clock::time_point now, double queue_s) {
  const std::string id = str(r.request_id());
  if (answered_.contains(id) || requests_.count(id) || missions_.count(id)) return;  // each request is answered once
  if (const auto bad = check_alone(r)) return reject(r, bad->code, bad->message);
  Request q;
  q.request = r;
  q.client = client;
  q.arrived = now;
  q.world = worlds_.find(r.world_version());
  if (q.world) {
    if (const auto bad = check_in_world(r, q.world->world())) return reject(r, bad->code, bad->message);
  } else {
    q.world_wait_until = now + std::min<Clock::duration>(kWorldCatchUp, duration_s(r.deadline_s()));
  }
  const auto verdict = queue_.push({id, q.client, now, now + duration_s(queue_s), q.world != nullptr});
  if (verdict != AdmissionQueue::Verdict::queued) {
    const std::string why =
        verdict == AdmissionQueue::Verdict::queue_full
            ? "the estimator's queue is full (" + std::to_string(queue_.size()) + " requests wait for islands)"
            : "this client already has " + std::to_string(queue_.queued_by(q.client)) +
                  " requests waiting, the most one client may (--max-per-client)";
    return reject(r, msg::BUSY, why + ": send it again later", static_cast<std::uint32_t>(queue_.size()));
  }
  requests_.emplace(id, std::move(q));
  admit_queued(now);
  if (auto it = requests_.find(id); it != requests_.end() && it->second.stage == Stage::queued)
    it->second.last_status = now - kStatusPeriod;  // the first status at once
  send_queue_status(now);
}

void Estimator::on_candidate(const msg::IslandCandidate& c) {
  std::lock_guard lock(mutex_);
  const std::string job = str(c.request_id());
  for (auto& [id, q] : requests_) {
    if (q.stage != Stage::running || q.job != job) continue;
    const int island = static_cast<int>(c.island());
    const auto owner = q.awaited.find(island);
    if (owner == q.awaited.end() || owner->second != str(c.member_id())) return;  // not ours, or late
    q.awaited.erase(owner);
    if (const auto bad = dds::check_candidate(c, static_cast<std::size_t>(3 * q.plan->mission.planner.waypoints)))
      spdlog::warn("request {}: dropped candidate from {}: {}", id, str(c.member_id()), bad->message);
    else
      q.candidates[island] = c;
    if (q.awaited.empty()) score(id);
    return;
  }
}

void Estimator::on_cancel(const msg::CancelRequest& cancel) {
  std::lock_guard lock(mutex_);
  if (missions_.count(str(cancel.request_id())))
    return cancel_mission(str(cancel.request_id()), str(cancel.client_id()));
  const auto it = requests_.find(str(cancel.request_id()));
  if (it == requests_.end() || str(it->second.request.client_id()) != str(cancel.client_id())) return;
  reject(it->first, msg::CANCELED, "canceled by the client");  // the planners stop on the cancel themselves
}

// ----------------------------------------------------------- the queue and the islands

int Estimator::capacity(const std::string& algorithm, Clock::time_point now) const {
  int n = 0;
  for (const auto& [id, m] : members_)
    if (m.live(now) && m.algorithms.count(algorithm)) n += static_cast<int>(m.islands);
  return n;
}

int Estimator::free_islands(const std::string& algorithm, Clock::time_point now) const {
  int n = 0;
  for (const auto& [id, m] : members_)
    if (m.live(now) && m.algorithms.count(algorithm)) n += std::max(0, static_cast<int>(m.islands) - m.busy);
  return n;
}

void Estimator::hold_islands(Request& q, Clock::time_point now) {
  const std::string algorithm = str(q.request.planner().algorithm());
  int left = q.islands;
  for (auto& [id, m] : members_) {  // sorted by id: every run numbers the ring the same way
    if (left == 0) break;
    if (!m.live(now) || !m.algorithms.count(algorithm)) continue;
    const int take = std::min(left, std::max(0, static_cast<int>(m.islands) - m.busy));
    if (take == 0) continue;
    m.busy += take;
    q.slots[id] += take;
    left -= take;
  }
  q.islands -= left;
}

void Estimator::release_islands(Request& q) {
  for (const auto& [id, n] : q.slots)
    if (auto m = members_.find(id); m != members_.end()) m->second.busy = std::max(0, m->second.busy - n);
  q.slots.clear();
  q.islands = 0;
}

void Estimator::admit_queued(Clock::time_point now) {
  // The islands a request gets: what it asks for (0: all the pool has), at
  // most the pool's size, and it waits until that many are free.
  const auto wanted = [&](const Request& q) {
    const int pool = capacity(str(q.request.planner().algorithm()), now);
    return q.request.islands() == 0 ? pool : std::min(static_cast<int>(q.request.islands()), pool);
  };
  while (auto e = queue_.pop([&](const AdmissionQueue::Entry& entry) {
    const Request& q = requests_.at(entry.id);
    const int want = wanted(q);
    return want > 0 && free_islands(str(q.request.planner().algorithm()), now) >= want;
  })) {
    Request& q = requests_.at(e->id);
    q.stage = Stage::preparing;
    q.admitted = now;
    q.deadline = now + duration_s(q.request.deadline_s());
    q.islands = wanted(q);
    hold_islands(q, now);
    msg::PlanStatus s;
    s.request_id(e->id);
    s.client_id(str(q.request.client_id()));
    s.state(msg::REQUEST_ADMITTED);
    s.queued(static_cast<std::uint32_t>(queue_.size()));
    s.deadline_s(q.request.deadline_s());
    s.islands(static_cast<std::uint32_t>(q.islands));
    statuses_.write(s);
    spdlog::info("request {} from {}: admitted after {:.2f} s with {} islands ({} still queued)", e->id,
                 str(q.request.client_id()), seconds(now - q.arrived), q.islands, queue_.size());
    prepare(e->id, false);
  }
}

void Estimator::settle_world_waits(Clock::time_point now) {
  std::vector<std::pair<std::string, dds::Rejection>> refused;
  for (auto& [id, q] : requests_) {
    if (q.stage != Stage::queued || q.world) continue;
    q.world = worlds_.find(q.request.world_version());
    if (q.world) {
      if (auto bad = check_in_world(q.request, q.world->world()))
        refused.emplace_back(id, *bad);
      else
        queue_.set_ready(id, true);
    } else if (now >= q.world_wait_until) {
      refused.emplace_back(id, dds::Rejection{msg::NO_WORLD, "the world the request names (v" +
                                                                 std::to_string(q.request.world_version()) +
                                                                 ") never reached the estimator: is "
                                                                 "uavplan-world-model running?"});
    }
  }
  for (const auto& [id, why] : refused) reject(id, why.code, why.message);
}

void Estimator::send_queue_status(Clock::time_point now) {
  const auto order = queue_.in_order();
  for (std::size_t i = 0; i < order.size(); ++i) {
    Request& q = requests_.at(order[i]->id);
    if (now - q.last_status < kStatusPeriod) continue;
    q.last_status = now;
    msg::PlanStatus s;
    s.request_id(order[i]->id);
    s.client_id(str(q.request.client_id()));
    s.state(msg::REQUEST_QUEUED);
    s.position(static_cast<std::uint32_t>(i + 1));
    s.queued(static_cast<std::uint32_t>(queue_.size()));
    s.queue_left_s(std::max(0.0, seconds(order[i]->give_up - now)));
    s.deadline_s(q.request.deadline_s());
    statuses_.write(s);
  }
}

void Estimator::drop_lost_members(Clock::time_point now) {
  std::vector<std::string> complete;
  for (auto& [id, q] : requests_) {
    if (q.stage != Stage::running) continue;
    // A member gone silent will not send its islands: stop waiting for them.
    for (auto it = q.awaited.begin(); it != q.awaited.end();) {
      const auto m = members_.find(it->second);
      if (m != members_.end() && m->second.live(now)) {
        ++it;
        continue;
      }
      spdlog::warn("request {}: {} silent for {} ms: no longer waiting for its island {}", id, it->second,
                   m == members_.end()
                       ? -1
                       : std::chrono::duration_cast<std::chrono::milliseconds>(now - m->second.last_seen).count(),
                   it->first);
      q.lost.insert(it->second);
      it = q.awaited.erase(it);
    }
    if (q.awaited.empty() || now >= q.deadline) complete.push_back(id);
  }
  for (const auto& id : complete) score(id);
}

void Estimator::discount_own_pause(Clock::time_point now) {
  const auto paused = now - last_awake_;
  last_awake_ = now;
  if (paused <= t::kMemberTimeout) return;
  spdlog::warn("this estimator did not run for {} ms: the planners' silence is counted without it",
               std::chrono::duration_cast<std::chrono::milliseconds>(paused).count());
  for (auto& [id, m] : members_) m.last_seen = std::min(m.last_seen + paused, now);  // heard since: now
  // Stopped past the DDS lease, its peers dropped it and are found again as
  // after a start: requests get the same grace for the planners to reappear.
  started_ = now;
}

void Estimator::sweep() {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  discount_own_pause(now);
  drop_lost_members(now);
  settle_world_waits(now);
  for (const auto& e : queue_.expire(now))
    reject(e.id, msg::BUSY,
           "waited " + std::to_string(static_cast<int>(seconds(now - e.arrived))) +
               " s in the queue and was not admitted: the pool is busy; send it again later");
  // NO_PLANNERS only when no planner for it has been heard for a while: a
  // heartbeat late under a heavy load is no pool gone.
  for (const auto& [id, m] : members_)
    if (m.live(now))
      for (const auto& algorithm : m.algorithms) capacity_seen_[algorithm] = now;
  std::vector<std::string> unserved;
  for (const auto* e : queue_.in_order()) {
    const auto seen = capacity_seen_.find(str(requests_.at(e->id).request.planner().algorithm()));
    const auto since = std::max(started_, seen == capacity_seen_.end() ? started_ : seen->second);
    if (now - since >= kDiscoveryGrace) unserved.push_back(e->id);
  }
  for (const auto& id : unserved)
    reject(id, msg::NO_PLANNERS, "no live planner runs '" + str(requests_.at(id).request.planner().algorithm()) + "'");
  // Routes still being computed at the deadline: the worker's plan will find the request answered.
  std::vector<std::string> late;
  for (const auto& [id, q] : requests_)
    if (q.stage == Stage::preparing && now >= q.deadline) late.push_back(id);
  for (const auto& id : late) {
    if (const auto& first = requests_.at(id).first) {
      answer(id, *first, false);  // the hard round's routes came too late: the margin's result stands
      continue;
    }
    reject(id, msg::TIMEOUT, "preparing the request (its reference routes) took longer than its deadline");
  }
  admit_queued(now);
  send_queue_status(now);
  answered_.forget_expired(now);
  join_finished_missions();
}

// ----------------------------------------------------------------- answers

void Estimator::remember_answered(const msg::PlanRequest& r) {
  answered_.remember(str(r.request_id()),
                     Clock::now() + options_.queue.max_wait + duration_s(r.deadline_s()) + kReplaySlack);
}

void Estimator::reject(const msg::PlanRequest& r, msg::ErrorCode code, const std::string& message,
                       std::uint32_t queued) {
  msg::PlanResult result;
  result.request_id(str(r.request_id()));
  result.client_id(str(r.client_id()));
  result.code(code);
  result.message(dds::bounded(message, 511));
  result.algorithm(str(r.planner().algorithm()));
  result.preset(str(r.planner().preset()));
  result.seed(r.planner().seed());
  result.queued(queued);
  if (std::isfinite(r.deadline_s()) && r.deadline_s() > 0) remember_answered(r);
  publish(result);
  spdlog::info("request {}: {} ({})", str(r.request_id()), dds::to_string(code), message);
}

void Estimator::reject(const std::string& id, msg::ErrorCode code, const std::string& message) {
  const auto it = requests_.find(id);
  if (it == requests_.end()) return;
  Request q = std::move(it->second);
  requests_.erase(it);
  queue_.remove(id);
  release_islands(q);
  reject(q.request, code, message, static_cast<std::uint32_t>(queue_.size()));
}

void Estimator::answer(const std::string& id, Round round, bool margin_dropped) {
  const auto it = requests_.find(id);
  if (it == requests_.end()) return;
  Request q = std::move(it->second);
  requests_.erase(it);
  release_islands(q);
  const auto& mission = q.plan->mission;
  const auto& best = round.best;
  msg::PlanResult result;
  result.request_id(id);
  result.client_id(str(q.request.client_id()));
  result.code(best.cost.feasible ? msg::NONE : msg::NO_VALID_PATH);
  std::string message = best.cost.feasible ? "" : "no island found a feasible path";
  if (round.stop_reason == "partial")
    message += std::string(message.empty() ? "" : "; ") + "partial: " + std::to_string(round.answered.size()) + " of " +
               std::to_string(round.assigned) + " islands answered" +
               (round.stopped_by.empty() ? "" : ", stopped by the " + round.stopped_by);
  result.message(dds::bounded(message, 511));
  result.cost(dds::breakdown_to_msg(best.cost));
  result.battery_margin_j(mission.vehicle.energy.e_max_j - best.cost.energy_J);
  for (const Vec3& p : best.path) result.waypoints().push_back(dds::point_to_msg(p));
  result.speeds(best.speeds);
  result.convergence(round.convergence);
  result.evaluations(round.evaluations);
  result.wall_time_s(round.wall_s);
  result.algorithm(mission.planner.algorithm);
  result.preset(mission.planner.preset);
  result.seed(mission.planner.seed);
  result.islands(static_cast<std::uint32_t>(round.answered.size()));
  result.member_id(round.member);
  result.island(static_cast<std::uint32_t>(best.island));
  result.stop_reason(round.stop_reason);
  result.migration_wait_ms_per_epoch(round.migration_wait_ms_per_epoch);
  result.answered_islands(round.answered);
  result.islands_assigned(round.assigned);
  result.world_version(q.world->version());
  result.queue_wait_s(seconds(q.admitted - q.arrived));
  result.margin_dropped(margin_dropped);
  remember_answered(q.request);
  publish(result);
  spdlog::info("request {}: {} J_total {:.3f} from {} island {} ({} of {} islands{})", id,
               dds::to_string(result.code()), best.cost.J_total, round.member, best.island, round.answered.size(),
               round.assigned, margin_dropped ? ", at the hard radius" : "");
}

void Estimator::publish(const msg::PlanResult& result) {
  if (const auto leg = leg_results_.find(str(result.request_id())); leg != leg_results_.end()) {
    leg->second(result);  // a mission's leg: its mission takes it, no client waits for it
    leg_results_.erase(leg);
    leg_answered_.notify_all();
    return;
  }
  results_.write(result);
}

void Estimator::run() {
  auto next_heartbeat = Clock::now();
  while (!dds::stop_requested()) {
    sweep();
    if (Clock::now() >= next_heartbeat) {
      std::string detail;
      {
        std::lock_guard lock(mutex_);
        detail = std::to_string(requests_.size() - queue_.size()) + " request(s) in flight, " +
                 std::to_string(queue_.size()) + " queued, default planner " + default_planner_name_;
      }
      heartbeat_.beat(detail);
      next_heartbeat += t::kHeartbeatPeriod;
    }
    dds::sleep_unless_stopped(std::chrono::milliseconds(20));
  }
}

}  // namespace uavplan::estimator
