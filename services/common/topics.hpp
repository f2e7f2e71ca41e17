#pragma once
// Every topic of the system with its QoS, in one place (docs/topics.md is the
// table of this file, with the reasons).
#include "dds_node.hpp"
#include "uavplan.h"

namespace uavplan::dds::topics {

struct Spec {
  const char* name;
  TopicQos qos;
};

// Latched state: late joiners must see the current value at once (the
// worlds: every one served, up to MAX_WORLDS).
inline constexpr Spec kWorld{"uavplan/world", {true, true, static_cast<int>(msg::MAX_WORLDS), true}};
inline constexpr Spec kDefaultPlanner{"uavplan/pool/default", {true, true, 1}};

// Commands and their replies. TRANSIENT_LOCAL so that a sample written just
// after matching is not lost (VOLATILE can drop it); readers ignore what is
// stale (expired, or not theirs) when history replays to them.
inline constexpr Spec kSetWorld{"uavplan/world/set", {true, true, 16, true}};
inline constexpr Spec kSetWorldReply{"uavplan/world/set_reply", {true, true, 64}};
inline constexpr Spec kClearanceRequest{"uavplan/clearance/request", {true, true, 64, true}};
inline constexpr Spec kClearanceReply{"uavplan/clearance/reply", {true, true, 64}};
inline constexpr Spec kPlanRequest{"uavplan/plan/request", {true, true, 256}};
inline constexpr Spec kPlanCancel{"uavplan/plan/cancel", {true, true, 256}};
// Assignments and candidates are taken at once; the depth only covers what
// a stalled or rejoining peer has still to acknowledge (an admitted request
// holds at most a member's islands). Fast DDS preallocates every slot of
// a history, so these depths are what a service's memory grows to.
inline constexpr Spec kPlanAssignment{"uavplan/plan/assignment", {true, true, 64, true}};
inline constexpr Spec kPlanCandidate{"uavplan/plan/candidate", {true, true, 128, true}};
inline constexpr Spec kPlanResult{"uavplan/plan/result", {true, true, 256, true}};
inline constexpr Spec kSetDefaultPlanner{"uavplan/pool/set_default", {true, true, 16}};
inline constexpr Spec kComparison{"uavplan/compare/report", {true, true, 256, true}};
inline constexpr Spec kMissionRequest{"uavplan/mission/request", {true, true, 64, true}};
inline constexpr Spec kMissionResult{"uavplan/mission/result", {true, true, 64, true}};

// The migration ring: both ends are matched long before a request runs, and
// a lost batch is what migration_timeout is for.
inline constexpr Spec kMigrants{"uavplan/plan/migrants", {true, false, 1024}};
// Progress: the newest value is all that matters.
inline constexpr Spec kFeedback{"uavplan/plan/feedback", {false, false, 64}};
// Where a queued request stands, about once a second: a lost one is followed by the next.
inline constexpr Spec kPlanStatus{"uavplan/plan/status", {false, false, 64}};
// Each leg of a mission sent and planned: the client's progress line.
inline constexpr Spec kMissionProgress{"uavplan/mission/progress", {false, false, 64}};
// Heartbeats (every 250 ms); a member silent for 3 s, the DDS lease, counts
// as gone. (1.5 s was too little: with dozens of clients discovering at once
// on two cores, a planner's heartbeat write took up to 0.5 s, and whole
// pools were given up on.)
inline constexpr Spec kPoolStatus{"uavplan/pool/status", {false, false, 8}};
inline constexpr Spec kServiceStatus{"uavplan/service/status", {false, false, 8}};

inline constexpr auto kHeartbeatPeriod = std::chrono::milliseconds(250);
inline constexpr auto kMemberTimeout = std::chrono::milliseconds(3000);

}  // namespace uavplan::dds::topics
