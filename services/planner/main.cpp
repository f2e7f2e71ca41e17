// uavplan-planner: one member of the planner pool.
#include "pool_member.hpp"
#include "service_main.hpp"
#include "uavplan/mission/limits.hpp"

int main(int argc, char** argv) {
  namespace dds = uavplan::dds;
  CLI::App app{"uavplan-planner: runs GEPSO (or any registered algorithm) islands for the planner pool"};
  uavplan::planner::MemberOptions options;
  dds::add_node_options(app, options.node, dds::default_instance_name("planner"));
  app.add_option("--islands", options.islands, "Islands (threads) this member runs per request")
      ->check(CLI::Range(1, uavplan::mission::limits::kMaxIslandsPerMember))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  dds::serve("planner", options.node, [&] { uavplan::planner::PoolMember(options).run(); });
}
