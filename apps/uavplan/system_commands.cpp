// `uavplan status` and `uavplan set-default-planner`: the pool as a GCS sees it.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "convert.hpp"

#include "commands.hpp"
#include "planning_client.hpp"

namespace uavplan::cli {

namespace {

struct SystemArgs {
  dds::NodeOptions node;
  double listen_s = 1.5;
  int wait_planners = 0;  // status: wait until this many planners are live
  double wait_s = 0;
  bool json = false;  // status: one JSON object on stdout
  std::string algorithm;
};

void add_node_flags(CLI::App* cmd, SystemArgs& a) {
  a.node.profile = UAVPLAN_DEFAULT_PROFILE;
  a.node.name = "uavplan-client";
  cmd->add_option("--domain", a.node.domain, "DDS domain id")->check(CLI::Range(0, 232));
  cmd->add_option("--profile", a.node.profile, "Fast DDS XML profile")->capture_default_str();
}

int run_status(const SystemArgs& a) {
  dds::PoolClient client(a.node);
  auto view = client.view(std::chrono::milliseconds(static_cast<int>(a.listen_s * 1000)));
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(a.wait_s * 1000));
  while (static_cast<int>(view.planners.size()) < a.wait_planners && std::chrono::steady_clock::now() < until)
    view = client.view(std::chrono::milliseconds(250));
  const int code = static_cast<int>(view.planners.size()) >= a.wait_planners ? kSuccess : kSystemError;
  if (a.json) {
    nlohmann::json services = nlohmann::json::array(), planners = nlohmann::json::array();
    unsigned islands = 0;
    for (const auto& s : view.services)
      services.push_back({{"service", str(s.service())}, {"instance", str(s.instance())}, {"detail", str(s.detail())}});
    for (const auto& p : view.planners) {
      nlohmann::json algorithms = nlohmann::json::array();
      for (const auto& name : p.algorithms()) algorithms.push_back(str(name));
      planners.push_back({{"member_id", str(p.member_id())},
                          {"islands", p.islands()},
                          {"active_requests", p.active_requests()},
                          {"algorithms", algorithms}});
      islands += p.islands();
    }
    const nlohmann::json j = {
        {"domain", a.node.domain},
        {"services", services},
        {"default_planner", view.default_planner ? nlohmann::json(*view.default_planner) : nlohmann::json(nullptr)},
        {"planners", planners},
        {"islands", islands},
        {"exit_code", code}};
    std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    return code;
  }
  std::printf("services\n");
  for (const auto& s : view.services)
    std::printf("  %-18s %-40s %s\n", str(s.service()).c_str(), str(s.instance()).c_str(), str(s.detail()).c_str());
  std::printf("planner pool (default planner: %s)\n", view.default_planner.value_or("unknown").c_str());
  unsigned islands = 0;
  for (const auto& p : view.planners) {
    std::string algorithms;
    for (const auto& name : p.algorithms()) {
      if (!algorithms.empty()) algorithms += ',';
      algorithms += str(name);
    }
    std::printf("  %-40s %u island(s), %u request(s) running, algorithms %s\n", str(p.member_id()).c_str(), p.islands(),
                p.active_requests(), algorithms.c_str());
    islands += p.islands();
  }
  std::printf("%zu planner(s), %u island(s)\n", view.planners.size(), islands);
  return code;
}

int run_set_default(const SystemArgs& a) {
  dds::PoolClient client(a.node);
  if (!client.set_default_planner(a.algorithm, std::chrono::seconds(3))) {
    std::fprintf(stderr,
                 "uavplan: the energy estimator did not take '%s' as the default planner (unknown, or not running)\n",
                 a.algorithm.c_str());
    return kSystemError;
  }
  std::printf("default planner: %s\n", a.algorithm.c_str());
  return kSuccess;
}

}  // namespace

Action add_status_command(CLI::App& app) {
  auto a = std::make_shared<SystemArgs>();
  CLI::App* cmd = app.add_subcommand("status", "List the live services and planner-pool members");
  add_node_flags(cmd, *a);
  cmd->add_option("--listen", a->listen_s, "Seconds to listen for heartbeats")->capture_default_str();
  cmd->add_option("--wait-planners", a->wait_planners, "Wait until this many planners are live (exit 4 if not)");
  cmd->add_option("--wait", a->wait_s, "Seconds to wait for --wait-planners");
  cmd->add_flag("--json", a->json, "Print the services and the pool as one JSON object on stdout");
  return [a] { return exit_code_of([&] { return run_status(*a); }); };
}

Action add_set_default_planner_command(CLI::App& app) {
  auto a = std::make_shared<SystemArgs>();
  CLI::App* cmd = app.add_subcommand("set-default-planner",
                                     "Set the pool-wide default planner: an algorithm or a preset (latched)");
  add_node_flags(cmd, *a);
  cmd->add_option("NAME", a->algorithm, "Algorithm (gepso, pso, theta-pso, tlbo) or preset (default, paper)")
      ->required();
  return [a] { return exit_code_of([&] { return run_set_default(*a); }); };
}

}  // namespace uavplan::cli
