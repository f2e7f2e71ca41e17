#pragma once
// uavplan-world-model: holds the world and serves it as a latched, versioned
// snapshot; replaces it on request; answers exact clearance queries.
#include <mutex>
#include <optional>

#include "service_heartbeat.hpp"
#include "stale.hpp"
#include "topics.hpp"
#include "uavplan.h"
#include "uavplan/mission/mission.hpp"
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

  dds::NodeOptions options_;
  dds::StaleFilter stale_;
  std::mutex mutex_;
  std::optional<msg::WorldSnapshot> current_;
  std::optional<mission::Mission> current_mission_;  // the world part, for clearance
  dds::Node node_;
  dds::Writer<msg::WorldSnapshot> snapshots_;
  dds::Writer<msg::SetWorldReply> set_replies_;
  dds::Writer<msg::ClearanceReply> clearance_replies_;
  dds::ServiceHeartbeat heartbeat_;
};

}  // namespace uavplan::world_model
