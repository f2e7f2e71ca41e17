// uavplan-planner: one member of the planner pool.
#include <spdlog/spdlog.h>

#include "pool_member.hpp"
#include "service_main.hpp"

int main(int argc, char** argv) {
  using namespace uavplan;
  CLI::App app{"uavplan-planner: runs GEPSO (or any registered algorithm) islands for the planner pool"};
  planner::MemberOptions options;
  options.node.profile = UAVPLAN_DEFAULT_PROFILE;
  uavplan::dds::add_node_options(app, options.node, uavplan::dds::default_instance_name("planner"));
  app.add_option("--islands", options.islands, "Islands (threads) this member runs per request")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  uavplan::dds::install_stop_handlers();
  try {
    planner::PoolMember member(options);
    spdlog::info("planner '{}' up on domain {} with {} island(s)", options.node.name, options.node.domain,
                 options.islands);
    member.run();
    spdlog::info("planner stopping");
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}
