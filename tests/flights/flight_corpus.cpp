#include "flight_corpus.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "uavplan/autopilot/autopilot_frame.hpp"
#include "uavplan/geodesy/local_frame.hpp"

namespace uavplan::flights {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double param(const nlohmann::json& values, const char* name, double fallback) {
  return values.contains(name) ? values[name].get<double>() : fallback;
}

autopilot::ArduCopterParams params_from(const nlohmann::json& v) {
  autopilot::ArduCopterParams p;
  p.nav.speed_xy = param(v, "WPNAV_SPEED", 1000) / 100;
  p.nav.speed_up = param(v, "WPNAV_SPEED_UP", 250) / 100;
  p.nav.speed_down = param(v, "WPNAV_SPEED_DN", 150) / 100;
  p.nav.accel_xy = param(v, "WPNAV_ACCEL", 250) / 100;
  const double corner = param(v, "WPNAV_ACCEL_C", 0) / 100;
  p.nav.accel_corner = corner > 0 ? corner : 2 * p.nav.accel_xy;
  p.nav.accel_z = param(v, "WPNAV_ACCEL_Z", 100) / 100;
  p.nav.jerk = param(v, "WPNAV_JERK", 1);
  p.nav.wp_radius = std::max(0.05, param(v, "WPNAV_RADIUS", 200) / 100);
  p.angle_max_deg = param(v, "ANGLE_MAX", 3000) / 100;
  p.input_tc_s = param(v, "ATC_INPUT_TC", 0.15);
  p.land_speed_mps = param(v, "LAND_SPEED", 50) / 100;
  return p;
}

struct WplRow {
  int command = 0;
  double p1 = 0, p2 = 0, lat = 0, lon = 0, alt = 0;
};

std::vector<WplRow> read_wpl(const fs::path& p) {
  std::istringstream in(read_text(p));
  std::string line;
  std::getline(in, line);
  if (line.rfind("QGC WPL", 0) != 0) throw std::runtime_error(p.string() + ": not a QGC WPL file");
  std::vector<WplRow> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream f(line);
    double seq, current, frame, p3, p4, autocontinue;
    WplRow r;
    if (!(f >> seq >> current >> frame >> r.command >> r.p1 >> r.p2 >> p3 >> p4 >> r.lat >> r.lon >> r.alt >>
          autocontinue))
      throw std::runtime_error(p.string() + ": a row is malformed: " + line);
    rows.push_back(r);
  }
  return rows;
}

// The nearest point to q on the polyline of `path` among indices [lo, hi).
Vec3 nearest_on(const std::vector<Vec3>& path, std::size_t lo, std::size_t hi, const Vec3& q) {
  Vec3 best = path[lo];
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = lo; i < hi; ++i) {
    const Vec3 a = path[i], b = i + 1 < hi ? path[i + 1] : path[i];
    const Vec3 d = b - a;
    const double dd = d.squaredNorm();
    const double f = dd > 0 ? std::clamp((q - a).dot(d) / dd, 0.0, 1.0) : 0.0;
    const Vec3 c = a + f * d;
    const double dist = (c - q).squaredNorm();
    if (dist < best_d) {
      best_d = dist;
      best = c;
    }
  }
  return best;
}

// The worst horizontal and vertical gaps from each point of `from` to the
// polyline `to`, matching points within `window` seconds of each other.
void worst_gap(const std::vector<double>& from_t, const std::vector<Vec3>& from, const std::vector<double>& to_t,
               const std::vector<Vec3>& to, double window, double& horizontal, double& vertical, double& at) {
  for (std::size_t i = 0; i < from.size(); ++i) {
    const auto lo = std::lower_bound(to_t.begin(), to_t.end(), from_t[i] - window) - to_t.begin();
    const auto hi = std::upper_bound(to_t.begin(), to_t.end(), from_t[i] + window) - to_t.begin();
    if (hi <= lo) continue;
    const Vec3 gap = from[i] - nearest_on(to, static_cast<std::size_t>(lo), static_cast<std::size_t>(hi), from[i]);
    const double h = gap.head<2>().norm();
    if (h > horizontal) {
      horizontal = h;
      at = from_t[i];
    }
    vertical = std::max(vertical, std::abs(gap.z()));
  }
}

}  // namespace

std::vector<std::string> flight_folders(const std::string& default_root) {
  std::vector<std::string> roots;
  if (const char* env = std::getenv("UAVPLAN_FLIGHTS"); env && *env) {
    std::string s = env;
    std::size_t pos = 0;
    while (pos <= s.size()) {
      const std::size_t end = s.find(':', pos);
      roots.push_back(s.substr(pos, end == std::string::npos ? std::string::npos : end - pos));
      if (end == std::string::npos) break;
      pos = end + 1;
    }
  } else {
    roots.push_back(default_root);
  }
  std::vector<std::string> out;
  for (const std::string& root : roots) {
    if (root.empty()) continue;
    if (fs::exists(fs::path(root) / "mission.waypoints")) {
      out.push_back(root);
      continue;
    }
    std::vector<std::string> here;
    for (const auto& e : fs::directory_iterator(root))
      if (e.is_directory() && fs::exists(e.path() / "mission.waypoints")) here.push_back(e.path().string());
    std::sort(here.begin(), here.end());
    out.insert(out.end(), here.begin(), here.end());
  }
  return out;
}

Flight load_flight(const std::string& folder) {
  const fs::path dir(folder);
  Flight f;
  f.name = dir.filename().string();
  const std::vector<WplRow> rows = read_wpl(dir / "mission.waypoints");
  if (rows.size() < 3) throw std::runtime_error(folder + ": too few mission rows");
  f.home_lat = rows[0].lat;
  f.home_lon = rows[0].lon;
  f.home_alt = rows[0].alt;
  const autopilot::AutopilotFrame frame(f.home_lat, f.home_lon);
  const geodesy::LocalFrame enu(f.home_lat, f.home_lon, f.home_alt);
  std::optional<double> pending;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const WplRow& r = rows[i];
    if (r.command == 22) {
      f.mission.points.push_back({0, 0, r.alt});
      f.waypoints_enu.push_back({0, 0, r.alt});
    } else if (r.command == 178) {
      pending = r.p2;
    } else if (r.command == 16) {
      if (f.mission.points.empty()) throw std::runtime_error(folder + ": a waypoint before the TAKEOFF row");
      f.mission.points.push_back(frame.from_geodetic(r.lat, r.lon, r.alt));
      const Vec2 en = enu.to_enu(r.lat, r.lon);
      f.waypoints_enu.push_back({en.x(), en.y(), r.alt});
      f.mission.speed_commands.push_back(pending);
      f.mission.holds_s.push_back(r.p1);
      pending.reset();
    } else if (r.command == 21) {
      break;
    } else {
      throw std::runtime_error(folder + ": command " + std::to_string(r.command) + " is not modelled here");
    }
  }
  const nlohmann::json params = nlohmann::json::parse(read_text(dir / "params.json"));
  const nlohmann::json& values = params.at("values_read_back");
  f.params = params_from(values);
  const double wind = param(values, "SIM_WIND_SPD", 0), from = param(values, "SIM_WIND_DIR", 180);
  if (wind > 0) {
    // SIM_WIND_DIR is where the wind blows from; SIM_WIND_T 0 (the default)
    // weakens it as sqrt(h / SIM_WIND_T_ALT) below SIM_WIND_T_ALT (60 m).
    const double rad = from * M_PI / 180;
    f.wind = -wind * Vec3(std::sin(rad), std::cos(rad), 0);
    if (param(values, "SIM_WIND_T", 0) == 0) f.wind_sqrt_below_m = param(values, "SIM_WIND_T_ALT", 60);
  }
  const nlohmann::json legs = nlohmann::json::parse(read_text(dir / "legs.json"));
  f.total_time_s = legs.at("total_time_s").get<double>();
  for (const auto& w : legs.at("waypoints")) {
    f.waypoint_times_s.push_back(w.at("t_closest_s").get<double>());
    f.waypoint_closest_m.push_back(w.at("closest_3d_m").get<double>());
    f.waypoint_reached_s.push_back(w.at("t_reached_ardupilot_s").get<double>());
  }
  std::istringstream csv(read_text(dir / "flown.csv"));
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    if (line.empty()) continue;
    FlownPoint p;
    char c;
    double speed;
    std::istringstream l(line);
    if (!(l >> p.t >> c >> p.position.x() >> c >> p.position.y() >> c >> p.position.z() >> c >> speed))
      throw std::runtime_error(folder + ": flown.csv row malformed: " + line);
    f.flown.push_back(p);
  }
  return f;
}

double isa_density(double altitude_amsl_m) {
  // The 1976 standard atmosphere's troposphere (AP_Baro's, which SITL uses).
  return 1.225 * std::pow(1 - 0.0065 * altitude_amsl_m / 288.15, 4.2559);
}

autopilot::Airframe sitl_airframe(double flight_altitude_amsl_m) {
  // SITL's default multicopter model (libraries/SITL/SIM_Frame.h, Model):
  // 3 kg; drag measured as a steady 45-degree lean at 15.08 m/s at 593 m
  // AMSL; rotor discs 0.385 m^2 in all, momentum drag coefficient 0.2;
  // hover at 12.09 V x 29.3 A.
  constexpr double mass = 3.0, g = 9.80665, ref_speed = 15.08, ref_angle = M_PI / 4, ref_alt = 593;
  constexpr double disc_area = 0.385, mdrag_coef = 0.2, hover_power = 12.09 * 29.3, motors = 4;
  const double rho_ref = isa_density(ref_alt), rho = isa_density(flight_altitude_amsl_m);
  // SIM_Frame::init: the lean's drag, less the rotors' momentum drag, is the body's.
  const double drag_force = mass * g * std::tan(ref_angle);
  const double ref_thrust = mass * g / std::cos(ref_angle);
  const double momentum =
      std::cos(ref_angle) * mdrag_coef * ref_speed * std::cos(ref_angle) * std::sqrt(ref_thrust * rho_ref * disc_area);
  autopilot::Airframe a;
  a.mass_kg = mass;
  a.air_density = rho;
  a.drag_area_m2 = (drag_force - momentum) / (0.5 * rho_ref * ref_speed * ref_speed);
  // SIM_Motor: each rotor's drag coef sqrt(rho A_i) sqrt(T_i) u; at hover all
  // four carry T / 4.
  const double hover = mass * g;
  a.rotor_drag_ns_per_m = motors * mdrag_coef * std::sqrt(rho * disc_area / motors) * std::sqrt(hover / motors);
  const double outflow = 2 * hover_power / hover;
  a.inflow_area_m2 = hover / (0.5 * rho_ref * outflow * outflow);
  a.tilt_lag_s = 0.03;
  // Calibrated on the corpus (docs/autopilot-model.md): the best fit lies
  // between 0.04 and 0.055 s.
  a.position_lag_s = 0.05;
  a.home_height_m = 0.07;
  return a;
}

autopilot::Airframe sitl_airframe(const Flight& flight) {
  return sitl_airframe(flight.home_alt + (flight.mission.points.empty() ? 0.0 : flight.mission.points.front().z()));
}

Comparison compare(const Flight& flight, const autopilot::Airframe& airframe) {
  autopilot::FlyOptions options;
  options.wind_sqrt_below_m = flight.wind_sqrt_below_m;
  const autopilot::FlownTrajectory flown =
      autopilot::fly(flight.mission, flight.params, airframe, flight.wind, options);
  const autopilot::AutopilotFrame frame(flight.home_lat, flight.home_lon);
  const geodesy::LocalFrame enu(flight.home_lat, flight.home_lon, flight.home_alt);
  std::vector<double> mt;
  std::vector<Vec3> mp;
  for (const autopilot::FlownSample& s : flown.samples) {
    const Vec2 ll = frame.to_geodetic(s.position);
    const Vec2 en = enu.to_enu(ll.x(), ll.y());
    mt.push_back(s.t);
    mp.push_back({en.x(), en.y(), s.position.z() + airframe.home_height_m});
  }
  Comparison c;
  c.model_time_s = flown.duration_s;
  c.flown_time_s = flight.total_time_s;
  c.windy = flight.wind.norm() > 0;
  for (std::size_t k = 0; k < flight.waypoint_times_s.size() && k + 1 < flown.waypoint_times_s.size(); ++k) {
    c.model_waypoint_times_s.push_back(flown.waypoint_times_s[k + 1]);
    const Vec3 w = flight.waypoints_enu[k + 1];
    const auto it = std::lower_bound(mt.begin(), mt.end(), flown.waypoint_times_s[k + 1]);
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(it - mt.begin()), mp.size() - 1);
    c.model_closest_m.push_back((mp[i] - w).norm());
    const double dt = std::abs(flown.waypoint_times_s[k + 1] - flight.waypoint_times_s[k]);
    if (dt > c.worst_waypoint_dt_s) {
      c.worst_waypoint_dt_s = dt;
      c.worst_waypoint = k + 1;
    }
  }
  std::vector<double> ft;
  std::vector<Vec3> fp;
  for (const FlownPoint& p : flight.flown)
    if (p.t >= 0 && p.t <= flight.total_time_s) {
      ft.push_back(p.t);
      fp.push_back(p.position);
    }
  const double window = 5 + 0.1 * flight.total_time_s;
  double at_other = 0;
  worst_gap(ft, fp, mt, mp, window, c.horizontal_m, c.vertical_m, c.at_t);
  double h2 = 0, v2 = 0;
  worst_gap(mt, mp, ft, fp, window, h2, v2, at_other);
  if (h2 > c.horizontal_m) {
    c.horizontal_m = h2;
    c.at_t = at_other;
  }
  c.vertical_m = std::max(c.vertical_m, v2);
  c.model_reached_s = flown.reached_s;
  c.model_t = std::move(mt);
  c.model_track = std::move(mp);
  return c;
}

}  // namespace uavplan::flights
