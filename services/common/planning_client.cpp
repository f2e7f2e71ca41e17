#include "planning_client.hpp"

#include <algorithm>
#include <random>

#include "convert.hpp"
#include "service_main.hpp"

namespace uavplan::dds {

namespace t = topics;

namespace {
std::string random_client_id() {
  std::random_device rd;  // ids only; nothing an algorithm sees
  std::mt19937_64 rng(rd());
  char id[32];
  std::snprintf(id, sizeof id, "gcs-%012llx", static_cast<unsigned long long>(rng() & 0xffffffffffffULL));
  return id;
}
// A heartbeat (sender's wall clock, ms) within the last 2 s: the sender is up.
bool fresh(std::uint64_t heartbeat_ms) { return heartbeat_ms + 2000 >= now_ms(); }
}  // namespace

PoolClient::PoolClient(const NodeOptions& options)
    : client_id_(random_client_id()),
      node_(options),
      set_world_(node_.writer<msg::SetWorld, msg::SetWorldPubSubType>(t::kSetWorld.name, t::kSetWorld.qos)),
      requests_(node_.writer<msg::PlanRequest, msg::PlanRequestPubSubType>(t::kPlanRequest.name, t::kPlanRequest.qos)),
      cancels_(node_.writer<msg::CancelRequest, msg::CancelRequestPubSubType>(t::kPlanCancel.name, t::kPlanCancel.qos)),
      set_default_(node_.writer<msg::SetDefaultPlanner, msg::SetDefaultPlannerPubSubType>(t::kSetDefaultPlanner.name,
                                                                                          t::kSetDefaultPlanner.qos)),
      clearance_requests_(node_.writer<msg::ClearanceRequest, msg::ClearanceRequestPubSubType>(
          t::kClearanceRequest.name, t::kClearanceRequest.qos)) {
  const auto keep = [this](auto& into, auto&& apply) {
    std::lock_guard lock(mutex_);
    apply(into);
    changed_.notify_all();
  };
  node_.reader<msg::WorldSnapshot, msg::WorldSnapshotPubSubType>(
      t::kWorld.name, t::kWorld.qos,
      [=, this](const msg::WorldSnapshot& w, const auto&) { keep(world_, [&](auto& v) { v = w; }); });
  node_.reader<msg::SetWorldReply, msg::SetWorldReplyPubSubType>(
      t::kSetWorldReply.name, t::kSetWorldReply.qos, [=, this](const msg::SetWorldReply& r, const auto&) {
        if (str(r.client_id()) == client_id_) keep(set_replies_, [&](auto& m) { m[str(r.request_id())] = r; });
      });
  node_.reader<msg::ClearanceReply, msg::ClearanceReplyPubSubType>(
      t::kClearanceReply.name, t::kClearanceReply.qos, [=, this](const msg::ClearanceReply& r, const auto&) {
        if (r.client_id() == client_id_) keep(clearance_replies_, [&](auto& m) { m[str(r.request_id())] = r; });
      });
  node_.reader<msg::PlanResult, msg::PlanResultPubSubType>(
      t::kPlanResult.name, t::kPlanResult.qos, [=, this](const msg::PlanResult& r, const auto&) {
        if (str(r.client_id()) == client_id_) keep(results_, [&](auto& m) { m.emplace(str(r.request_id()), r); });
      });
  node_.reader<msg::IslandFeedback, msg::IslandFeedbackPubSubType>(
      t::kFeedback.name, t::kFeedback.qos, [=, this](const msg::IslandFeedback& f, const auto&) {
        if (str(f.client_id()) == client_id_)
          keep(feedback_, [&](auto& m) { m[str(f.request_id())][f.island()] = {f.iteration(), f.best_cost()}; });
      });
  node_.reader<msg::PlannerStatus, msg::PlannerStatusPubSubType>(
      t::kPoolStatus.name, t::kPoolStatus.qos, [=, this](const msg::PlannerStatus& s, const auto&) {
        keep(planners_, [&](auto& m) { m[str(s.member_id())] = s; });
      });
  node_.reader<msg::ServiceStatus, msg::ServiceStatusPubSubType>(
      t::kServiceStatus.name, t::kServiceStatus.qos, [=, this](const msg::ServiceStatus& s, const auto&) {
        keep(services_, [&](auto& m) { m[str(s.instance())] = s; });
      });
  node_.reader<msg::ComparisonReport, msg::ComparisonReportPubSubType>(
      t::kComparison.name, t::kComparison.qos, [=, this](const msg::ComparisonReport& r, const auto&) {
        if (str(r.client_id()) == client_id_) keep(comparisons_, [&](auto& m) { m[str(r.request_id())] = r; });
      });
  node_.reader<msg::DefaultPlanner, msg::DefaultPlannerPubSubType>(
      t::kDefaultPlanner.name, t::kDefaultPlanner.qos,
      [=, this](const msg::DefaultPlanner& d, const auto&) { keep(default_, [&](auto& v) { v = d; }); });
}

std::string PoolClient::next_request_id() { return client_id_ + "-" + std::to_string(++counter_); }

std::uint64_t PoolClient::ensure_world(const msg::WorldData& world, bool& pushed) {
  // A world model that is up has its latched snapshot with us within a
  // discovery round; wait that long for it.
  {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::seconds(2), [&] { return world_.has_value(); });
    if (world_ && same_world(world_->world(), world)) return world_->version();
  }
  const auto reply = push_world(world, std::chrono::seconds(5));
  if (reply.code() == msg::TIMEOUT) return 0;  // no world model: the estimator will say NO_WORLD
  pushed = true;
  if (reply.code() != msg::NONE)
    throw std::invalid_argument("the world model refused the mission's world: " + str(reply.message()));
  // Requests name the version, so wait until the estimator can know it too.
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, std::chrono::seconds(2), [&] { return world_ && world_->version() >= reply.version(); });
  return reply.version();
}

PlanOutcome PoolClient::plan(const mission::Mission& mission, const RequestOptions& options,
                             const std::function<void(int, int, double)>& progress, const std::atomic<bool>& cancel,
                             std::chrono::milliseconds slack) {
  PlanOutcome out;
  out.world_version = ensure_world(world_to_msg(mission), out.pushed_world);
  msg::PlanRequest request = request_from_mission(mission, next_request_id(), client_id_, options.energy_ignored);
  request.world_version(out.world_version);
  request.compare(options.compare);
  const auto wait =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::duration<double>(mission.planner.deadline_s));
  out.result = send(request, wait + slack, progress, cancel);
  return out;
}

msg::PlanResult PoolClient::send(const msg::PlanRequest& request, std::chrono::milliseconds timeout,
                                 const std::function<void(int, int, double)>& progress,
                                 const std::atomic<bool>& cancel) {
  const std::string id = str(request.request_id());
  msg::PlanResult timed_out;
  timed_out.request_id(id);
  timed_out.client_id(client_id_);
  timed_out.code(msg::TIMEOUT);
  // The estimator's own heartbeat, not just any reader of the request topic
  // (the comparator reads it too): a request written before the estimator
  // runs is one it would drop as older than itself. 6 s covers an estimator
  // started with the client, and its discovery.
  if (!wait_for_service("energy-estimator", std::chrono::seconds(6)) ||
      !requests_.wait_for_readers(1, std::chrono::seconds(3))) {
    const int others = node_.participants_seen();
    timed_out.message(others == 0 ? std::string("no energy estimator is running on this domain (no heartbeat for 6 s)")
                                  : "no energy estimator answers on this domain, though " + std::to_string(others) +
                                        " other participant(s) are on it: if they use DDS Security, this client "
                                        "needs an identity of theirs (deploy/render-profile --security DIR "
                                        "--identity NAME)");
    return timed_out;
  }
  {
    std::lock_guard lock(mutex_);
    sent_.insert(id);
  }
  requests_.write(request);

  const auto give_up = std::chrono::steady_clock::now() + timeout;
  const int iterations = static_cast<int>(request.planner().iterations());
  bool cancel_sent = false;
  std::unique_lock lock(mutex_);
  while (!results_.count(id)) {
    if (std::chrono::steady_clock::now() >= give_up) {
      timed_out.message("no result before the deadline");
      return timed_out;
    }
    if (cancel && !cancel_sent) {
      msg::CancelRequest c;
      c.request_id(id);
      c.client_id(client_id_);
      lock.unlock();
      cancels_.write(c);
      lock.lock();
      cancel_sent = true;
    }
    changed_.wait_for(lock, std::chrono::milliseconds(50));
    if (progress && feedback_.count(id)) {
      std::uint32_t slowest = UINT32_MAX;
      double best = INFINITY;
      for (const auto& [island, f] : feedback_[id]) {
        slowest = std::min(slowest, f.first);
        best = std::min(best, f.second);
      }
      lock.unlock();
      progress(static_cast<int>(slowest), iterations, best);
      lock.lock();
    }
  }
  feedback_.erase(id);
  return results_.at(id);
}

template <class Reply, class Request>
Reply PoolClient::ask(Writer<Request>& writer, Request request, const std::map<std::string, Reply>& replies,
                      std::chrono::milliseconds timeout) {
  Reply reply;
  reply.code(msg::TIMEOUT);
  if (!writer.wait_for_readers(1, std::chrono::seconds(3))) return reply;
  const std::string id = next_request_id();
  request.request_id(id);
  request.client_id(client_id_);
  writer.write(request);
  std::unique_lock lock(mutex_);
  if (changed_.wait_for(lock, timeout, [&] { return replies.count(id) > 0; })) reply = replies.at(id);
  return reply;
}

msg::SetWorldReply PoolClient::push_world(const msg::WorldData& world, std::chrono::milliseconds timeout) {
  msg::SetWorld request;
  request.world(world);
  return ask(set_world_, std::move(request), set_replies_, timeout);
}

msg::ClearanceReply PoolClient::clearance(const Path& path, double safety_radius_m, std::chrono::milliseconds timeout) {
  msg::ClearanceRequest request;
  request.safety_radius_m(safety_radius_m);
  for (const Vec3& p : path) {
    msg::Point3 q;
    q.x(p.x());
    q.y(p.y());
    q.z(p.z());
    request.path().push_back(q);
  }
  return ask(clearance_requests_, std::move(request), clearance_replies_, timeout);
}

PoolView PoolClient::view(std::chrono::milliseconds listen) {
  std::this_thread::sleep_for(listen);
  std::lock_guard lock(mutex_);
  PoolView v;
  for (const auto& [id, s] : planners_)
    if (fresh(s.heartbeat())) v.planners.push_back(s);
  for (const auto& [id, s] : services_)
    if (fresh(s.heartbeat())) v.services.push_back(s);
  if (default_) v.default_planner = str(default_->algorithm());
  return v;
}

std::optional<msg::ComparisonReport> PoolClient::comparison(const std::string& request_id,
                                                            std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!changed_.wait_for(lock, timeout, [&] { return comparisons_.count(request_id) > 0; })) return std::nullopt;
  return comparisons_.at(request_id);
}

bool PoolClient::wait_for_service(const std::string& service, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] {
    return std::any_of(services_.begin(), services_.end(), [&](const auto& entry) {
      return str(entry.second.service()) == service && fresh(entry.second.heartbeat());
    });
  });
}

bool PoolClient::set_default_planner(const std::string& algorithm, std::chrono::milliseconds timeout) {
  if (!set_default_.wait_for_readers(1, std::chrono::seconds(3))) return false;
  msg::SetDefaultPlanner r;
  r.request_id(next_request_id());
  r.algorithm(algorithm);
  set_default_.write(r);
  std::unique_lock lock(mutex_);
  return changed_.wait_for(
      lock, timeout, [&] { return default_ && str(default_->algorithm()) == algorithm && default_->version() > 0; });
}

}  // namespace uavplan::dds
