#include "planning_client.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "convert.hpp"
#include "service_main.hpp"
#include "stale.hpp"
#include "world_store.hpp"

namespace uavplan::dds {

namespace t = topics;
using Clock = std::chrono::steady_clock;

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
Clock::duration duration_s(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}
double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// With nothing else on the domain, no estimator is coming: say so soon.
constexpr auto kAloneWait = std::chrono::seconds(6);
// With other participants on it, discovery may be in progress: under the
// load of dozens of clients starting at once on two cores it took 10 s and
// more here. Wait up to this long for the estimator.
constexpr auto kDiscoveryWait = std::chrono::seconds(30);
}  // namespace

template <class Into, class Apply>
void PoolClient::keep(Into& into, Apply&& apply) {
  std::lock_guard lock(mutex_);
  apply(into);
  changed_.notify_all();
}

PoolClient::PoolClient(const NodeOptions& options)
    : client_id_(random_client_id()),
      node_(options),
      set_world_(node_.writer<msg::SetWorld, msg::SetWorldPubSubType>(t::kSetWorld.name, t::kSetWorld.qos)),
      requests_(node_.writer<msg::PlanRequest, msg::PlanRequestPubSubType>(t::kPlanRequest.name, t::kPlanRequest.qos)),
      cancels_(
          node_.writer<msg::CancelRequest, msg::CancelRequestPubSubType>(t::kPlanCancel.name, t::kPlanCancel.qos)) {
  // What every plan needs; the rest (the pool's members and default, the
  // comparator's reports, clearance queries) only when asked for: every
  // endpoint of a client is announced to every participant of the domain,
  // and dozens of clients starting at once make that the load.
  //
  // Joined again after a stall, the new request writer has none of what
  // the old one had not delivered: the requests still waiting go out again
  // (the estimator answers an id once).
  node_.on_rejoin([this] {
    std::vector<msg::PlanRequest> again;
    {
      std::lock_guard lock(mutex_);
      for (const auto& [id, r] : unanswered_) again.push_back(r);
    }
    for (const auto& r : again) requests_.write(r);
  });
  node_.reader<msg::WorldSnapshot, msg::WorldSnapshotPubSubType>(t::kWorld.name, t::kWorld.qos,
                                                                 [this](const msg::WorldSnapshot& w, const auto&) {
                                                                   keep(worlds_, [&](auto& m) {
                                                                     m[w.version()] = w;
                                                                     while (m.size() > 2 * msg::MAX_WORLDS)
                                                                       m.erase(m.begin());
                                                                   });
                                                                 });
  node_.reader<msg::SetWorldReply, msg::SetWorldReplyPubSubType>(
      t::kSetWorldReply.name, t::kSetWorldReply.qos, [this](const msg::SetWorldReply& r, const auto&) {
        if (str(r.client_id()) == client_id_) keep(set_replies_, [&](auto& m) { m[str(r.request_id())] = r; });
      });
  node_.reader<msg::PlanResult, msg::PlanResultPubSubType>(
      t::kPlanResult.name, t::kPlanResult.qos,
      [this](const msg::PlanResult& r, const auto& info) { on_result(r, info); });
  node_.reader<msg::PlanStatus, msg::PlanStatusPubSubType>(t::kPlanStatus.name, t::kPlanStatus.qos,
                                                           [this](const msg::PlanStatus& s, const auto&) {
                                                             if (str(s.client_id()) == client_id_)
                                                               keep(statuses_, [&](auto& m) {
                                                                 if (sent_.count(str(s.request_id())))
                                                                   m[str(s.request_id())] = s;
                                                               });
                                                           });
  node_.reader<msg::IslandFeedback, msg::IslandFeedbackPubSubType>(
      t::kFeedback.name, t::kFeedback.qos, [this](const msg::IslandFeedback& f, const auto&) {
        if (str(f.client_id()) == client_id_)
          keep(feedback_, [&](auto& m) {
            if (sent_.count(str(f.request_id()))) m[str(f.request_id())][f.island()] = {f.iteration(), f.best_cost()};
          });
      });
  node_.reader<msg::ServiceStatus, msg::ServiceStatusPubSubType>(t::kServiceStatus.name, t::kServiceStatus.qos,
                                                                 [this](const msg::ServiceStatus& s, const auto&) {
                                                                   keep(services_, [&](auto& m) {
                                                                     m[str(s.instance())] = s;
                                                                     heard_[str(s.instance())] = Clock::now();
                                                                   });
                                                                 });
}

void PoolClient::watch_pool() {
  std::call_once(pool_watched_, [this] {
    node_.reader<msg::PlannerStatus, msg::PlannerStatusPubSubType>(
        t::kPoolStatus.name, t::kPoolStatus.qos, [this](const msg::PlannerStatus& s, const auto&) {
          keep(planners_, [&](auto& m) { m[str(s.member_id())] = s; });
        });
    node_.reader<msg::DefaultPlanner, msg::DefaultPlannerPubSubType>(
        t::kDefaultPlanner.name, t::kDefaultPlanner.qos,
        [this](const msg::DefaultPlanner& d, const auto&) { keep(default_, [&](auto& v) { v = d; }); });
  });
}

void PoolClient::watch_comparisons() {
  std::call_once(comparisons_watched_, [this] {
    node_.reader<msg::ComparisonReport, msg::ComparisonReportPubSubType>(
        t::kComparison.name, t::kComparison.qos, [this](const msg::ComparisonReport& r, const auto&) {
          if (str(r.client_id()) == client_id_) keep(comparisons_, [&](auto& m) { m[str(r.request_id())] = r; });
        });
  });
}

void PoolClient::on_result(const msg::PlanResult& r, const fdds::SampleInfo& info) {
  if (str(r.client_id()) != client_id_) return;
  std::lock_guard lock(mutex_);
  const std::string id = str(r.request_id());
  // Only the first answer to a request this client sent is its result: any
  // other (a request it never sent, a second answer) is counted, not taken.
  // After a rejoin the estimator's history comes again to the new reader:
  // an answer written before it that was taken then is no second answer.
  if (received_.count(id) && source_ms(info) < node_.rejoined_ms()) return;
  if (!sent_.count(id) || received_.count(id)) {
    ++stray_results_;
    return;
  }
  received_.insert(id);
  unanswered_.erase(id);
  if (abandoned_.count(id)) return;  // it came after this client gave up on it: nobody waits for it
  results_.emplace(id, r);
  changed_.notify_all();
}

std::string PoolClient::next_request_id() { return client_id_ + "-" + std::to_string(++counter_); }

std::uint64_t PoolClient::ensure_world(const msg::WorldData& world, bool& pushed, std::string& note) {
  const std::uint64_t mine = world_version(world);
  // A world model that is up has its latched snapshots with us within a
  // discovery round; wait that long for ours among them.
  {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::seconds(2), [&] { return worlds_.count(mine) > 0; });
    // Ours is served, and the world model owns no other world of this
    // field (then its word decides, below): plan in ours, nothing pushed.
    const bool owned_other = std::any_of(worlds_.begin(), worlds_.end(), [&](const auto& w) {
      return w.second.owned() && w.first != mine && w.second.world().name() == world.name();
    });
    if (worlds_.count(mine) && !owned_other) return mine;
  }
  const auto reply = push_world(world, std::chrono::seconds(5));
  if (reply.code() == msg::TIMEOUT) return mine;  // no world model: the estimator will say NO_WORLD
  if (reply.code() != msg::NONE)
    throw std::invalid_argument("the world model refused the mission's world: " + str(reply.message()));
  pushed = reply.version() == mine;
  if (reply.version() != mine) note = str(reply.message());
  return reply.version();
}

std::string PoolClient::wait_for_estimator() {
  const auto began = Clock::now();
  // The estimator's own heartbeat, not just any reader of the request topic
  // (the comparator reads it too): a request written before the estimator
  // runs is one it would drop as older than itself.
  while (true) {
    const bool up = wait_for_service("energy-estimator", std::chrono::milliseconds(250));
    // Discovery matches each pair of endpoints on its own: with dozens of
    // clients starting at once, the estimator's result writer can reach this
    // client's reader many seconds after its request reader matched, and a
    // request sent then is answered where this client cannot hear it yet.
    const bool answers_reach_us = node_.writers_matched(t::kPlanResult.name) > 0;
    if (up && answers_reach_us && requests_.wait_for_readers(1, std::chrono::milliseconds(250))) {
      // Both readers of requests (estimator, comparator) may be up: with the
      // estimator's heartbeat here, its reader is matched or about to be.
      return "";
    }
    const auto waited = Clock::now() - began;
    const int others = node_.participants_seen();
    // Secured participants never talk to one without security: no use waiting for discovery.
    const int secured = node_.secured() ? 0 : node_.secured_participants_seen();
    if (secured > 0 && waited >= kAloneWait)
      return "no energy estimator answers on this domain: " + std::to_string(others) +
             " other participant(s) are on it, and " + std::to_string(secured) +
             " of them use DDS Security: this client needs an identity of theirs (deploy/render-profile --security "
             "DIR --identity NAME)";
    if ((others == 0 && waited >= kAloneWait) || waited >= kDiscoveryWait) {
      std::lock_guard lock(mutex_);
      std::string heard;
      for (const auto& [instance, s] : services_)
        if (fresh(s.heartbeat())) heard += (heard.empty() ? "" : ", ") + str(s.service());
      const std::string after = std::to_string(static_cast<int>(seconds(waited))) + " s";
      if (others == 0) return "no energy estimator is running on this domain (no other participant in " + after + ")";
      if (up && !answers_reach_us)
        return "the energy estimator is up, but its answers had not reached this client after " + after +
               " (its result writer not matched yet: discovery still in progress?)";
      if (up)
        return "the energy estimator is up, but its request reader had not matched this client after " + after +
               " (discovery still in progress?)";
      if (!heard.empty())
        return "no energy estimator is running on this domain (heard in " + after + ": " + heard + ")";
      return std::to_string(others) + " other participant(s) are on this domain, but none of their data reached " +
             "this client in " + after + " (discovery still in progress?)";
    }
  }
}

PlanOutcome PoolClient::plan(const mission::Mission& mission, const RequestOptions& options,
                             const std::function<void(int, int, double)>& progress, const std::atomic<bool>& cancel,
                             const QueueFn& queued, std::chrono::milliseconds slack) {
  PlanOutcome out;
  out.world_version = ensure_world(world_to_msg(mission), out.pushed_world, out.world_note);
  msg::PlanRequest request = request_from_mission(mission, next_request_id(), client_id_, options.energy_ignored);
  request.world_version(out.world_version);
  request.compare(options.compare);
  request.max_queue_s(options.max_queue_s);
  if (options.compare) watch_comparisons();
  out.result = send(request, progress, cancel, queued, slack);
  return out;
}

msg::PlanRequest PoolClient::request_for(const mission::Mission& mission, const RequestOptions& options,
                                         std::string* world_note) {
  bool pushed = false;
  std::string note;
  msg::PlanRequest request = request_from_mission(mission, next_request_id(), client_id_, options.energy_ignored);
  request.world_version(ensure_world(world_to_msg(mission), pushed, note));
  if (world_note) *world_note = note;
  request.compare(options.compare);
  request.max_queue_s(options.max_queue_s);
  return request;
}

bool PoolClient::submit(const msg::PlanRequest& request, std::string& why) {
  if (requests_.matched() == 0 || !wait_for_service("energy-estimator", std::chrono::milliseconds(0))) {
    why = wait_for_estimator();
    if (!why.empty()) return false;
  }
  {
    std::lock_guard lock(mutex_);
    sent_.insert(str(request.request_id()));
    unanswered_[str(request.request_id())] = request;
  }
  return requests_.write(request) || (why = "Fast DDS refused the sample", false);
}

std::map<std::string, msg::PlanResult> PoolClient::collect(const std::set<std::string>& ids, Clock::time_point until) {
  std::unique_lock lock(mutex_);
  return take_ready(lock, results_, ids, until);
}

double PoolClient::estimator_silence_s() const {
  double silence = INFINITY;
  for (const auto& [instance, s] : services_)
    if (str(s.service()) == "energy-estimator")
      silence = std::min(silence, seconds(Clock::now() - heard_.at(instance)));
  return silence;
}

msg::PlanResult PoolClient::send(const msg::PlanRequest& request, const std::function<void(int, int, double)>& progress,
                                 const std::atomic<bool>& cancel, const QueueFn& queued,
                                 std::chrono::milliseconds slack) {
  const std::string id = str(request.request_id());
  msg::PlanResult timed_out;
  timed_out.request_id(id);
  timed_out.client_id(client_id_);
  timed_out.code(msg::TIMEOUT);
  if (const std::string why = wait_for_estimator(); !why.empty()) {
    timed_out.message(why);
    return timed_out;
  }
  {
    std::lock_guard lock(mutex_);
    sent_.insert(id);
    unanswered_[id] = request;
  }
  requests_.write(request);

  // How long to wait: the deadline (it counts from admission) and the slack;
  // while the estimator says the request is queued, the time it may wait more.
  const double deadline_s = std::isfinite(request.deadline_s()) ? std::clamp(request.deadline_s(), 0.0, 86400.0) : 0.0;
  const auto sent_at = Clock::now();
  auto give_up = sent_at + duration_s(deadline_s) + slack;
  const int iterations = static_cast<int>(request.planner().iterations());
  bool cancel_sent = false;
  std::optional<msg::PlanStatus> last_status;
  auto last_status_at = sent_at;
  std::unique_lock lock(mutex_);
  while (!results_.count(id)) {
    if (Clock::now() >= give_up) {
      const double silence = estimator_silence_s();
      std::string why = "no result " + std::to_string(static_cast<int>(seconds(Clock::now() - sent_at))) +
                        " s after the request went out";
      if (last_status && last_status->state() == msg::REQUEST_QUEUED)
        why += "; the estimator last said it was queued (position " + std::to_string(last_status->position()) + ")";
      else if (last_status)
        why += "; the estimator admitted it " +
               std::to_string(static_cast<int>(seconds(Clock::now() - last_status_at))) + " s ago with a " +
               std::to_string(static_cast<int>(deadline_s)) + " s deadline";
      if (silence > 3)
        why += std::isinf(silence) ? "; no estimator heartbeat since"
                                   : "; the estimator has not been heard from for " +
                                         std::to_string(static_cast<int>(silence)) + " s (stalled, or stopped)";
      timed_out.message(why);
      abandoned_.insert(id);
      unanswered_.erase(id);
      statuses_.erase(id);
      feedback_.erase(id);
      return timed_out;
    }
    if (cancel && !cancel_sent) {
      lock.unlock();
      send_cancel(id);
      lock.lock();
      cancel_sent = true;
    }
    changed_.wait_for(lock, std::chrono::milliseconds(50));
    if (auto s = statuses_.find(id); s != statuses_.end()) {
      const msg::PlanStatus status = s->second;
      statuses_.erase(s);
      const bool changed = !last_status || last_status->state() != status.state() ||
                           last_status->position() != status.position() || last_status->queued() != status.queued();
      last_status = status;
      last_status_at = Clock::now();
      give_up = Clock::now() + slack + duration_s(status.deadline_s()) +
                (status.state() == msg::REQUEST_QUEUED ? duration_s(status.queue_left_s()) : Clock::duration{});
      if (changed && queued) {
        lock.unlock();
        queued(status);
        lock.lock();
      }
    }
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
  statuses_.erase(id);
  const msg::PlanResult result = results_.at(id);
  results_.erase(id);
  return result;
}

void PoolClient::send_cancel(const std::string& request_id) {
  msg::CancelRequest c;
  c.request_id(request_id);
  c.client_id(client_id_);
  cancels_.write(c);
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

msg::SetWorldReply PoolClient::push_world(const msg::WorldData& world, std::chrono::milliseconds timeout, bool owner) {
  msg::SetWorld request;
  request.world(world);
  request.owner(owner);
  return ask(set_world_, std::move(request), set_replies_, timeout);
}

msg::ClearanceReply PoolClient::clearance(const Path& path, double safety_radius_m, std::chrono::milliseconds timeout,
                                          std::uint64_t world_version) {
  msg::ClearanceRequest request;
  std::call_once(clearance_watched_, [this] {
    node_.reader<msg::ClearanceReply, msg::ClearanceReplyPubSubType>(
        t::kClearanceReply.name, t::kClearanceReply.qos, [this](const msg::ClearanceReply& r, const auto&) {
          if (r.client_id() == client_id_) keep(clearance_replies_, [&](auto& m) { m[str(r.request_id())] = r; });
        });
    clearance_requests_.emplace(node_.writer<msg::ClearanceRequest, msg::ClearanceRequestPubSubType>(
        t::kClearanceRequest.name, t::kClearanceRequest.qos));
  });
  request.safety_radius_m(safety_radius_m);
  request.world_version(world_version);
  for (const Vec3& p : path) request.path().push_back(point_to_msg(p));
  return ask(*clearance_requests_, std::move(request), clearance_replies_, timeout);
}

PoolView PoolClient::view(std::chrono::milliseconds listen) {
  watch_pool();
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
  watch_comparisons();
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
  watch_pool();
  std::call_once(set_default_made_, [this] {
    set_default_.emplace(node_.writer<msg::SetDefaultPlanner, msg::SetDefaultPlannerPubSubType>(
        t::kSetDefaultPlanner.name, t::kSetDefaultPlanner.qos));
  });
  if (!set_default_->wait_for_readers(1, std::chrono::seconds(3))) return false;
  msg::SetDefaultPlanner r;
  r.request_id(next_request_id());
  r.algorithm(algorithm);
  set_default_->write(r);
  std::unique_lock lock(mutex_);
  return changed_.wait_for(
      lock, timeout, [&] { return default_ && str(default_->algorithm()) == algorithm && default_->version() > 0; });
}

}  // namespace uavplan::dds
