// Flies every flight of the corpus (or the folders given) with the model
// and prints how each compares with the flown track: the tool behind the
// calibration in docs/autopilot-model.md. `--set name=value` overrides an
// airframe or autopilot value (see `settable` below);
// `--dump DIR` writes each flight's model track to DIR/NAME.csv.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "flight_corpus.hpp"
#include "uavplan/autopilot/autopilot_frame.hpp"
#include "uavplan/geodesy/local_frame.hpp"

int main(int argc, char** argv) {
  using namespace uavplan;
  std::vector<std::pair<std::string, double>> sets;
  std::vector<std::string> folders;
  bool detail = false;
  std::string dump;  // a folder: each flight's model track as NAME.csv
  int repeat = 0;    // > 0: time fly() over that many runs of each flight
  double fly_seconds = 0, flown_seconds = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--detail") {
      detail = true;
    } else if (a == "--time" && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
    } else if (a == "--dump" && i + 1 < argc) {
      dump = argv[++i];
    } else if (a == "--set" && i + 1 < argc) {
      const std::string kv = argv[++i];
      const auto eq = kv.find('=');
      const std::string k = kv.substr(0, eq);
      sets.emplace_back(k, std::atof(kv.substr(eq + 1).c_str()));
    } else {
      folders.push_back(a);
    }
  }
  if (folders.empty()) folders = flights::flight_folders(UAVPLAN_FLIGHT_DATA);
  double worst_ratio = 0, worst_dt = 0, worst_h = 0, worst_v = 0;
  for (const std::string& folder : folders) {
    try {
      flights::Flight f = flights::load_flight(folder);
      autopilot::Airframe airframe = flights::sitl_airframe(f);
      autopilot::ArduCopterParams& params = f.params;
      const std::pair<const char*, double*> settable[] = {
          {"mass", &airframe.mass_kg},
          {"drag_area", &airframe.drag_area_m2},
          {"rotor_drag", &airframe.rotor_drag_ns_per_m},
          {"inflow_area", &airframe.inflow_area_m2},
          {"tilt_lag", &airframe.tilt_lag_s},
          {"tilt_delay", &airframe.tilt_delay_s},
          {"position_lag", &airframe.position_lag_s},
          {"home_height", &airframe.home_height_m},
          {"input_tc", &params.input_tc_s},
          {"angle_p", &params.angle_p},
          {"yaw_slew", &params.yaw_slew_dps},
          {"pos_xy_p", &params.pos_xy_p},
          {"vel_xy_p", &params.vel_xy_p},
          {"vel_xy_i", &params.vel_xy_i},
          {"vel_xy_d", &params.vel_xy_d},
          {"land_delay", &params.land_delay_s},
      };
      for (const auto& [k, v] : sets) {
        double* target = nullptr;
        for (const auto& [name, field] : settable)
          if (k == name) target = field;
        if (!target) {
          std::fprintf(stderr, "unknown --set %s\n", k.c_str());
          return 2;
        }
        *target = v;
      }
      const flights::Comparison c = flights::compare(f, airframe);
      const double ratio = c.model_time_s / c.flown_time_s;
      std::printf("%-28s T %7.2f / %7.2f (%+5.1f%%)  wp dt %5.2f (#%zu)  path h %5.3f v %5.3f at %6.2f%s\n",
                  f.name.c_str(), c.model_time_s, c.flown_time_s, 100 * (ratio - 1), c.worst_waypoint_dt_s,
                  c.worst_waypoint, c.horizontal_m, c.vertical_m, c.at_t, c.windy ? "  (wind)" : "");
      if (detail) {
        std::vector<uavplan::Vec3> track;
        autopilot::FlyOptions o;
        o.target_track = &track;
        autopilot::fly(f.mission, f.params, airframe, f.wind, o);
        for (std::size_t k = 1; k < f.mission.points.size(); ++k) {
          double best = 1e9;
          for (const auto& p : track) best = std::min(best, (p - f.mission.points[k]).norm());
          std::printf("   target closest to wp%zu: %.3f\n", k, best);
        }
      }
      if (detail)
        for (std::size_t k = 0; k < c.model_waypoint_times_s.size(); ++k)
          std::printf("   wp%-3zu model t %7.2f d %5.2f reached %7.2f | flown t %7.2f d %5.2f reached %7.2f\n", k + 1,
                      c.model_waypoint_times_s[k], c.model_closest_m[k],
                      k < c.model_reached_s.size() ? c.model_reached_s[k] : -1.0, f.waypoint_times_s[k],
                      f.waypoint_closest_m[k], f.waypoint_reached_s[k]);
      if (repeat > 0) {
        const auto start = std::chrono::steady_clock::now();
        for (int r = 0; r < repeat; ++r) autopilot::fly(f.mission, f.params, airframe, f.wind);
        fly_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / repeat;
        flown_seconds += c.model_time_s;
      }
      if (!dump.empty()) {
        std::vector<autopilot::FlownSample> targets;
        autopilot::FlyOptions o;
        o.targets = &targets;
        autopilot::fly(f.mission, f.params, airframe, f.wind, o);
        std::ofstream tout(dump + "/" + f.name + ".target.csv");
        tout << "t_s,east_m,north_m,up_m\n";
        const autopilot::AutopilotFrame frame(f.home_lat, f.home_lon);
        const geodesy::LocalFrame enu(f.home_lat, f.home_lon, f.home_alt);
        for (const auto& s : targets) {
          const Vec2 ll = frame.to_geodetic(s.position);
          const Vec2 en = enu.to_enu(ll.x(), ll.y());
          tout << s.t << ',' << en.x() << ',' << en.y() << ',' << s.position.z() + airframe.home_height_m << '\n';
        }
        std::ofstream out(dump + "/" + f.name + ".csv");
        out << "t_s,east_m,north_m,up_m\n";
        for (std::size_t i = 0; i < c.model_t.size(); ++i)
          out << c.model_t[i] << ',' << c.model_track[i].x() << ',' << c.model_track[i].y() << ','
              << c.model_track[i].z() << '\n';
      }
      worst_ratio = std::max(worst_ratio, std::abs(ratio - 1));
      worst_dt = std::max(worst_dt, c.worst_waypoint_dt_s);
      worst_h = std::max(worst_h, c.horizontal_m);
      worst_v = std::max(worst_v, c.vertical_m);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
  }
  if (repeat > 0)
    std::printf("fly(): %.3f ms per flown minute (%.1f ms for all %.0f s)\n", 60e3 * fly_seconds / flown_seconds,
                1e3 * fly_seconds, flown_seconds);
  std::printf("worst: time %.1f%%, waypoint %.2f s, path h %.3f m v %.3f m\n", 100 * worst_ratio, worst_dt, worst_h,
              worst_v);
  return 0;
}
