// A request's rounds: its plan prepared once (the routes, the margin), its
// islands assigned to pool members, and what they send scored into the
// result. The planning margin's hard round is decided here for every DDS
// request, by the rule in-process planning uses (planning/swarm_plan.hpp).
#include <spdlog/spdlog.h>

#include <random>

#include "convert.hpp"
#include "estimator.hpp"
#include "uavplan/island/archipelago.hpp"
#include "uavplan/optim/termination.hpp"

namespace uavplan::estimator {

namespace {
// A job id unique across estimator restarts: pool members remember the ids
// they ran, and a restarted estimator must not reuse one.
std::string job_id(std::uint64_t n) {
  static const std::uint64_t nonce = std::random_device{}() & 0xffffffu;
  char id[40];
  std::snprintf(id, sizeof id, "job-%06llx-%llu", static_cast<unsigned long long>(nonce),
                static_cast<unsigned long long>(n));
  return id;
}
}  // namespace

void Estimator::run_on_worker(std::function<void()> task) {
  tasks_.push_back(std::move(task));
  task_ready_.notify_one();
}

void Estimator::work() {
  std::unique_lock lock(mutex_);
  while (true) {
    task_ready_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
    if (stopping_) return;
    auto task = std::move(tasks_.front());
    tasks_.pop_front();
    lock.unlock();
    task();  // takes the mutex itself to commit
    lock.lock();
  }
}

void Estimator::prepare(const std::string& id, bool hard) {
  Request& q = requests_.at(id);
  q.stage = Stage::preparing;
  q.job = job_id(++jobs_);
  run_on_worker([this, id, job = q.job, request = q.request, world = q.world, islands = q.islands, hard,
                 previous = q.plan] {
    std::shared_ptr<const planning::SwarmPlan> plan;
    std::optional<dds::Rejection> refused;
    try {
      if (hard) {
        plan = std::make_shared<const planning::SwarmPlan>(planning::hard_round(*previous));
      } else {
        const auto mission = dds::mission_from_request(request, world->world(), islands);
        plan = std::make_shared<const planning::SwarmPlan>(planning::prepare_swarm(mission, request.energy_ignored()));
      }
    } catch (...) {
      refused = rejection_for(std::current_exception());
    }
    std::lock_guard lock(mutex_);
    const auto it = requests_.find(id);
    if (it == requests_.end() || it->second.job != job) return;  // answered meanwhile (canceled, late)
    if (refused && it->second.first) return answer(id, *it->second.first, false);
    if (refused) return reject(id, refused->code, refused->message);
    assign(it->second, std::move(plan));
  });
}

void Estimator::assign(Request& q, std::shared_ptr<const planning::SwarmPlan> plan) {
  const auto now = Clock::now();
  const std::string id = str(q.request.request_id());
  msg::PlanAssignment a;
  a.request_id(q.job);
  msg::PlanRequest request = q.request;
  request.planner(dds::planner_to_msg(plan->mission.planner));  // waypoints resolved; the round's margin option
  // Counted from now: the islands stop a little before it, so their
  // candidates reach this estimator in time.
  request.deadline_s(std::max(1e-3, std::chrono::duration<double>(q.deadline - now).count()));
  request.islands(static_cast<std::uint32_t>(q.islands));
  a.request(request);
  a.world_version(q.world->version());
  a.world(q.world->world());
  a.margin_m(plan->searched.margin_m);
  for (const auto& route : plan->seeds) a.routes().push_back(dds::route_to_msg(route));
  q.awaited.clear();
  q.owner.clear();
  q.candidates.clear();
  q.lost.clear();
  std::uint32_t next = 0;
  for (const auto& [member, count] : q.slots) {  // sorted by id: every run numbers the ring the same way
    const auto m = members_.find(member);
    if (m == members_.end() || !m->second.live(now)) continue;
    msg::PoolMember pm;
    pm.member_id(member);
    pm.first_island(next);
    pm.islands(static_cast<std::uint32_t>(count));
    a.members().push_back(pm);
    for (int i = 0; i < count; ++i) q.awaited[static_cast<int>(next) + i] = member;
    next += static_cast<std::uint32_t>(count);
  }
  if (a.members().empty()) {
    if (q.first) return answer(id, *q.first, false);
    return reject(id, msg::NO_PLANNERS, "every planner holding this request's islands went silent");
  }
  a.total_islands(next);
  q.owner = q.awaited;
  q.plan = std::move(plan);
  q.round += 1;
  q.round_started = now;
  q.stage = Stage::running;
  assignments_.write(a);
  spdlog::info("request {} from {}: round {} ({}), {} islands on {} member(s)", id, str(q.request.client_id()), q.round,
               q.job, next, a.members().size());
}

void Estimator::score(const std::string& id) {
  Request& q = requests_.at(id);
  q.stage = Stage::scoring;
  run_on_worker([this, id, job = q.job, plan = q.plan, candidates = q.candidates, owner = q.owner,
                 started = q.round_started, lost = q.lost] {
    Round round;
    round.assigned = static_cast<std::uint32_t>(owner.size());
    round.wall_s = std::chrono::duration<double>(Clock::now() - started).count();
    std::optional<dds::Rejection> failed;
    if (candidates.empty() && !lost.empty()) {
      std::string names;
      for (const auto& m : lost) names += (names.empty() ? "" : ", ") + m;
      failed = dds::Rejection{msg::NO_PLANNERS, "every planner running its islands went silent (" + names + ")"};
    } else if (candidates.empty()) {
      failed = dds::Rejection{msg::TIMEOUT, "no island answered before the deadline"};
    } else {
      std::vector<planning::IslandBest> bests;
      std::vector<island::IslandResult> runs;
      round.stop_reason = "completed";
      double wait_ms = 0;
      std::uint64_t epochs = 0;
      for (const auto& [island, c] : candidates) {
        bests.emplace_back(island, c.x());
        island::IslandResult run;
        run.index = island;
        run.run.convergence = c.convergence();
        run.run.evaluations = c.evaluations();
        run.run.best = {c.x(), c.cost()};
        runs.push_back(std::move(run));
        round.answered.push_back(static_cast<std::uint32_t>(island));
        if (str(c.stop_reason()) != "completed") round.stop_reason = str(c.stop_reason());
        wait_ms += c.migration_wait_ms();
        epochs += c.migration_epochs();
      }
      // Partial above all: the answer is not what the request's islands would make (the message says the rest).
      if (candidates.size() < owner.size()) {
        round.stopped_by = round.stop_reason == "completed" ? "" : round.stop_reason;
        round.stop_reason = "partial";
      }
      round.migration_wait_ms_per_epoch = epochs > 0 ? wait_ms / static_cast<double>(epochs) : 0.0;
      const auto combined = island::combine_islands(std::move(runs));
      round.convergence = combined.convergence;
      round.evaluations = combined.evaluations;
      try {
        round.best = planning::finish_swarm(*plan, bests);
        round.member = str(candidates.at(round.best.island).member_id());
      } catch (...) {
        failed = rejection_for(std::current_exception());
      }
    }
    std::lock_guard lock(mutex_);
    const auto it = requests_.find(id);
    if (it == requests_.end() || it->second.job != job) return;
    if (failed && it->second.first) return answer(id, *it->second.first, false);
    if (failed) return reject(id, failed->code, failed->message);
    finish_round(id, job, std::move(round));
  });
}

void Estimator::finish_round(const std::string& id, const std::string&, Round round) {
  Request& q = requests_.at(id);
  if (q.first) {  // the hard round: the better of the two, as in one process
    Round first = std::move(*q.first);
    const bool keep = planning::keep_first_round(first.best, round.best);
    Round& kept = keep ? first : round;
    const Round& other = keep ? round : first;
    kept.wall_s += other.wall_s;
    kept.evaluations += other.evaluations;
    return answer(id, kept, !keep);
  }
  // Planned with the margin and not flyable, or led round a detour: again at
  // the hard radius in what is left of the deadline (a round stopped early
  // by its deadline is not).
  if (round.stop_reason == "completed" && Clock::now() < q.deadline &&
      planning::needs_hard_round(*q.plan, round.best.cost)) {
    spdlog::info("request {}: planned again at the hard radius (the planning margin's result: flyable {}, {:.2f} m)",
                 id, round.best.cost.flyable, round.best.cost.length_m);
    q.first = std::move(round);
    return prepare(id, true);
  }
  answer(id, round, false);
}

}  // namespace uavplan::estimator
