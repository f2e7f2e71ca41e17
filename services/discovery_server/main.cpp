// uavplan-discovery-server: a Fast DDS discovery SERVER for GCS networks
// without multicast (Docker's internal networks, routed links). Every other
// participant is a SUPER_CLIENT of one or two such servers
// (deploy/fastdds/discovery-server.xml); two servers back each other up, so
// that either can die or restart without the pool losing a member.
//
// It carries no uavplan data: it relays discovery, and sends the service
// heartbeat so that `uavplan status` shows it.
#include "service_heartbeat.hpp"
#include "service_main.hpp"

int main(int argc, char** argv) {
  namespace dds = uavplan::dds;
  CLI::App app{"uavplan-discovery-server: Fast DDS discovery server (SERVER role) for networks without multicast"};
  dds::NodeOptions options;
  dds::add_node_options(app, options, dds::default_instance_name("discovery-server"));
  int server_id = 0;
  app.add_option("--server-id", server_id,
                 "Which server of the profile this is: 0 (primary) or 1 (backup); picks the participant profile "
                 "uavplan_discovery_server_ID")
      ->check(CLI::Range(0, 1))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  options.participant_profile = "uavplan_discovery_server_" + std::to_string(server_id);
  dds::serve("discovery server", options, [&] {
    dds::Node node(options);
    dds::ServiceHeartbeat heartbeat(node, options.name, "discovery-server");
    while (!dds::stop_requested()) {
      heartbeat.beat("discovery server " + std::to_string(server_id));
      dds::sleep_unless_stopped(dds::topics::kHeartbeatPeriod);
    }
  });
}
