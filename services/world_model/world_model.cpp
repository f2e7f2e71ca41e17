#include "world_model.hpp"

#include <spdlog/spdlog.h>

#include "convert.hpp"
#include "validation.hpp"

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
  if (initial) publish(std::move(*initial), "file");
  node_.reader<msg::SetWorld, msg::SetWorldPubSubType>(
      t::kSetWorld.name, t::kSetWorld.qos, [this](const msg::SetWorld& r, const auto& info) { on_set_world(r, info); });
  node_.reader<msg::ClearanceRequest, msg::ClearanceRequestPubSubType>(
      t::kClearanceRequest.name, t::kClearanceRequest.qos,
      [this](const msg::ClearanceRequest& r, const auto& info) { on_clearance(r, info); });
}

void WorldModel::publish(msg::WorldData world, const std::string& source) {
  std::lock_guard lock(mutex_);
  msg::WorldSnapshot snapshot;
  // Versions grow across restarts too: the wall clock in ms, or one more.
  const std::uint64_t previous = current_ ? current_->version() : 0;
  snapshot.version(std::max(previous + 1, dds::now_ms()));
  snapshot.source(source);
  snapshot.world(std::move(world));
  mission::Mission m;
  dds::world_from_msg(snapshot.world(), m);
  current_mission_ = std::move(m);
  current_ = std::move(snapshot);
  snapshots_.write(*current_);
  spdlog::info("serving world '{}' version {} ({} obstacles, from {})", str(current_->world().name()),
               current_->version(), current_->world().obstacles().size(), source);
}

void WorldModel::on_set_world(const msg::SetWorld& request, const dds::fdds::SampleInfo& info) {
  if (stale_.before_start(info)) return;
  msg::SetWorldReply reply;
  reply.request_id(str(request.request_id()));
  reply.client_id(str(request.client_id()));
  if (const auto rejection = dds::check_world(request.world())) {
    reply.code(rejection->code);
    reply.message(rejection->message);
    spdlog::warn("rejected world from {}: {}", str(request.client_id()), rejection->message);
  } else {
    publish(request.world(), str(request.client_id()));
    std::lock_guard lock(mutex_);
    reply.code(msg::NONE);
    reply.version(current_->version());
  }
  set_replies_.write(reply);
}

void WorldModel::on_clearance(const msg::ClearanceRequest& request, const dds::fdds::SampleInfo& info) {
  if (stale_.before_start(info)) return;
  msg::ClearanceReply reply;
  reply.request_id(str(request.request_id()));
  reply.client_id(str(request.client_id()));
  std::lock_guard lock(mutex_);
  if (!current_) {
    reply.code(msg::NO_WORLD);
    reply.message("no world is served");
  } else if (request.path().size() < 2 || request.path().size() > msg::MAX_PATH_POINTS ||
             !std::isfinite(request.safety_radius_m()) || request.safety_radius_m() < 0) {
    reply.code(msg::INVALID_REQUEST);
    reply.message("a clearance query needs 2..4096 points and a safety radius >= 0");
  } else {
    Path path;
    for (const auto& p : request.path()) path.emplace_back(p.x(), p.y(), p.z());
    const world::ClearanceChecker exact(current_mission_->world, request.safety_radius_m());
    const auto answer = world::cross_checked(fcl_scene(request.safety_radius_m()), exact, path);
    if (!answer.agree)
      spdlog::warn("clearance query {} from {}: {}; answered the cautious one", str(request.request_id()),
                   str(request.client_id()), answer.disagreement);
    reply.code(msg::NONE);
    reply.world_version(current_->version());
    reply.collision_free(answer.collision_free);
    reply.min_clearance_m(answer.min_clearance_m);
  }
  clearance_replies_.write(reply);
}

const world::FclClearance& WorldModel::fcl_scene(double safety_radius_m) {
  if (!fcl_ || fcl_version_ != current_->version() || fcl_radius_ != safety_radius_m) {
    fcl_ = std::make_unique<world::FclClearance>(current_mission_->world, safety_radius_m);
    fcl_version_ = current_->version();
    fcl_radius_ = safety_radius_m;
  }
  return *fcl_;
}

void WorldModel::run() {
  while (!dds::stop_requested()) {
    std::string detail = "no world";
    {
      std::lock_guard lock(mutex_);
      if (current_)
        detail = "world '" + str(current_->world().name()) + "' v" + std::to_string(current_->version()) + ", " +
                 std::to_string(current_->world().obstacles().size()) + " obstacles";
    }
    heartbeat_.beat(detail);
    dds::sleep_unless_stopped(t::kHeartbeatPeriod);
  }
}

}  // namespace uavplan::world_model
