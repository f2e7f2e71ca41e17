// uavplan-energy-estimator: admits requests, scores candidates and publishes one result per request.
#include "estimator.hpp"
#include "service_main.hpp"
#include "uavplan/planning/presets.hpp"

int main(int argc, char** argv) {
  namespace dds = uavplan::dds;
  CLI::App app{"uavplan-energy-estimator: admits requests, scores candidates, publishes results"};
  dds::NodeOptions node;
  dds::add_node_options(app, node, dds::default_instance_name("estimator"));
  uavplan::estimator::EstimatorOptions options;
  options.default_planner = uavplan::planning::kDefaultPreset;
  app.add_option("--state", options.state_file,
                 "File that keeps the default planner across restarts (written on each change; default: not kept)");
  app.add_option("--default-planner", options.default_planner,
                 "Algorithm or preset for requests that name no algorithm, until set-default-planner changes it")
      ->capture_default_str();
  app.add_option("--max-queued", options.queue.max_queued,
                 "Requests that may wait for islands; beyond it a request is answered BUSY")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app.add_option("--max-per-client", options.queue.max_per_client,
                 "Requests one client (DDS participant) may have waiting; beyond it its requests are answered BUSY")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app.add_option("--max-missions", options.max_missions,
                 "Missions of several legs planned at once (a thread each); beyond it a mission is answered BUSY")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  double max_wait_s = 30;
  app.add_option("--max-queue-wait", max_wait_s,
                 "Seconds a request may wait for admission (a request may ask for less); then it is answered BUSY")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  options.queue.max_wait = std::chrono::milliseconds(static_cast<long>(max_wait_s * 1000));
  dds::serve("energy estimator", node, [&] { uavplan::estimator::Estimator(node, options).run(); });
}
