// uavplan-energy-estimator: scores candidates and publishes one result per request.
#include "estimator.hpp"
#include "service_main.hpp"

int main(int argc, char** argv) {
  namespace dds = uavplan::dds;
  CLI::App app{"uavplan-energy-estimator: admits requests, scores candidates, publishes results"};
  dds::NodeOptions options;
  dds::add_node_options(app, options, dds::default_instance_name("estimator"));
  std::string state_file;
  app.add_option("--state", state_file,
                 "File that keeps the default planner across restarts (written on each change; default: not kept)");
  CLI11_PARSE(app, argc, argv);
  return dds::serve("energy estimator", options, [&] { uavplan::estimator::Estimator(options, state_file).run(); });
}
