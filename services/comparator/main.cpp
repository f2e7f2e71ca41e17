// uavplan-comparator: OMPL RRT*, informed RRT* and BIT* against the planner
// pool, request by request.
#include "comparator.hpp"
#include "service_main.hpp"

int main(int argc, char** argv) {
  namespace dds = uavplan::dds;
  CLI::App app{
      "uavplan-comparator: runs OMPL RRT*, informed RRT* and BIT* on requests that ask for a comparison and reports "
      "them beside the pool's plan"};
  dds::NodeOptions node;
  dds::add_node_options(app, node, dds::default_instance_name("comparator"));
  uavplan::comparator::ComparatorOptions options;
  app.add_flag("--always", options.always, "Compare every request, not only those that ask");
  app.add_option("--budget", options.budget_s,
                 "Each OMPL planner's wall-clock budget in s (default: the wall time the pool took)")
      ->check(CLI::Range(1e-3, 3600.0));
  app.add_option("--jobs", options.workers, "Threads for the OMPL runs, each run one thread (default 0: one per core)")
      ->check(CLI::Range(0U, 256U));
  CLI11_PARSE(app, argc, argv);
  dds::serve("comparator", node, [&] { uavplan::comparator::Comparator(node, options).run(); });
}
