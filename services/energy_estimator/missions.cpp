// Missions of several legs (issue 30): one request for the mission; the
// estimator chooses the order (planning/mission_legs.hpp, as in one
// process), sends each batch of legs into its own queue as requests of one
// leg, as many at once as the pool's islands hold, plans again a leg lost
// with its planner, and answers one MissionResult with every leg planned.
// Each mission runs on a thread of its own (at most max_missions): the
// order's reference routes are long work, and the legs' waits are long.
#include <spdlog/spdlog.h>

#include <deque>

#include "convert.hpp"
#include "estimator.hpp"
#include "uavplan/mission/mission_limits.hpp"

namespace uavplan::estimator {

namespace {

/// How often a leg is sent before its last answer stands.
constexpr int kLegAttempts = 3;
constexpr auto kWorldCatchUp = std::chrono::seconds(9);

/// The pool, not the leg, was at fault: send it again.
bool worth_again(const msg::PlanResult& r) {
  return r.code() == msg::NO_PLANNERS || r.code() == msg::TIMEOUT || r.code() == msg::BUSY ||
         (r.code() == msg::NONE && str(r.stop_reason()) == "partial");
}

/// A mission that ends without a plan: its code and why.
struct MissionFailure {
  msg::ErrorCode code;
  std::string message;
};

}  // namespace

struct Estimator::MissionRun {
  msg::MissionRequest request;  ///< the pool's default planner applied to its plan
  std::string client;           ///< the sender's identity: its legs count in its queue share
  Clock::time_point began = Clock::now();
  std::atomic<bool> cancel{false};
  std::atomic<bool> finished{false};  ///< its thread has nothing left to do
  std::thread thread;
  std::uint32_t sent_again = 0;
  std::uint32_t planned = 0;
  /// Every leg planned, by tour nodes: what the answer carries.
  std::map<std::pair<std::size_t, std::size_t>, msg::PlanResult> legs;
};

void Estimator::on_mission(const msg::MissionRequest& request, const dds::fdds::SampleInfo& info) {
  if (stale_.before_start(info)) return;
  msg::MissionRequest r = request;
  std::lock_guard lock(mutex_);
  const std::string id = str(r.plan().request_id());
  if (answered_.contains(id) || requests_.count(id) || missions_.count(id)) return;
  const auto refuse = [&](msg::ErrorCode code, const std::string& why) {
    msg::MissionResult result;
    result.request_id(id);
    result.client_id(str(r.plan().client_id()));
    result.code(code);
    result.message(dds::bounded(why, 511));
    mission_results_.write(result);
    if (std::isfinite(r.plan().deadline_s()) && r.plan().deadline_s() > 0) remember_answered(r.plan());
    spdlog::info("mission {}: {} ({})", id, dds::to_string(code), why);
  };
  if (auto bad = dds::check_mission_request(r)) return refuse(bad->code, bad->message);
  if (auto bad = check_alone(r.plan())) return refuse(bad->code, bad->message);
  join_finished_missions();
  if (missions_.size() >= options_.max_missions)
    return refuse(msg::BUSY, "the estimator plans its most missions at once (" + std::to_string(missions_.size()) +
                                 ", --max-missions): send it again later");
  auto run = std::make_shared<MissionRun>();
  run->request = r;
  run->client = dds::sender_identity(info);
  missions_.emplace(id, run);
  spdlog::info("mission {} from {}: {} points", id, str(r.plan().client_id()), r.visits().size());
  run->thread = std::thread([this, run] { run_mission(run); });
}

void Estimator::run_mission(const std::shared_ptr<MissionRun>& run) {
  const msg::PlanRequest& plan = run->request.plan();
  msg::MissionResult result;
  result.request_id(str(plan.request_id()));
  result.client_id(str(plan.client_id()));
  try {
    std::shared_ptr<const msg::WorldSnapshot> world;
    for (const auto until = Clock::now() + kWorldCatchUp; !world && !run->cancel;) {
      {
        std::lock_guard lock(mutex_);
        world = worlds_.find(plan.world_version());
        // The mission's own limits, on its first leg (a round trip's goal is
        // its start: no leg of its own); every leg is checked as it is sent.
        msg::PlanRequest first = plan;
        first.goal(run->request.visits().front().position());
        if (world)
          if (const auto bad = check_in_world(first, world->world())) throw MissionFailure{bad->code, bad->message};
      }
      if (!world && Clock::now() >= until)
        throw MissionFailure{msg::NO_WORLD, "the world the mission names never reached the estimator"};
      if (!world) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!world) throw MissionFailure{msg::CANCELED, "canceled by the client"};
    const mission::Mission m = dds::mission_from_mission_request(run->request, world->world());
    // The mission file's rules hold for a mission from DDS too, before any
    // leg is planned: visit points in the area, clear of the trees, apart.
    mission::validate_mission(m, "mission request");
    const auto done = planning::plan_legs(m, {plan.energy_ignored()},
                                          [&](const auto& legs) { return plan_legs_in_pool(*run, legs); });
    result.code(msg::NONE);
    for (const std::size_t v : done.order.visits) result.order().push_back(static_cast<std::uint32_t>(v));
    for (const auto& [nodes, leg] : run->legs) {
      msg::MissionLeg l;
      l.from_node(static_cast<std::uint32_t>(nodes.first));
      l.to_node(static_cast<std::uint32_t>(nodes.second));
      l.result(leg);
      result.legs().push_back(std::move(l));
    }
  } catch (const MissionFailure& f) {
    result.code(f.code);
    result.message(dds::bounded(f.message, 511));
  } catch (...) {
    const auto why = rejection_for(std::current_exception());
    result.code(why.code);
    result.message(dds::bounded(why.message, 511));
  }
  result.legs_sent_again(run->sent_again);
  result.wall_time_s(std::chrono::duration<double>(Clock::now() - run->began).count());
  finish_mission(*run, std::move(result));
}

std::vector<planning::PlanResult> Estimator::plan_legs_in_pool(MissionRun& run,
                                                               const std::vector<planning::LegRequest>& legs) {
  const msg::PlanRequest& plan = run.request.plan();
  std::vector<msg::PlanResult> answers(legs.size());
  std::vector<int> attempts(legs.size(), 0);
  std::vector<bool> done(legs.size(), false);
  std::deque<std::size_t> waiting;
  for (std::size_t k = 0; k < legs.size(); ++k) waiting.push_back(k);
  std::map<std::string, std::size_t> flying;  // leg request id -> leg
  std::size_t finished = 0;
  const auto progress = [&](std::size_t k, bool planned, const msg::PlanResult* r) {
    msg::MissionProgress p;
    p.request_id(str(plan.request_id()));
    p.client_id(str(plan.client_id()));
    p.leg(static_cast<std::uint32_t>(legs[k].index));
    p.from_node(static_cast<std::uint32_t>(legs[k].from));
    p.to_node(static_cast<std::uint32_t>(legs[k].to));
    p.planned(planned);
    if (r) p.J_total(r->cost().J_total()), p.member_id(str(r->member_id()));
    p.legs_planned(run.planned);
    p.legs_in_flight(static_cast<std::uint32_t>(flying.size()));
    mission_progress_.write(p);
  };
  std::unique_lock lock(mutex_);
  const auto send = [&](std::size_t k) {
    msg::PlanRequest r = plan;
    const std::string id = "leg-" + std::to_string(++jobs_) + "-of-" + str(plan.request_id()).substr(0, 40);
    r.request_id(id);
    r.start(dds::point_to_msg(legs[k].mission.start));
    r.goal(dds::point_to_msg(legs[k].mission.goal));
    flying[id] = k;
    ++attempts[k];
    leg_results_[id] = [&answers, k](const msg::PlanResult& a) { answers[k] = a; };
    progress(k, false, nullptr);
    accept(r, run.client, Clock::now(), std::chrono::duration<double>(options_.queue.max_wait).count());
  };
  while (finished < legs.size()) {
    for (auto it = flying.begin(); it != flying.end();) {
      if (leg_results_.count(it->first)) {
        ++it;
        continue;
      }
      const std::size_t k = it->second;
      it = flying.erase(it);
      // The last attempt's answer stands (a partial one is a plan all the same).
      if (worth_again(answers[k]) && attempts[k] < kLegAttempts) {
        ++run.sent_again;
        waiting.push_front(k);
        continue;
      }
      done[k] = true;
      ++finished;
      ++run.planned;
      progress(k, true, &answers[k]);
    }
    if (run.cancel || stopping_) {
      std::vector<msg::CancelRequest> cancels;
      for (const auto& [id, k] : flying) {
        reject(id, msg::CANCELED, "its mission was canceled");
        leg_results_.erase(id);
        cancels.emplace_back();
        cancels.back().request_id(id);
        cancels.back().client_id(str(plan.client_id()));
      }
      // Without the lock: this estimator reads the cancel topic too, and a
      // participant's own reader may take the sample inside the write.
      lock.unlock();
      for (const auto& c : cancels) leg_cancels_.write(c);
      throw MissionFailure{msg::CANCELED, "canceled by the client"};
    }
    const int pool = capacity(str(plan.planner().algorithm()), Clock::now());
    const int want = plan.islands() == 0 ? pool : std::min(static_cast<int>(plan.islands()), pool);
    const std::size_t window = static_cast<std::size_t>(std::max(1, want > 0 ? pool / want : 1));
    // Legs go into the queue only while it has room for them: the legs of the client's other missions
    // fill its share too (--max-per-client), and a leg refused BUSY for that, three times in a row, failed
    // a mission already admitted. Those wait here, and go as the pool takes the others.
    const auto room = [&] {
      return queue_.size() < queue_.limits().max_queued &&
             queue_.queued_by(run.client) < queue_.limits().max_per_client;
    };
    while (!waiting.empty() && flying.size() < window && room()) {
      send(waiting.front());
      waiting.pop_front();
    }
    if (finished < legs.size()) leg_answered_.wait_for(lock, std::chrono::milliseconds(100));
  }
  lock.unlock();
  std::vector<planning::PlanResult> out;
  for (std::size_t k = 0; k < legs.size(); ++k) {
    const auto& a = answers[k];
    const std::string name = "leg " + std::to_string(legs[k].index + 1) + " (" + legs[k].name + ")";
    if (a.code() != msg::NONE && a.code() != msg::NO_VALID_PATH)
      throw MissionFailure{a.code(), name + ": " + str(a.message())};
    if (a.waypoints().empty()) throw MissionFailure{msg::NO_VALID_PATH, name + ": " + str(a.message())};
    run.legs[{legs[k].from, legs[k].to}] = a;
    planning::PlanResult r = dds::plan_result_from_msg(a);
    r.energy_ignored = plan.energy_ignored();
    out.push_back(std::move(r));
  }
  return out;
}

void Estimator::finish_mission(MissionRun& run, msg::MissionResult result) {
  {
    std::lock_guard lock(mutex_);
    mission_results_.write(result);
    remember_answered(run.request.plan());
  }
  spdlog::info("mission {}: {} ({} legs planned, {} sent again, {:.2f} s){}", str(result.request_id()),
               dds::to_string(result.code()), run.planned, run.sent_again, result.wall_time_s(),
               str(result.message()).empty() ? "" : ": " + str(result.message()));
  run.finished = true;  // the last thing it does: join_finished_missions may now join it
}

void Estimator::cancel_mission(const std::string& id, const std::string& client) {
  const auto it = missions_.find(id);
  if (it == missions_.end() || str(it->second->request.plan().client_id()) != client) return;
  it->second->cancel = true;
  leg_answered_.notify_all();
}

void Estimator::join_finished_missions() {
  for (auto it = missions_.begin(); it != missions_.end();) {
    if (!it->second->finished) {
      ++it;
      continue;
    }
    it->second->thread.join();  // it has set `finished` last: it takes no lock again
    it = missions_.erase(it);
  }
}

void Estimator::stop_missions(const std::map<std::string, std::shared_ptr<MissionRun>>& missions) {
  for (const auto& [id, run] : missions) run->cancel = true;
  leg_answered_.notify_all();
  for (const auto& [id, run] : missions)
    if (run->thread.joinable()) run->thread.join();
}

}  // namespace uavplan::estimator
