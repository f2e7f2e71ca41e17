// uavplan-energy-estimator: scores candidates and publishes one result per request.
#include <spdlog/spdlog.h>

#include "estimator.hpp"
#include "service_main.hpp"

int main(int argc, char** argv) {
  using namespace uavplan;
  CLI::App app{"uavplan-energy-estimator: admits requests, scores candidates, publishes results"};
  uavplan::dds::NodeOptions options;
  options.profile = UAVPLAN_DEFAULT_PROFILE;
  uavplan::dds::add_node_options(app, options, uavplan::dds::default_instance_name("estimator"));
  CLI11_PARSE(app, argc, argv);
  uavplan::dds::install_stop_handlers();
  try {
    estimator::Estimator service(options);
    spdlog::info("energy estimator '{}' up on domain {}", options.name, options.domain);
    service.run();
    spdlog::info("energy estimator stopping");
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}
