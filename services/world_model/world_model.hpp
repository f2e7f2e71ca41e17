#pragma once
// uavplan-world-model: holds the world and serves it as a latched, versioned
// snapshot; replaces it on request; answers clearance queries with FCL,
// cross-checked against the closed form.
#include <memory>
#include <mutex>
#include <optional>

#include "service_heartbeat.hpp"
#include "stale.hpp"
#include "topics.hpp"
#include "uavplan.h"
#include "uavplan/mission/mission.hpp"
#include "uavplan/world/fcl_clearance.hpp"
#include "uavplanPubSubTypes.h"

namespace uavplan::world_model {

class WorldModel {
 public:
  WorldModel(const dds::NodeOptions& options, std::optional<msg::WorldData> initial);
  /// Heartbeats until a stop is requested.
  void run();

 private:
  void publish(msg::WorldData world, const std::string& source);
  void on_set_world(const msg::SetWorld& request, const dds::fdds::SampleInfo& info);
  void on_clearance(const msg::ClearanceRequest& request, const dds::fdds::SampleInfo& info);
  // The FCL scene of the served world for this safety radius, built once
  // per world version and radius (a broadphase tree over every tree).
  const world::FclClearance& fcl_scene(double safety_radius_m);

  dds::NodeOptions options_;
  dds::StaleFilter stale_;
  std::mutex mutex_;
  std::optional<msg::WorldSnapshot> current_;
  std::optional<mission::Mission> current_mission_;  // the world part, for clearance
  std::unique_ptr<world::FclClearance> fcl_;
  unsigned long long fcl_version_ = 0;
  double fcl_radius_ = -1;
  dds::Node node_;
  dds::Writer<msg::WorldSnapshot> snapshots_;
  dds::Writer<msg::SetWorldReply> set_replies_;
  dds::Writer<msg::ClearanceReply> clearance_replies_;
  dds::ServiceHeartbeat heartbeat_;
};

}  // namespace uavplan::world_model
