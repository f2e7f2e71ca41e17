// The GCS client's side of a mission of several legs (issue 30): one
// MissionRequest, the estimator's progress per leg, a cancel for all legs,
// one MissionResult, never waited for without a bound.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "convert.hpp"
#include "planning_client.hpp"

namespace uavplan::dds {

namespace t = topics;
using Clock = std::chrono::steady_clock;

void PoolClient::watch_missions() {
  std::call_once(missions_watched_, [this] {
    mission_requests_.emplace(node_.writer<msg::MissionRequest, msg::MissionRequestPubSubType>(t::kMissionRequest.name,
                                                                                               t::kMissionRequest.qos));
    node_.reader<msg::MissionResult, msg::MissionResultPubSubType>(
        t::kMissionResult.name, t::kMissionResult.qos, [this](const msg::MissionResult& r, const auto&) {
          if (str(r.client_id()) != client_id_) return;
          {
            std::lock_guard lock(mutex_);
            const std::string id = str(r.request_id());
            if (missions_collected_.count(id) || (missions_sent_.count(id) && !mission_results_.emplace(id, r).second))
              ++stray_results_;
          }
          changed_.notify_all();
        });
    node_.reader<msg::MissionProgress, msg::MissionProgressPubSubType>(
        t::kMissionProgress.name, t::kMissionProgress.qos, [this](const msg::MissionProgress& p, const auto&) {
          if (str(p.client_id()) != client_id_) return;
          {
            std::lock_guard lock(mutex_);
            if (!missions_sent_.count(str(p.request_id()))) return;
            auto& list = mission_progress_[str(p.request_id())];
            if (list.size() < 4096) list.push_back(p);
          }
          changed_.notify_all();
        });
  });
}

bool PoolClient::submit_mission(const msg::MissionRequest& request, std::string& why, std::chrono::milliseconds slack) {
  watch_missions();
  if (mission_requests_->matched() == 0 || !wait_for_service("energy-estimator", std::chrono::milliseconds(0))) {
    why = wait_for_estimator();
    if (!why.empty()) return false;
    if (!mission_requests_->wait_for_readers(1, slack)) {
      why = "the estimator does not read missions (an older version?)";
      return false;
    }
  }
  {
    std::lock_guard lock(mutex_);
    missions_sent_.insert(str(request.plan().request_id()));
  }
  return mission_requests_->write(request) || (why = "Fast DDS refused the sample", false);
}

std::map<std::string, msg::MissionResult> PoolClient::collect_missions(const std::set<std::string>& ids,
                                                                       Clock::time_point until) {
  std::unique_lock lock(mutex_);
  auto got = take_ready(lock, mission_results_, ids, until);
  for (const auto& [id, result] : got) {
    mission_progress_.erase(id);
    missions_sent_.erase(id);
    missions_collected_.insert(id);
  }
  return got;
}

msg::MissionResult PoolClient::plan_mission(const mission::Mission& mission, const RequestOptions& options,
                                            const std::function<void(const msg::MissionProgress&)>& progress,
                                            const std::atomic<bool>& cancel, WorldPlannedIn& world,
                                            std::chrono::milliseconds slack) {
  watch_missions();
  const msg::PlanRequest plan = request_for(mission, options, &world.note);
  world.version = plan.world_version();
  const msg::MissionRequest request = mission_request_from(mission, plan);
  const std::string id = str(plan.request_id());
  msg::MissionResult timed_out;
  timed_out.request_id(id);
  timed_out.client_id(client_id_);
  timed_out.code(msg::TIMEOUT);
  if (std::string why; !submit_mission(request, why, slack)) {
    timed_out.message(why);
    return timed_out;
  }
  // A leg's time at most: its wait in the queue and its deadline; the
  // estimator says something (a leg sent, a leg planned) at least that often.
  const double deadline_s = std::isfinite(plan.deadline_s()) ? std::clamp(plan.deadline_s(), 0.0, 86400.0) : 0.0;
  const auto quiet_limit =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(deadline_s)) + slack;
  auto heard = Clock::now();
  bool cancel_sent = false;
  std::unique_lock lock(mutex_);
  while (!mission_results_.count(id)) {
    if (Clock::now() - heard >= quiet_limit) {
      timed_out.message("no word of the mission for " +
                        std::to_string(static_cast<int>(std::chrono::duration<double>(Clock::now() - heard).count())) +
                        " s (is the energy estimator still running?)");
      missions_sent_.erase(id);
      mission_progress_.erase(id);
      return timed_out;
    }
    if (cancel && !cancel_sent) {
      lock.unlock();
      send_cancel(id);
      lock.lock();
      cancel_sent = true;
    }
    changed_.wait_for(lock, std::chrono::milliseconds(50));
    if (auto p = mission_progress_.find(id); p != mission_progress_.end() && !p->second.empty()) {
      const auto news = std::move(p->second);
      p->second.clear();
      heard = Clock::now();
      lock.unlock();
      if (progress)
        for (const auto& n : news) progress(n);
      lock.lock();
    }
  }
  msg::MissionResult result = mission_results_.at(id);
  mission_results_.erase(id);
  mission_progress_.erase(id);
  missions_sent_.erase(id);
  return result;
}

}  // namespace uavplan::dds
