#pragma once
// The MAVLink mission commands and frames uavplan writes and reads, by id,
// with their names (MAV_CMD_*, MAV_FRAME_*), declared once for the writers
// (mission_planner_wpl.cpp, gcs_formats.cpp) and the reader
// (vehicle_mission.cpp).
#include <string>

namespace uavplan::io::mavlink {

// Navigation commands: they move the vehicle or end the mission.
inline constexpr int kNavWaypoint = 16, kNavLoiterUnlimited = 17, kNavLoiterTurns = 18, kNavLoiterTime = 19,
                     kNavReturnToLaunch = 20, kNavLand = 21, kNavTakeoff = 22, kNavLoiterToAlt = 31,
                     kNavSplineWaypoint = 82, kNavGuidedEnable = 92, kNavDelay = 93, kNavPayloadPlace = 94;
// Commands of the mission's flow and of the vehicle's limits.
inline constexpr int kDoSetMode = 176, kDoJump = 177, kDoChangeSpeed = 178, kDoSetHome = 179, kDoParachute = 208,
                     kDoPauseContinue = 193, kJumpTag = 600, kDoJumpTag = 601;

// Frames of a position's altitude.
inline constexpr int kFrameGlobal = 0, kFrameGlobalRelativeAlt = 3, kFrameGlobalInt = 5, kFrameGlobalRelativeAltInt = 6,
                     kFrameGlobalTerrainAlt = 10, kFrameGlobalTerrainAltInt = 11;

/// Whether ArduCopter runs command `id` in a mission without moving the
/// vehicle for it: camera, gimbal, ROI, servo, relay, gripper, condition
/// and marker items a GCS adds around the waypoints.
bool moves_nothing(int id);

/// "NAV_WAYPOINT" for 16, "command 4242" for an id uavplan has no name for.
std::string command_name(int id);

}  // namespace uavplan::io::mavlink
