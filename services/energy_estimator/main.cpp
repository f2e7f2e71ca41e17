// uavplan-energy-estimator: scores candidates and publishes one result per request.
#include "estimator.hpp"
#include "service_main.hpp"
#include "uavplan/planning/presets.hpp"

int main(int argc, char** argv) {
  namespace dds = uavplan::dds;
  CLI::App app{"uavplan-energy-estimator: admits requests, scores candidates, publishes results"};
  dds::NodeOptions options;
  dds::add_node_options(app, options, dds::default_instance_name("estimator"));
  std::string state_file;
  app.add_option("--state", state_file,
                 "File that keeps the default planner across restarts (written on each change; default: not kept)");
  std::string default_planner = uavplan::planning::kDefaultPreset;
  app.add_option("--default-planner", default_planner,
                 "Algorithm or preset for requests that name no algorithm, until set-default-planner changes it")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return dds::serve("energy estimator", options,
                    [&] { uavplan::estimator::Estimator(options, state_file, default_planner).run(); });
}
