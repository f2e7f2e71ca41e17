// uavplan-energy-estimator: scores candidates and publishes one result per request.
#include "estimator.hpp"
#include "service_main.hpp"

int main(int argc, char** argv) {
  namespace dds = uavplan::dds;
  CLI::App app{"uavplan-energy-estimator: admits requests, scores candidates, publishes results"};
  dds::NodeOptions options;
  dds::add_node_options(app, options, dds::default_instance_name("estimator"));
  CLI11_PARSE(app, argc, argv);
  return dds::serve("energy estimator", options, [&] { uavplan::estimator::Estimator(options).run(); });
}
