#include "estimator.hpp"

#include "uavplan/mission/mission_loader.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "convert.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/island/archipelago.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/path_problem.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/selection.hpp"
#include "validation.hpp"

namespace uavplan::estimator {

namespace t = dds::topics;

Estimator::Estimator(const dds::NodeOptions& options, std::string state_file, std::string default_planner)
    : options_(options),
      state_file_(std::move(state_file)),
      default_planner_name_(std::move(default_planner)),
      node_(options),
      assignments_(node_.writer<msg::PlanAssignment, msg::PlanAssignmentPubSubType>(t::kPlanAssignment.name,
                                                                                    t::kPlanAssignment.qos)),
      results_(node_.writer<msg::PlanResult, msg::PlanResultPubSubType>(t::kPlanResult.name, t::kPlanResult.qos)),
      default_planner_(node_.writer<msg::DefaultPlanner, msg::DefaultPlannerPubSubType>(t::kDefaultPlanner.name,
                                                                                        t::kDefaultPlanner.qos)),
      heartbeat_(node_, options.name, "energy-estimator") {
  if (!planning::is_planner_name(default_planner_name_))
    throw std::invalid_argument("--default-planner: '" + default_planner_name_ +
                                "' is neither a registered algorithm nor a preset (" + planning::preset_names() + ")");
  restore_default_planner();
  msg::DefaultPlanner initial;
  initial.algorithm(default_planner_name_);
  default_planner_.write(initial);
  node_.reader<msg::WorldSnapshot, msg::WorldSnapshotPubSubType>(
      t::kWorld.name, t::kWorld.qos, [this](const msg::WorldSnapshot& w, const auto&) {
        if (dds::check_world(w.world())) return spdlog::warn("ignoring an invalid world snapshot");
        std::lock_guard lock(mutex_);
        if (!world_ || world_->version() != w.version())
          spdlog::info("world '{}' version {} ({} obstacles)", str(w.world().name()), w.version(),
                       w.world().obstacles().size());
        world_ = w;
      });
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
}

void Estimator::on_status(const msg::PlannerStatus& s) {
  if (str(s.member_id()).empty() || s.islands() < 1 || s.islands() > mission::limits::kMaxIslandsPerMember) return;
  std::lock_guard lock(mutex_);
  auto& m = members_[str(s.member_id())];
  m.islands = s.islands();
  m.algorithms = {s.algorithms().begin(), s.algorithms().end()};
  m.last_seen = Clock::now();
}

std::optional<std::pair<msg::ErrorCode, std::string>> Estimator::admit(msg::PlanRequest& r) {
  if (const auto bad = dds::check_request(r)) return std::pair{bad->code, bad->message};
  apply_default_planner(r);
  if (!optim::find_algorithm(str(r.planner().algorithm())))
    return std::pair{msg::INVALID_PLANNER, "unknown algorithm or preset '" + str(r.planner().algorithm()) + "'"};
  // Options are the algorithm's to judge.
  try {
    std::map<std::string, double> params;
    for (const auto& p : r.planner().params()) params[str(p.name())] = p.value();
    optim::find_algorithm(str(r.planner().algorithm()))->check_params(params);
  } catch (const std::invalid_argument& e) {
    return std::pair{msg::INVALID_PLANNER, e.what()};
  }
  if (!world_) return std::pair{msg::NO_WORLD, "no world is served (start uavplan-world-model, or push one)"};
  if (r.world_version() != 0 && r.world_version() != world_->version())
    return std::pair{msg::INVALID_REQUEST, "world version " + std::to_string(r.world_version()) +
                                               " is not the one served (" + std::to_string(world_->version()) + ")"};
  if (const auto bad = dds::check_endpoints(r, world_->world())) return std::pair{bad->code, bad->message};
  // The mission file's limits hold for requests too: nothing a sample can
  // carry overflows a sample count or a memory budget downstream.
  try {
    mission::validate_mission(dds::mission_from_request(r, world_->world(), 1), "request");
  } catch (const std::exception& e) {
    return std::pair{msg::INVALID_REQUEST, std::string(e.what())};
  }
  return std::nullopt;
}

void Estimator::on_request(const msg::PlanRequest& request, const dds::fdds::SampleInfo& info) {
  // A replayed request whose deadline has passed is history; a deadline of 0
  // (or less) is no history but a bad request, and gets its error.
  if (stale_.before_start(info) || (request.deadline_s() > 0 && dds::StaleFilter::expired(info, request.deadline_s())))
    return;
  msg::PlanRequest r = request;
  std::lock_guard lock(mutex_);
  discount_own_pause(Clock::now());
  const std::string id = str(r.request_id());
  if (done_.count(id) || pending_.count(id) || held_.count(id)) return;  // each request is answered once
  admit_and_assign(std::move(r));
}

namespace {
// After a world model is killed and restarted, discovering the new one can
// take a lease duration (3 s) and then some: measured up to ~6 s here.
constexpr auto kWorldCatchUp = std::chrono::seconds(9);
// Just after this estimator starts, the planners' heartbeats may not have
// reached it yet: discovery takes up to an announcement period or two.
constexpr auto kDiscoveryGrace = std::chrono::seconds(3);
}  // namespace

std::optional<std::chrono::steady_clock::duration> Estimator::hold_for(const msg::PlanRequest& r) const {
  if (r.world_version() != 0 && (!world_ || r.world_version() > world_->version())) return kWorldCatchUp;
  if (Clock::now() - started_ < kDiscoveryGrace && !any_live_member(algorithm_for(r))) return kDiscoveryGrace;
  return std::nullopt;
}

std::string Estimator::planner_name_for(const msg::PlanRequest& r) const {
  const std::string requested = str(r.planner().preset());  // a request may name a preset alone
  return requested.empty() ? default_planner_name_ : requested;
}

std::string Estimator::algorithm_for(const msg::PlanRequest& r) const {
  const std::string named = str(r.planner().algorithm());
  if (!named.empty()) return named;
  const std::string name = planner_name_for(r);
  const planning::Preset* preset = planning::find_preset(name);
  return preset ? preset->algorithm : name;
}

void Estimator::apply_default_planner(msg::PlanRequest& r) const {
  if (!str(r.planner().algorithm()).empty()) return;
  const std::string name = planner_name_for(r);
  if (!planning::find_preset(name)) return r.planner().algorithm(name);
  // The same merge as `uavplan plan --preset`: one answer in process and in the pool.
  mission::PlannerSettings s;
  for (const auto& p : r.planner().params()) s.params[str(p.name())] = p.value();
  s = planning::with_preset(s, name, false);
  r.planner().algorithm(s.algorithm);
  r.planner().preset(s.preset);
  r.planner().params().clear();
  for (const auto& [key, value] : s.params) {
    msg::Param p;
    p.name(key);
    p.value(value);
    r.planner().params().push_back(p);
  }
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

bool Estimator::any_live_member(const std::string& algorithm) const {
  const auto now = Clock::now();
  return std::any_of(members_.begin(), members_.end(),
                     [&](const auto& m) { return m.second.live(now) && m.second.algorithms.count(algorithm) > 0; });
}

void Estimator::admit_and_assign(msg::PlanRequest r) {
  const std::string id = str(r.request_id());
  if (const auto hold = hold_for(r)) {
    const auto [held, first_time] = held_.try_emplace(id, r, Clock::now());
    const auto limit = std::min<Clock::duration>(
        *hold, std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(r.deadline_s())));
    if (Clock::now() - held->second.second < limit) return;  // sweep() tries again
  }
  held_.erase(id);
  if (const auto bad = admit(r)) return reject(r, bad->first, bad->second);
  assign(r);
}

void Estimator::assign(const msg::PlanRequest& r) {
  const auto now = Clock::now();
  msg::PlanAssignment a;
  a.request_id(str(r.request_id()));
  a.request(r);
  a.world_version(world_->version());
  a.world(world_->world());
  Pending p;
  uint32_t next = 0;
  for (const auto& [id, m] : members_) {  // sorted by id: every run numbers the ring the same way
    if (!m.live(now) || !m.algorithms.count(str(r.planner().algorithm()))) continue;
    msg::PoolMember pm;
    pm.member_id(id);
    pm.first_island(next);
    pm.islands(m.islands);
    a.members().push_back(pm);
    for (uint32_t i = 0; i < m.islands; ++i) p.island_owner[static_cast<int>(next + i)] = id;
    next += m.islands;
  }
  if (a.members().empty())
    return reject(r, msg::NO_PLANNERS, "no live planner runs '" + str(r.planner().algorithm()) + "'");
  a.total_islands(next);
  p.request = r;
  p.mission = dds::mission_from_request(r, world_->world(), static_cast<int>(next));
  p.started = now;
  p.deadline = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(r.deadline_s()));
  pending_[str(r.request_id())] = std::move(p);
  assignments_.write(a);
  spdlog::info("request {} from {}: {} islands on {} member(s)", str(r.request_id()), str(r.client_id()), next,
               a.members().size());
}

void Estimator::on_candidate(const msg::IslandCandidate& c) {
  std::lock_guard lock(mutex_);
  auto it = pending_.find(str(c.request_id()));
  if (it == pending_.end()) return;
  auto& p = it->second;
  const auto owner = p.island_owner.find(static_cast<int>(c.island()));
  if (owner == p.island_owner.end() || owner->second != str(c.member_id())) return;
  if (const auto bad = dds::check_candidate(c, static_cast<std::size_t>(3 * p.mission.planner.waypoints))) {
    spdlog::warn("request {}: dropped candidate from {}: {}", str(c.request_id()), str(c.member_id()), bad->message);
    p.island_owner.erase(owner);
  } else {
    p.candidates[static_cast<int>(c.island())] = c;
  }
  if (p.candidates.size() == p.island_owner.size()) finish(str(c.request_id()));
}

void Estimator::on_cancel(const msg::CancelRequest& cancel) {
  std::lock_guard lock(mutex_);
  auto it = pending_.find(str(cancel.request_id()));
  if (it == pending_.end() || str(it->second.request.client_id()) != str(cancel.client_id())) return;
  const msg::PlanRequest r = it->second.request;
  pending_.erase(it);
  reject(r, msg::CANCELED, "canceled by the client");
}

void Estimator::reject(const msg::PlanRequest& r, msg::ErrorCode code, const std::string& message) {
  msg::PlanResult result;
  result.request_id(str(r.request_id()));
  result.client_id(str(r.client_id()));
  result.code(code);
  result.message(message);
  result.algorithm(str(r.planner().algorithm()));
  result.preset(str(r.planner().preset()));
  result.seed(r.planner().seed());
  done_.insert(str(r.request_id()));
  results_.write(result);
  spdlog::info("request {}: {} ({})", str(r.request_id()), dds::to_string(code), message);
}

void Estimator::finish(const std::string& request_id) {
  auto node = pending_.extract(request_id);
  Pending& p = node.mapped();
  if (p.candidates.empty()) return reject(p.request, msg::TIMEOUT, "no island answered before the deadline");

  const bool ignored = p.request.energy_ignored();
  const cost::CostModel cost(p.mission, ignored ? 0.0 : p.mission.weights.energy);
  const planning::PathProblem problem(p.mission, cost, p.mission.planner.waypoints);
  std::vector<planning::ScoredPath> scored;
  std::vector<island::IslandResult> runs;
  for (const auto& [island, c] : p.candidates) {
    scored.push_back(planning::score_island_best(cost, island, problem.to_path(c.x().data())));
    island::IslandResult run;
    run.index = island;
    run.run.convergence = c.convergence();
    run.run.evaluations = c.evaluations();
    run.run.best = {c.x(), c.cost()};
    runs.push_back(std::move(run));
  }
  // The same finishing steps as in-process planning, so that both give one answer.
  const auto best = planning::finish_plan(p.mission, cost, scored);
  const auto combined = island::combine_islands(std::move(runs));
  const auto& chosen = p.candidates.at(best.island);

  msg::PlanResult result;
  result.request_id(str(p.request.request_id()));
  result.client_id(str(p.request.client_id()));
  result.code(best.cost.feasible ? msg::NONE : msg::NO_VALID_PATH);
  result.message(best.cost.feasible ? "" : "no island found a feasible path");
  result.cost(dds::breakdown_to_msg(best.cost));
  result.battery_margin_j(p.mission.vehicle.energy.e_max_j - best.cost.energy_J);
  for (const Vec3& q : best.path) {
    msg::Point3 m;
    m.x(q.x());
    m.y(q.y());
    m.z(q.z());
    result.waypoints().push_back(m);
  }
  result.speeds(best.speeds);
  result.convergence(combined.convergence);
  result.evaluations(combined.evaluations);
  result.wall_time_s(std::chrono::duration<double>(Clock::now() - p.started).count());
  result.algorithm(p.mission.planner.algorithm);
  result.preset(p.mission.planner.preset);
  result.seed(p.mission.planner.seed);
  result.islands(static_cast<uint32_t>(p.candidates.size()));
  result.member_id(str(chosen.member_id()));
  result.island(static_cast<uint32_t>(best.island));
  std::string stop = "completed";
  for (const auto& [island, c] : p.candidates)
    if (str(c.stop_reason()) != "completed") stop = str(c.stop_reason());
  if (p.candidates.size() < p.island_owner.size() && stop == "completed") stop = "partial";
  result.stop_reason(stop);
  double wait_ms = 0;
  std::uint64_t epochs = 0;
  for (const auto& [island, c] : p.candidates) {
    wait_ms += c.migration_wait_ms();
    epochs += c.migration_epochs();
  }
  result.migration_wait_ms_per_epoch(epochs > 0 ? wait_ms / static_cast<double>(epochs) : 0.0);
  done_.insert(str(p.request.request_id()));
  results_.write(result);
  spdlog::info("request {}: {} J_total {:.3f} from {} island {} ({} of {} islands)", str(p.request.request_id()),
               dds::to_string(result.code()), best.cost.J_total, str(chosen.member_id()), best.island,
               p.candidates.size(), p.island_owner.size());
}

void Estimator::on_set_default(const msg::SetDefaultPlanner& r, const dds::fdds::SampleInfo& info) {
  if (stale_.before_start(info)) return;
  if (!planning::is_planner_name(str(r.algorithm())))
    return spdlog::warn("set-default-planner: '{}' is neither an algorithm nor a preset", str(r.algorithm()));
  std::lock_guard lock(mutex_);
  default_planner_name_ = str(r.algorithm());
  msg::DefaultPlanner d;
  d.algorithm(default_planner_name_);
  d.version(++default_version_);
  default_planner_.write(d);
  spdlog::info("default planner is now {}", default_planner_name_);
  save_default_planner();
}

void Estimator::restore_default_planner() {
  if (state_file_.empty() || !std::filesystem::exists(state_file_)) return;
  std::string name;
  std::ifstream(state_file_) >> name;
  if (!planning::is_planner_name(name))
    return spdlog::warn("{}: '{}' is neither an algorithm nor a preset; the default planner stays {}", state_file_,
                        name, default_planner_name_);
  default_planner_name_ = name;
  spdlog::info("default planner {} (kept in {})", name, state_file_);
}

void Estimator::save_default_planner() const {
  if (state_file_.empty()) return;
  try {  // the new default holds either way; only its surviving a restart is lost
    io::write_file_atomically(state_file_, default_planner_name_ + "\n");
  } catch (const std::exception& e) {
    spdlog::warn("the default planner will not survive a restart: {}", e.what());
  }
}

void Estimator::sweep() {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  discount_own_pause(now);
  std::vector<std::string> ready;
  for (auto& [id, p] : pending_) {
    // A member gone silent will not send its islands: stop waiting for them.
    for (auto it = p.island_owner.begin(); it != p.island_owner.end();) {
      const auto m = members_.find(it->second);
      const bool gone = m == members_.end() || !m->second.live(now);
      if (!gone || p.candidates.count(it->first)) {
        ++it;
        continue;
      }
      spdlog::warn("request {}: {} silent for {} ms: no longer waiting for its island {}", id, it->second,
                   m == members_.end()
                       ? -1
                       : std::chrono::duration_cast<std::chrono::milliseconds>(now - m->second.last_seen).count(),
                   it->first);
      it = p.island_owner.erase(it);
    }
    if (p.candidates.size() == p.island_owner.size() || now >= p.deadline) ready.push_back(id);
  }
  for (const auto& id : ready) finish(id);
  std::vector<msg::PlanRequest> held;
  for (const auto& [id, waiting] : held_) held.push_back(waiting.first);
  for (auto& r : held) admit_and_assign(std::move(r));
}

void Estimator::run() {
  auto next_heartbeat = Clock::now();
  while (!dds::stop_requested()) {
    sweep();
    if (Clock::now() >= next_heartbeat) {
      std::string detail;
      {
        std::lock_guard lock(mutex_);
        detail = std::to_string(pending_.size()) + " request(s) in flight, default planner " + default_planner_name_;
      }
      heartbeat_.beat(detail);
      next_heartbeat += t::kHeartbeatPeriod;
    }
    dds::sleep_unless_stopped(std::chrono::milliseconds(20));
  }
}

}  // namespace uavplan::estimator
