// uavplan: the ground-control-station client.
#include <cstdio>
#include <map>
#include <new>
#include <string>

#include "commands.hpp"

int uavplan::cli::exit_code_of(const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    return kBadInput;
  }
}

int main(int argc, char** argv) {
  using namespace uavplan::cli;
  CLI::App app{"uavplan: energy-aware quadcopter path planning (GEPSO)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("uavplan ") + UAVPLAN_VERSION);
  std::map<std::string, Action> actions;
  actions["plan"] = add_plan_command(app);
  actions["evaluate"] = add_evaluate_command(app);
  actions["world"] = add_world_command(app);
  actions["status"] = add_status_command(app);
  actions["set-default-planner"] = add_set_default_planner_command(app);
  actions["launch"] = add_launch_command(app);
  actions["bench"] = add_bench_command(app);
  actions["bench-energy"] = add_energy_bench_command(app);
  actions["optimum"] = add_optimum_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;  // bad input is exit code 2, whatever CLI11 would return
  }
  // Nothing escapes as an abort: an exception a command did not expect is one
  // line and exit code 4.
  try {
    for (const auto* sub : app.get_subcommands()) return actions.at(sub->get_name())();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "uavplan: out of memory\n");
    return kSystemError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    return kSystemError;
  }
  return kBadInput;
}
