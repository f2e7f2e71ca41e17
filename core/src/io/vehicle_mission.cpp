#include "uavplan/io/vehicle_mission.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "uavplan/io/json_reader.hpp"
#include "uavplan/io/mavlink_commands.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"

namespace uavplan::io {

namespace {

using namespace mavlink;

// m: a file's home altitude further than this from the mission's ground
// there is said (a GPS altitude, an ellipsoidal one, another datum).
constexpr double kHomeAltitudeNoteM = 0.5;

// One mission item, whatever file it came from.
struct Item {
  std::string where;  // "line 9, item 7" or "mission.items[4]"
  int command = 0;
  int frame = 0;
  double p[7] = {0, 0, 0, 0, 0, 0, 0};  // params 1..7: 5, 6, 7 are lat, lon, alt
  int jump_id = -1;                     // .plan: its doJumpId, which DO_JUMP's param 1 names
};

// Home (the arming position), as the file gives it.
struct Home {
  double lat = 0, lon = 0, alt_amsl = 0;
};

struct Items {
  Home home;
  std::vector<Item> items;  // item k is the mission's index k + 1 (index 0 is home)
  bool plan = false;        // a .plan: DO_JUMP names a doJumpId, not an index
};

[[noreturn]] void refuse(const std::string& file, const Item& it, const std::string& why) {
  throw std::runtime_error(printable(file) + ": " + it.where + " (" + command_name(it.command) + "): " + why);
}

Items read_wpl(const std::string& file, const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (line.rfind("QGC WPL 110", 0) != 0) throw std::runtime_error(printable(file) + ":1: expected 'QGC WPL 110'");
  Items out;
  bool home = false;
  const std::string shown = printable(file);
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    double v[12];
    for (double& x : v)
      if (!(fields >> x) || !std::isfinite(x))
        throw std::runtime_error(shown + ":" + std::to_string(number) + ": expected 12 tab-separated numbers");
    if (!home) {  // the first row: home, AMSL
      if (v[0] != 0)
        throw std::runtime_error(shown + ":" + std::to_string(number) + ": expected the home row (index 0)");
      out.home = {v[8], v[9], v[10]};
      home = true;
      continue;
    }
    if (std::abs(v[3]) > 1e6 || v[3] != std::floor(v[3]) || std::abs(v[2]) > 1e6 || v[2] != std::floor(v[2]))
      throw std::runtime_error(shown + ":" + std::to_string(number) + ": the command and frame must be integers");
    Item it;
    // The line, and the index Mission Planner shows in its "#" column (home is 0).
    it.where = "line " + std::to_string(number) + ", item " + std::to_string(out.items.size() + 1);
    it.frame = static_cast<int>(v[2]);
    it.command = static_cast<int>(v[3]);
    for (int k = 0; k < 7; ++k) it.p[k] = v[4 + k];
    out.items.push_back(it);
    if (out.items.size() > mission::limits::kMaxPathPoints)
      throw std::runtime_error(shown + ": more than " + std::to_string(mission::limits::kMaxPathPoints) + " items");
  }
  if (!home) throw std::runtime_error(shown + ": no home row (index 0)");
  return out;
}

Items read_plan(const std::string& file, const std::string& text) {
  const nlohmann::json j = parse_json(file, text);
  const std::string shown = printable(file);
  const auto number = [&](const nlohmann::json& v, const std::string& what) {
    if (!v.is_number()) throw std::runtime_error(shown + ": " + what + ": expected a number");
    return v.get<double>();
  };
  if (!j.is_object() || string_member(j, "fileType", "", file) != "Plan" || !j.contains("mission") ||
      !j["mission"].is_object())
    throw std::runtime_error(shown + ": expected a QGroundControl plan (fileType \"Plan\" with a mission)");
  const auto& mission = j["mission"];
  const auto& home = mission.contains("plannedHomePosition") ? mission["plannedHomePosition"] : nlohmann::json();
  if (!home.is_array() || home.size() != 3)
    throw std::runtime_error(shown + ": mission.plannedHomePosition: expected [lat, lon, alt]");
  Items out;
  out.plan = true;
  out.home = {number(home[0], "mission.plannedHomePosition[0]"), number(home[1], "mission.plannedHomePosition[1]"),
              number(home[2], "mission.plannedHomePosition[2]")};
  if (!mission.contains("items") || !mission["items"].is_array())
    throw std::runtime_error(shown + ": mission.items: expected a list");
  const auto& items = mission["items"];
  if (items.size() > mission::limits::kMaxPathPoints)
    throw std::runtime_error(shown + ": more than " + std::to_string(mission::limits::kMaxPathPoints) + " items");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& it = items[i];
    const std::string where = "mission.items[" + std::to_string(i) + "]";
    if (!it.is_object()) throw std::runtime_error(shown + ": " + where + ": expected an object");
    const std::string type = string_member(it, "type", "", file, where);
    if (type == "ComplexItem")
      throw std::runtime_error(shown + ": " + where + " (a " +
                               printable(string_member(it, "complexItemType", "complex item", file, where)) +
                               "): QGroundControl expands it into waypoints only when it uploads: save the mission "
                               "after uploading it, or export it as simple items");
    if (type != "SimpleItem") throw std::runtime_error(shown + ": " + where + ": only SimpleItem is supported");
    if (!it.contains("params") || !it["params"].is_array() || it["params"].size() != 7)
      throw std::runtime_error(shown + ": " + where + ".params: expected 7 values");
    Item item;
    item.where = where;
    const double command = number(it.value("command", nlohmann::json()), where + ".command");
    const double frame = it.contains("frame") ? number(it["frame"], where + ".frame") : 0;
    if (std::abs(command) > 1e6 || command != std::floor(command) || std::abs(frame) > 1e6 ||
        frame != std::floor(frame))
      throw std::runtime_error(shown + ": " + where + ": command and frame must be integers");
    item.command = static_cast<int>(command), item.frame = static_cast<int>(frame);
    for (int k = 0; k < 7; ++k) {
      const auto& v = it["params"][static_cast<std::size_t>(k)];
      if (v.is_null())
        item.p[k] = NAN;  // QGroundControl writes an unset parameter (NaN) as null
      else
        item.p[k] = number(v, where + ".params[" + std::to_string(k) + "]");
    }
    if (it.contains("doJumpId")) {
      const double id = number(it["doJumpId"], where + ".doJumpId");
      if (id == std::floor(id) && id >= 0 && id < 1e9) item.jump_id = static_cast<int>(id);
    }
    out.items.push_back(item);
  }
  return out;
}

// What kind of point each path point is: whether ArduCopter may pass it
// without stopping depends on the navigation command that follows.
enum class Kind { takeoff, waypoint, loiter, land, rtl };

class Interpreter {
 public:
  Interpreter(const mission::Mission& m, const std::string& file, const Items& items, const RtlParameters& rtl)
      : m_(m), geo_(*m.geo), file_(file), items_(items), rtl_(rtl), runs_(items.items.size(), 0) {
    if (!std::isfinite(items.home.lat) || !std::isfinite(items.home.lon) || std::abs(items.home.lat) > 90 ||
        std::abs(items.home.lon) > 180 || (items.home.lat == 0 && items.home.lon == 0))
      throw std::runtime_error(printable(file) + ": the home position is not set (lat, lon 0, 0 or not a position)");
    if (!(geo_.distance_m(items.home.lat, items.home.lon) <= mission::limits::kMaxGeodeticDistanceM))
      throw std::runtime_error(printable(file) + ": the home position is over 141 km from the mission's area");
    home_xy_ = geo_.to_enu(items.home.lat, items.home.lon);
    // ArduCopter sets home where it is armed, on the ground, and measures
    // relative altitudes from there: the file's home altitude is what the
    // GCS last knew (Mission Planner writes the vehicle's GPS altitude when
    // connected) and moves nothing. Scored from the mission's ground.
    home_z_ = m.world.terrain.height_at(home_xy_.x(), home_xy_.y());
    const double file_z = items.home.alt_amsl - geo_.ref_alt_m();
    if (std::isfinite(file_z) && std::abs(file_z - home_z_) > kHomeAltitudeNoteM)
      out_.notes.push_back("home's altitude in the file (" + number_text(std::round(items.home.alt_amsl * 100) / 100) +
                           " m AMSL) is not the mission's ground there (" +
                           number_text(std::round((home_z_ + geo_.ref_alt_m()) * 100) / 100) +
                           " m): ArduCopter measures relative altitudes from where it is armed, so they are "
                           "scored from the ground at home");
  }

  VehicleMission run() {
    std::size_t pc = 0, steps = 0;
    while (pc < items_.items.size()) {
      if (++steps > kMaxSteps)
        throw std::runtime_error(printable(file_) + ": its DO_JUMP loops run more than " + std::to_string(kMaxSteps) +
                                 " items: refused");
      const Item& it = items_.items[pc];
      if (it.command == kDoJump) {
        pc = jump(pc);
        continue;
      }
      if (!step(it, pc)) break;  // landed or returned
      ++pc;
    }
    if (!airborne_) throw std::runtime_error(printable(file_) + ": no NAV_TAKEOFF: the file flies nothing");
    if (out_.path.size() < 2)
      throw std::runtime_error(printable(file_) + ": the vehicle takes off and goes nowhere (fewer than 2 points)");
    if (out_.end_source.empty()) {
      out_.end_source = "the last item";
      out_.notes.push_back(
          "the file ends without NAV_LAND or RETURN_TO_LAUNCH: ArduCopter hovers at its last point "
          "until the pilot takes over; scored to there");
    }
    out_.stop.front() = out_.stop.back() = true;
    return std::move(out_);
  }

 private:
  static constexpr std::size_t kMaxSteps = 4 * mission::limits::kMaxFlownPoints;

  // DO_JUMP: param 1 the target (an index; in a .plan a doJumpId), param 2
  // the repeat count; each jump item counts its own runs from the start
  // (AP_Mission's jump tracking).
  std::size_t jump(std::size_t pc) {
    const Item& it = items_.items[pc];
    const double target = it.p[0], repeat = it.p[1];
    if (!(std::isfinite(repeat) && repeat == std::floor(repeat)) || repeat < 0)
      refuse(file_, it, "repeats for ever (repeat count " + number_text(repeat) + "): the flight never ends");
    if (repeat > 32767)  // AP_Mission keeps the count in 16 bits
      refuse(file_, it, "a repeat count of " + number_text(repeat) + ": expected 0 to 32767");
    std::size_t to = items_.items.size();
    if (std::isfinite(target) && target == std::floor(target) && target >= 1 && target <= 1e9) {
      const int t = static_cast<int>(target);
      for (std::size_t k = 0; k < items_.items.size() && to == items_.items.size(); ++k)
        if (items_.plan ? items_.items[k].jump_id == t : static_cast<int>(k) + 1 == t) to = k;
    }
    if (to == items_.items.size())
      refuse(file_, it, "jumps to item " + number_text(target) + ", which the file does not have");
    if (runs_[pc] >= static_cast<long>(repeat)) return pc + 1;
    ++runs_[pc];
    return to;
  }

  // Runs one item; false when the mission ends with it.
  bool step(const Item& it, std::size_t pc) {
    switch (it.command) {
      case kNavTakeoff:
        takeoff(it);
        return true;
      case kNavWaypoint:
        before_nav(it, true);
        add(resolve(it), Kind::waypoint, it).hold = hold_seconds(it);
        return true;
      case kNavLoiterTime:
        before_nav(it, true);
        add(resolve(it), Kind::loiter, it).hold = hold_seconds(it);
        return true;
      case kNavDelay:
        before_nav(it, false);
        if (!(it.p[0] > 0 && it.p[0] <= 86400))
          refuse(file_, it, "waits until a time of day (param 1 " + number_text(it.p[0]) + "): cannot be scored");
        out_.hold_s.back() += it.p[0];
        out_.stop.back() = true;
        return true;
      case kNavLand:
        before_nav(it, false);
        // With a position it flies there at its altitude first (one within
        // a millimetre, as uavplan writes the goal's, is where it is).
        if (position_given(it) && (xy_of(it) - cur_.head<2>()).norm() > 1e-3)
          add(Vec3(xy_of(it).x(), xy_of(it).y(), cur_.z()), Kind::land, it);
        out_.end = MissionEnd::land;
        out_.end_source = it.where;
        nothing_after(pc, "the vehicle lands at " + it.where);
        return false;
      case kNavReturnToLaunch:
        before_nav(it, false);
        nothing_after(pc, "the vehicle returns to launch and lands at " + it.where);
        return_to_launch(it);
        return false;
      case kDoChangeSpeed:
        change_speed(it);
        return true;
      case kNavSplineWaypoint:
        refuse(file_, it,
               "ArduCopter flies a curve through spline waypoints that uavplan cannot score yet: make it a "
               "NAV_WAYPOINT (16)");
      case kNavLoiterUnlimited:
        refuse(file_, it, "loiters until told otherwise: the flight never ends");
      case kNavLoiterTurns:
      case kNavLoiterToAlt:
        refuse(file_, it, "circles a point: uavplan cannot score the circle yet");
      case kDoSetHome:
        refuse(file_, it, "moves home, which changes every relative altitude after it and where RTL goes");
      case kDoSetMode:
      case kDoPauseContinue:
      case kNavGuidedEnable:
      case kDoParachute:
      case kDoJumpTag:
        refuse(file_, it, "hands the vehicle to something other than this mission: cannot be scored");
      default:
        if (moves_nothing(it.command)) return true;
        refuse(file_, it, "a command uavplan does not know how ArduCopter flies: cannot be scored");
    }
  }

  struct Added {
    double& hold;
  };

  // A navigation command begins: the vehicle must be flying, and the
  // waypoint before it is passed without a stop only if this command is
  // one ArduCopter joins to it (a waypoint or a timed loiter: mode_auto's
  // set_next_wp; before LAND, RTL or a delay it stops).
  void before_nav(const Item& it, bool joined) {
    if (!airborne_)
      refuse(file_, it, "comes before any NAV_TAKEOFF: ArduCopter starts no mission on the ground without one");
    if (!joined || out_.hold_s.back() > 0) out_.stop.back() = true;
  }

  Added add(const Vec3& p, Kind kind, const Item& it) {
    if (!p.allFinite() || p.head<2>().cwiseAbs().maxCoeff() > mission::limits::kMaxCoordinateM)
      refuse(file_, it, "not a position within 100 km of the area");
    if (out_.path.size() >= mission::limits::kMaxFlownPoints)
      refuse(file_, it,
             "the mission flies more than " + std::to_string(mission::limits::kMaxFlownPoints) +
                 " points (DO_JUMP loops unrolled): refused");
    if (!out_.path.empty()) out_.commanded.push_back(speed_);
    out_.path.push_back(p);
    out_.hold_s.push_back(0);
    out_.stop.push_back(kind != Kind::waypoint);
    out_.source.push_back(it.where + ", " + command_name(it.command));
    cur_ = p;
    return {out_.hold_s.back()};
  }

  // A waypoint's or loiter's hold (param 1): whole seconds, as ArduCopter
  // stores it (a 16-bit count).
  double hold_seconds(const Item& it) const {
    const double hold = it.p[0];
    if (std::isnan(hold)) return 0;
    if (!(hold >= 0 && hold <= 65535))
      refuse(file_, it, "a hold of " + number_text(hold) + " s (param 1): expected 0 to 65535");
    return std::floor(hold);
  }

  static bool position_given(const Item& it) {
    return !(it.p[4] == 0 && it.p[5] == 0) && !(std::isnan(it.p[4]) && std::isnan(it.p[5]));
  }

  Vec2 xy_of(const Item& it) const {
    const double lat = it.p[4], lon = it.p[5];
    if (!std::isfinite(lat) || !std::isfinite(lon) || std::abs(lat) > 90 || std::abs(lon) > 180)
      refuse(file_, it, "bad position (lat " + number_text(lat) + ", lon " + number_text(lon) + ")");
    if (const double d = geo_.distance_m(lat, lon); !(d <= mission::limits::kMaxGeodeticDistanceM))
      refuse(file_, it, number_text(std::round(d / 100) / 10) + " km from the mission's area (at most 141 km)");
    return geo_.to_enu(lat, lon);
  }

  // The altitude param 7 in its frame, as ENU z over `xy`.
  double z_of(const Item& it, const Vec2& xy) const {
    const double alt = it.p[6];
    if (!std::isfinite(alt) || std::abs(alt) > 1e5) refuse(file_, it, "bad altitude " + number_text(alt));
    switch (it.frame) {
      case kFrameGlobal:
      case kFrameGlobalInt:
        return alt - geo_.ref_alt_m();
      case kFrameGlobalRelativeAlt:
      case kFrameGlobalRelativeAltInt:
        return home_z_ + alt;
      case kFrameGlobalTerrainAlt:
      case kFrameGlobalTerrainAltInt:
        return m_.world.terrain.height_at(xy.x(), xy.y()) + alt;
      default:
        refuse(file_, it, "frame " + std::to_string(it.frame) + " is not supported (expected 0, 3, 5, 6, 10 or 11)");
    }
  }

  // mode_auto's loc_from_cmd: lat and lon both 0 keep the current
  // position, altitude 0 the current altitude.
  Vec3 resolve(const Item& it) const {
    const Vec2 xy = position_given(it) ? xy_of(it) : Vec2(cur_.head<2>());
    const double z = it.p[6] == 0 ? cur_.z() : z_of(it, xy);
    return {xy.x(), xy.y(), z};
  }

  // ArduCopter climbs straight up from where it was armed, whatever
  // position the item holds (Mission Planner writes 0, 0).
  void takeoff(const Item& it) {
    if (airborne_) refuse(file_, it, "a second take-off, with the vehicle in the air: cannot be scored");
    const double z = z_of(it, home_xy_);
    if (!(z > home_z_)) refuse(file_, it, "takes off to " + number_text(it.p[6]) + " m, not above home");
    airborne_ = true;
    add(Vec3(home_xy_.x(), home_xy_.y(), z), Kind::takeoff, it);
  }

  // DO_CHANGE_SPEED: param 1 the kind (0 airspeed, 1 ground speed: both the
  // horizontal speed on a multirotor; 2 climb, 3 descent), param 2 the
  // speed (-1 or 0: no change).
  void change_speed(const Item& it) {
    const double kind = it.p[0], speed = it.p[1];
    if (!std::isfinite(speed) || speed > 1e3) refuse(file_, it, "bad speed " + number_text(speed));
    if (!(speed > 0)) return;
    if (kind == 2 || kind == 3)
      refuse(file_, it, "changes the climb or descent speed (WPNAV_SPEED_UP/_DN), which uavplan cannot score yet");
    speed_ = speed;
  }

  // Navigation commands after the end are never flown: refused, not skipped.
  void nothing_after(std::size_t pc, const std::string& why) const {
    for (std::size_t k = pc + 1; k < items_.items.size(); ++k) {
      const int c = items_.items[k].command;
      if (c == kDoJump || (!moves_nothing(c) && c != kDoChangeSpeed))
        refuse(file_, items_.items[k], why + "; nothing after it is flown, so the file cannot be scored as written");
    }
  }

  // RTL as ArduCopter flies it with the given parameters (mode_rtl): climb
  // to the return altitude (RTL_ALT, at least 2 m; RTL_CLIMB_MIN above where
  // it is; lowered near home by RTL_CONE_SLOPE, but at least 2.5 m up), fly
  // home at it, loiter RTL_LOIT_TIME, land.
  void return_to_launch(const Item& it) {
    const double now = cur_.z() - home_z_;
    const double distance = (cur_.head<2>() - home_xy_).norm();
    double target = std::max({rtl_.alt_m, 2.0, now + std::max(0.0, rtl_.climb_min_m)});
    if (rtl_.cone_slope >= 0.5)
      target = std::max(now, std::min(target, std::max(distance * rtl_.cone_slope, now + 2.5)));
    speed_ = m_.vehicle.cruise_speed_mps;  // RTL_SPEED 0: WPNAV_SPEED, not the mission's DO_CHANGE_SPEED
    if (target > now) add(Vec3(cur_.x(), cur_.y(), home_z_ + target), Kind::rtl, it);
    add(Vec3(home_xy_.x(), home_xy_.y(), home_z_ + target), Kind::rtl, it).hold = rtl_.loiter_s;
    out_.end = MissionEnd::return_to_launch;
    out_.end_source = it.where;
    char note[320];
    std::snprintf(note, sizeof note,
                  "RETURN_TO_LAUNCH (%s) scored as ArduCopter flies it with RTL_ALT %.2f m, RTL_CONE_SLOPE %.2f, "
                  "RTL_CLIMB_MIN %.2f m, RTL_LOIT_TIME %.1f s and no rally point: the vehicle must have these",
                  it.where.c_str(), rtl_.alt_m, rtl_.cone_slope, rtl_.climb_min_m, rtl_.loiter_s);
    out_.notes.emplace_back(note);
  }

  const mission::Mission& m_;
  const geodesy::LocalFrame& geo_;
  const std::string& file_;
  const Items& items_;
  RtlParameters rtl_;
  std::vector<long> runs_;  // per item: how often its DO_JUMP has jumped
  Vec2 home_xy_;
  double home_z_ = 0;
  Vec3 cur_ = Vec3::Zero();
  bool airborne_ = false;
  std::optional<double> speed_;
  VehicleMission out_;
};

}  // namespace

VehicleMission read_vehicle_mission(const mission::Mission& m, const std::string& file, const std::string& text,
                                    const RtlParameters& rtl) {
  if (!m.geo) throw std::runtime_error(printable(file) + ": a vehicle file needs a mission with a geodetic reference");
  const std::string body = without_bom(text);
  const auto first = body.find_first_not_of(" \t\r\n");
  const Items items = first != std::string::npos && body[first] == '{' ? read_plan(file, body) : read_wpl(file, body);
  return Interpreter(m, file, items, rtl).run();
}

}  // namespace uavplan::io
