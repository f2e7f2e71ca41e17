#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/mission_loader.hpp"

namespace uavplan::cli {

namespace {

int run_world(const std::string& file) {
  return exit_code_of([&] {
    const mission::Mission m = mission::load_mission_file(file);
    nlohmann::json obstacles = nlohmann::json::array();
    for (const auto& c : m.world.obstacles)
      obstacles.push_back({{"id", c.id},
                           {"x", c.center.x()},
                           {"y", c.center.y()},
                           {"radius_m", c.radius},
                           {"height_m", c.height},
                           {"base_z", c.base_z},
                           {"severity", c.severity}});
    nlohmann::json prisms = nlohmann::json::array();
    for (const auto& b : m.world.prisms) {
      nlohmann::json corners = nlohmann::json::array();
      for (const Vec2& v : b.footprint) corners.push_back({v.x(), v.y()});
      prisms.push_back({{"id", b.id},
                        {"footprint", corners},
                        {"height_m", b.height},
                        {"base_z", b.base_z},
                        {"severity", b.severity}});
    }
    nlohmann::json j = {{"name", m.name},
                        {"area_size_m", {m.world.area.x_max_m, m.world.area.y_max_m, m.world.area.height_m}},
                        {"start", {m.start.x(), m.start.y(), m.start.z()}},
                        {"goal", {m.goal.x(), m.goal.y(), m.goal.z()}},
                        {"altitude_band_m", {m.band.min_m, m.band.max_m}},
                        {"safety_radius_m", m.vehicle.safety_radius_m},
                        {"terrain", m.world.terrain.is_flat()
                                        ? nlohmann::json{{"flat_z", m.world.terrain.flat_height()}}
                                        : nlohmann::json{{"grid_cells", m.world.terrain.elevation_grid().z.size()}}},
                        {"obstacles", obstacles},
                        {"prisms", prisms}};
    if (m.world.area.is_polygon()) {  // a field of three or more corners: area_size_m is its bounding box
      nlohmann::json corners = nlohmann::json::array();
      for (const Vec2& v : m.world.area.polygon) corners.push_back({v.x(), v.y()});
      j["area_polygon"] = corners;
    }
    std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    return kSuccess;
  });
}

}  // namespace

Action add_world_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("world", "Load and check a mission; print its world in the ENU frame as JSON");
  cmd->add_option("MISSION", *file, "Mission file")->required();
  return [file] { return run_world(*file); };
}

}  // namespace uavplan::cli
