#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/io/path_file.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/mission_loader.hpp"

namespace uavplan::cli {

namespace {

struct EvaluateArgs {
  std::string mission;
  std::string path;
  bool energy_ignored = false;
};

int run_evaluate(const EvaluateArgs& args) {
  return exit_code_of([&] {
    const mission::Mission m = mission::load_mission_file(args.mission);
    const Path path = io::read_path_file(args.path);
    const cost::CostModel cost(m, args.energy_ignored ? 0.0 : m.weights.energy);
    nlohmann::json j = io::breakdown_to_json(cost.breakdown(path));
    const double clearance = cost.clearance().min_clearance_m(path);
    j["min_clearance_m"] = std::isfinite(clearance) ? nlohmann::json(clearance) : nlohmann::json(nullptr);
    j["battery_margin_J"] = m.vehicle.energy.e_max_j - j["energy_J"].get<double>();
    std::printf("%s\n", j.dump(2).c_str());
    return kSuccess;
  });
}

}  // namespace

Action add_evaluate_command(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Score a path with the cost model; prints one JSON object");
  cmd->add_option("MISSION", args->mission, "Mission file")->required();
  cmd->add_option("PATH", args->path, "CSV of x,y,z lines (ENU, start and goal included) or a result.json")->required();
  cmd->add_flag("--energy-ignored", args->energy_ignored, "Score with p_energy = 0");
  return [args] { return run_evaluate(*args); };
}

}  // namespace uavplan::cli
