#include "uavplan/io/mavlink_commands.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace uavplan::io::mavlink {

namespace {

// The commands ArduCopter runs in a mission without moving the vehicle:
// conditions (they delay the DO items after them, not the flight), yaw and
// region of interest (a multirotor turns in place), camera, gimbal, servo,
// relay, gripper, winch, sprayer, fence switch and the markers.
constexpr std::array kStill{
    112,    // CONDITION_DELAY
    114,    // CONDITION_DISTANCE
    115,    // CONDITION_YAW
    181,    // DO_SET_RELAY
    182,    // DO_REPEAT_RELAY
    183,    // DO_SET_SERVO
    184,    // DO_REPEAT_SERVO
    189,    // DO_LAND_START (a marker)
    195,    // DO_SET_ROI_LOCATION
    197,    // DO_SET_ROI_NONE
    201,    // DO_SET_ROI
    202,    // DO_DIGICAM_CONFIGURE
    203,    // DO_DIGICAM_CONTROL
    204,    // DO_MOUNT_CONFIGURE
    205,    // DO_MOUNT_CONTROL
    206,    // DO_SET_CAM_TRIGG_DIST
    207,    // DO_FENCE_ENABLE
    211,    // DO_GRIPPER
    214,    // DO_SET_CAM_TRIGG_INTERVAL
    216,    // DO_SPRAYER
    218,    // DO_AUX_FUNCTION
    530,    // SET_CAMERA_MODE
    531,    // SET_CAMERA_ZOOM
    532,    // SET_CAMERA_FOCUS
    600,    // JUMP_TAG (a marker)
    1000,   // DO_GIMBAL_MANAGER_PITCHYAW
    1001,   // DO_GIMBAL_MANAGER_CONFIGURE
    2000,   // IMAGE_START_CAPTURE
    2001,   // IMAGE_STOP_CAPTURE
    2003,   // DO_TRIGGER_CONTROL
    2500,   // VIDEO_START_CAPTURE
    2501,   // VIDEO_STOP_CAPTURE
    42600,  // DO_WINCH
};

constexpr std::pair<int, const char*> kNames[] = {
    {16, "NAV_WAYPOINT"},
    {17, "NAV_LOITER_UNLIM"},
    {18, "NAV_LOITER_TURNS"},
    {19, "NAV_LOITER_TIME"},
    {20, "NAV_RETURN_TO_LAUNCH"},
    {21, "NAV_LAND"},
    {22, "NAV_TAKEOFF"},
    {31, "NAV_LOITER_TO_ALT"},
    {82, "NAV_SPLINE_WAYPOINT"},
    {84, "NAV_VTOL_TAKEOFF"},
    {85, "NAV_VTOL_LAND"},
    {92, "NAV_GUIDED_ENABLE"},
    {93, "NAV_DELAY"},
    {94, "NAV_PAYLOAD_PLACE"},
    {112, "CONDITION_DELAY"},
    {114, "CONDITION_DISTANCE"},
    {115, "CONDITION_YAW"},
    {176, "DO_SET_MODE"},
    {177, "DO_JUMP"},
    {178, "DO_CHANGE_SPEED"},
    {179, "DO_SET_HOME"},
    {181, "DO_SET_RELAY"},
    {182, "DO_REPEAT_RELAY"},
    {183, "DO_SET_SERVO"},
    {184, "DO_REPEAT_SERVO"},
    {189, "DO_LAND_START"},
    {193, "DO_PAUSE_CONTINUE"},
    {195, "DO_SET_ROI_LOCATION"},
    {197, "DO_SET_ROI_NONE"},
    {201, "DO_SET_ROI"},
    {202, "DO_DIGICAM_CONFIGURE"},
    {203, "DO_DIGICAM_CONTROL"},
    {204, "DO_MOUNT_CONFIGURE"},
    {205, "DO_MOUNT_CONTROL"},
    {206, "DO_SET_CAM_TRIGG_DIST"},
    {207, "DO_FENCE_ENABLE"},
    {208, "DO_PARACHUTE"},
    {211, "DO_GRIPPER"},
    {212, "DO_AUTOTUNE_ENABLE"},
    {214, "DO_SET_CAM_TRIGG_INTERVAL"},
    {216, "DO_SPRAYER"},
    {217, "DO_SEND_SCRIPT_MESSAGE"},
    {218, "DO_AUX_FUNCTION"},
    {222, "DO_GUIDED_LIMITS"},
    {223, "DO_ENGINE_CONTROL"},
    {530, "SET_CAMERA_MODE"},
    {531, "SET_CAMERA_ZOOM"},
    {532, "SET_CAMERA_FOCUS"},
    {600, "JUMP_TAG"},
    {601, "DO_JUMP_TAG"},
    {1000, "DO_GIMBAL_MANAGER_PITCHYAW"},
    {1001, "DO_GIMBAL_MANAGER_CONFIGURE"},
    {2000, "IMAGE_START_CAPTURE"},
    {2001, "IMAGE_STOP_CAPTURE"},
    {2003, "DO_TRIGGER_CONTROL"},
    {2500, "VIDEO_START_CAPTURE"},
    {2501, "VIDEO_STOP_CAPTURE"},
    {42600, "DO_WINCH"},
    {42702, "NAV_SCRIPT_TIME"},
    {42703, "NAV_ATTITUDE_TIME"},
};

}  // namespace

bool moves_nothing(int id) { return std::find(kStill.begin(), kStill.end(), id) != kStill.end(); }

std::string command_name(int id) {
  for (const auto& [n, name] : kNames)
    if (n == id) return name;
  return "command " + std::to_string(id);
}

}  // namespace uavplan::io::mavlink
