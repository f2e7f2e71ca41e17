// uavplan-world-model: serves the world (area, terrain, FCL cylinders).
#include <spdlog/spdlog.h>

#include "convert.hpp"
#include "service_main.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "world_model.hpp"

int main(int argc, char** argv) {
  using namespace uavplan;
  CLI::App app{"uavplan-world-model: serves the mission world over DDS"};
  uavplan::dds::NodeOptions options;
  options.profile = UAVPLAN_DEFAULT_PROFILE;
  uavplan::dds::add_node_options(app, options, uavplan::dds::default_instance_name("world-model"));
  std::string world_file;
  app.add_option("--world", world_file,
                 "Mission file whose world to serve at start (else: none until a client sets one)");
  CLI11_PARSE(app, argc, argv);
  uavplan::dds::install_stop_handlers();
  try {
    std::optional<uavplan::msg::WorldData> initial;
    if (!world_file.empty()) initial = uavplan::dds::world_to_msg(mission::load_mission_file(world_file));
    world_model::WorldModel service(options, std::move(initial));
    spdlog::info("world model '{}' up on domain {}", options.name, options.domain);
    service.run();
    spdlog::info("world model stopping");
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}
