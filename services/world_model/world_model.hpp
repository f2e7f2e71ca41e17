#pragma once
// uavplan-world-model: holds the worlds (fields) and serves them as latched
// snapshots, each versioned by its content (world_store.hpp); answers
// clearance queries with FCL, cross-checked against the closed form.
//
// Who owns a world (docs/architecture.md, "Worlds"): the world model owns
// the worlds it is given, from its --world file or an operator's update
// (`uavplan set-world`); a client's push adds the client's world beside them
// and never replaces one the world model owns. A push of a field the world
// model owns (the same name) with other content is answered with the owned
// version: the plan uses the world model's world, and the client is told.
#include <deque>
#include <list>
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
  ~WorldModel() { node_.stop_watching(); }  // its rejoin hook uses the writers
  WorldModel(const WorldModel&) = delete;
  WorldModel& operator=(const WorldModel&) = delete;
  /// Heartbeats until a stop is requested.
  void run();

 private:
  struct World {
    msg::WorldSnapshot snapshot;
    mission::Mission mission;  ///< the world part, for clearance
  };

  void on_set_world(const msg::SetWorld& request, const dds::fdds::SampleInfo& info);
  void on_clearance(const msg::ClearanceRequest& request, const dds::fdds::SampleInfo& info);
  /// What a push of `world` (by an operator when `owner`) makes of the served
  /// worlds; the reply's code, message and version. Mutex held.
  msg::SetWorldReply take(const msg::WorldData& world, bool owner, const std::string& source);
  /// Serves `world` (a new version): kept, the least recently pushed
  /// client world given up beyond MAX_WORLDS, and published. Mutex held.
  void serve(msg::WorldData world, std::uint64_t version, bool owned, const std::string& source);
  /// Publishes `w` again when it is no longer in the topic's history (what a
  /// late joiner is replayed). Mutex held.
  void keep_in_history(const World& w);
  World* find(std::uint64_t version);  // 0: the newest owned; mutex held
  // The FCL scene of `w` for this safety radius, built once per world and
  // radius (a broadphase tree over every tree). Mutex held.
  const world::FclClearance& fcl_scene(const World& w, double safety_radius_m);

  dds::NodeOptions options_;
  dds::StaleFilter stale_;
  std::mutex mutex_;
  std::list<World> worlds_;            ///< most recently pushed first; at most MAX_WORLDS
  std::uint64_t newest_owned_ = 0;     ///< what a request or query naming version 0 gets
  std::deque<std::uint64_t> history_;  ///< versions in the topic's history, newest last
  std::unique_ptr<world::FclClearance> fcl_;
  std::uint64_t fcl_version_ = 0;
  double fcl_radius_ = -1;
  dds::Node node_;
  dds::Writer<msg::WorldSnapshot> snapshots_;
  dds::Writer<msg::SetWorldReply> set_replies_;
  dds::Writer<msg::ClearanceReply> clearance_replies_;
  dds::ServiceHeartbeat heartbeat_;
};

}  // namespace uavplan::world_model
