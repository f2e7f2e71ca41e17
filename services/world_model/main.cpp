// uavplan-world-model: serves the world (area, terrain, cylinders) and clearance queries.
#include "convert.hpp"
#include "service_main.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "world_model.hpp"

int main(int argc, char** argv) {
  namespace dds = uavplan::dds;
  CLI::App app{"uavplan-world-model: serves the mission world over DDS"};
  dds::NodeOptions options;
  dds::add_node_options(app, options, dds::default_instance_name("world-model"));
  std::string world_file;
  app.add_option("--world", world_file,
                 "Mission file whose world to serve at start (else: none until a client sets one)");
  CLI11_PARSE(app, argc, argv);
  dds::serve("world model", options, [&] {
    std::optional<uavplan::msg::WorldData> initial;
    if (!world_file.empty()) initial = dds::world_to_msg(uavplan::mission::load_mission_file(world_file));
    uavplan::world_model::WorldModel(options, std::move(initial)).run();
  });
}
