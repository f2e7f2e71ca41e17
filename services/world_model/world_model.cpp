#include "world_model.hpp"

#include <spdlog/spdlog.h>

#include "convert.hpp"
#include "validation.hpp"
#include "world_store.hpp"

namespace uavplan::world_model {

namespace t = dds::topics;

WorldModel::WorldModel(const dds::NodeOptions& options, std::optional<msg::WorldData> initial)
    : options_(options),
      node_(options),
      snapshots_(node_.writer<msg::WorldSnapshot, msg::WorldSnapshotPubSubType>(t::kWorld.name, t::kWorld.qos)),
      set_replies_(node_.writer<msg::SetWorldReply, msg::SetWorldReplyPubSubType>(t::kSetWorldReply.name,
                                                                                  t::kSetWorldReply.qos)),
      clearance_replies_(node_.writer<msg::ClearanceReply, msg::ClearanceReplyPubSubType>(t::kClearanceReply.name,
                                                                                          t::kClearanceReply.qos)),
      heartbeat_(node_, options.name, "world-model") {
  if (initial) {
    std::lock_guard lock(mutex_);
    take(*initial, true, "file");
  }
  // A new participant after a stall has an empty history: every world again.
  node_.on_rejoin([this] {
    std::lock_guard lock(mutex_);
    history_.clear();
    for (auto it = worlds_.rbegin(); it != worlds_.rend(); ++it) keep_in_history(*it);
  });
  node_.reader<msg::SetWorld, msg::SetWorldPubSubType>(
      t::kSetWorld.name, t::kSetWorld.qos, [this](const msg::SetWorld& r, const auto& info) { on_set_world(r, info); });
  node_.reader<msg::ClearanceRequest, msg::ClearanceRequestPubSubType>(
      t::kClearanceRequest.name, t::kClearanceRequest.qos,
      [this](const msg::ClearanceRequest& r, const auto& info) { on_clearance(r, info); });
}

WorldModel::World* WorldModel::find(std::uint64_t version) {
  if (version == 0) version = newest_owned_;
  for (auto& w : worlds_)
    if (w.snapshot.version() == version) return &w;
  return nullptr;
}

msg::SetWorldReply WorldModel::take(const msg::WorldData& world, bool owner, const std::string& source) {
  msg::SetWorldReply reply;
  reply.code(msg::NONE);
  const std::uint64_t version = dds::world_version(world);
  reply.version(version);
  const std::string name = str(world.name());
  if (World* same = find(version)) {
    if (!(same->snapshot.world() == world)) {  // a hash collision: never serve one for the other
      reply.code(msg::INVALID_REQUEST);
      reply.message("another world has this world's version; not served");
      return reply;
    }
    // The same world pushed again: nothing changes (an operator's push makes it the world model's own).
    if (owner && !same->snapshot.owned()) {
      same->snapshot.owned(true);
      same->snapshot.source(source);
      newest_owned_ = version;
      snapshots_.write(same->snapshot);
      history_.push_back(version);
    } else {
      keep_in_history(*same);
    }
    return reply;
  }
  World* owned = nullptr;
  for (auto& w : worlds_)
    if (w.snapshot.owned() && str(w.snapshot.world().name()) == name) owned = &w;
  if (owned && !owner) {
    // The field is the world model's: a client's copy does not replace it.
    reply.version(owned->snapshot.version());
    reply.message("the world model owns field '" + name + "' (from " + str(owned->snapshot.source()) +
                  "), which differs from this copy (" + dds::world_difference(owned->snapshot.world(), world) +
                  "): plans use the world model's");
    keep_in_history(*owned);
    spdlog::info("{} pushed a copy of owned field '{}' that differs ({}): kept v{}", source, name,
                 dds::world_difference(owned->snapshot.world(), world), owned->snapshot.version());
    return reply;
  }
  if (owned) worlds_.remove_if([&](const World& w) { return &w == owned; });  // an operator's update
  const std::size_t kept_owned = static_cast<std::size_t>(
      std::count_if(worlds_.begin(), worlds_.end(), [](const World& w) { return w.snapshot.owned(); }));
  if (!owner && kept_owned >= msg::MAX_WORLDS) {
    reply.code(msg::BUSY);
    reply.message("the world model serves " + std::to_string(kept_owned) + " worlds of its own (the most it keeps)");
    return reply;
  }
  serve(world, version, owner, source);
  return reply;
}

void WorldModel::serve(msg::WorldData world, std::uint64_t version, bool owned, const std::string& source) {
  World w;
  w.snapshot.version(version);
  w.snapshot.source(source);
  w.snapshot.owned(owned);
  w.snapshot.world(std::move(world));
  dds::world_from_msg(w.snapshot.world(), w.mission);
  worlds_.push_front(std::move(w));
  if (owned) newest_owned_ = version;
  // Bounded: the least recently pushed client world goes first.
  while (worlds_.size() > msg::MAX_WORLDS) {
    auto victim = std::find_if(worlds_.rbegin(), worlds_.rend(), [](const World& x) { return !x.snapshot.owned(); });
    if (victim == worlds_.rend()) victim = worlds_.rbegin();
    spdlog::info("no longer serving world '{}' v{}", str(victim->snapshot.world().name()), victim->snapshot.version());
    worlds_.erase(std::next(victim).base());
  }
  const auto& served = worlds_.front().snapshot;
  snapshots_.write(served);
  history_.push_back(version);
  while (history_.size() > msg::MAX_WORLDS) history_.pop_front();
  spdlog::info("serving world '{}' v{} ({} obstacles, from {}{})", str(served.world().name()), version,
               served.world().obstacles().size(), source, owned ? ", owned" : "");
}

void WorldModel::keep_in_history(const World& w) {
  if (std::find(history_.begin(), history_.end(), w.snapshot.version()) != history_.end()) return;
  snapshots_.write(w.snapshot);
  history_.push_back(w.snapshot.version());
  while (history_.size() > msg::MAX_WORLDS) history_.pop_front();
}

void WorldModel::on_set_world(const msg::SetWorld& request, const dds::fdds::SampleInfo& info) {
  if (stale_.before_start(info)) return;
  msg::SetWorldReply reply;
  if (const auto rejection = dds::check_world(request.world())) {
    reply.code(rejection->code);
    reply.message(rejection->message);
    spdlog::warn("rejected world from {}: {}", str(request.client_id()), rejection->message);
  } else {
    std::lock_guard lock(mutex_);
    reply = take(request.world(), request.owner(), str(request.client_id()));
  }
  reply.request_id(str(request.request_id()));
  reply.client_id(str(request.client_id()));
  set_replies_.write(reply);
}

void WorldModel::on_clearance(const msg::ClearanceRequest& request, const dds::fdds::SampleInfo& info) {
  if (stale_.before_start(info)) return;
  msg::ClearanceReply reply;
  reply.request_id(str(request.request_id()));
  reply.client_id(str(request.client_id()));
  std::lock_guard lock(mutex_);
  const World* w = find(request.world_version());
  if (!w) {
    reply.code(msg::NO_WORLD);
    reply.message(request.world_version() == 0
                      ? "no world is served"
                      : "world v" + std::to_string(request.world_version()) + " is not served");
  } else if (request.path().size() < 2 || request.path().size() > msg::MAX_PATH_POINTS ||
             !std::isfinite(request.safety_radius_m()) || request.safety_radius_m() < 0) {
    reply.code(msg::INVALID_REQUEST);
    reply.message("a clearance query needs 2..4096 points and a safety radius >= 0");
  } else {
    Path path;
    for (const auto& p : request.path()) path.emplace_back(p.x(), p.y(), p.z());
    const world::ClearanceChecker exact(w->mission.world, request.safety_radius_m());
    const auto answer = world::cross_checked(fcl_scene(*w, request.safety_radius_m()), exact, path);
    if (!answer.agree)
      spdlog::warn("clearance query {} from {}: {}; answered the cautious one", str(request.request_id()),
                   str(request.client_id()), answer.disagreement);
    reply.code(msg::NONE);
    reply.world_version(w->snapshot.version());
    reply.collision_free(answer.collision_free);
    reply.min_clearance_m(answer.min_clearance_m);
  }
  clearance_replies_.write(reply);
}

const world::FclClearance& WorldModel::fcl_scene(const World& w, double safety_radius_m) {
  if (!fcl_ || fcl_version_ != w.snapshot.version() || fcl_radius_ != safety_radius_m) {
    fcl_ = std::make_unique<world::FclClearance>(w.mission.world, safety_radius_m);
    fcl_version_ = w.snapshot.version();
    fcl_radius_ = safety_radius_m;
  }
  return *fcl_;
}

void WorldModel::run() {
  while (!dds::stop_requested()) {
    std::string detail = "no world";
    {
      std::lock_guard lock(mutex_);
      // The newest owned world first (what `status` shows), then how many more.
      const World* first = find(0);
      if (!first && !worlds_.empty()) first = &worlds_.front();
      if (first)
        detail = "world '" + str(first->snapshot.world().name()) + "' v" + std::to_string(first->snapshot.version()) +
                 ", " + std::to_string(first->snapshot.world().obstacles().size()) + " obstacles" +
                 (first->snapshot.owned() ? "" : " (a client's)") +
                 (worlds_.size() > 1 ? ", " + std::to_string(worlds_.size() - 1) + " more" : "");
    }
    heartbeat_.beat(detail);
    dds::sleep_unless_stopped(t::kHeartbeatPeriod);
  }
}

}  // namespace uavplan::world_model
