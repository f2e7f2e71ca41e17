// `uavplan bench-energy`: the paper's claim measured honestly (issue 16).
// Energy-aware against energy-ignored planning, and planner-chosen speeds
// against a fixed cruise speed, on the orchard, a hill and the orchard in
// a tailwind and a headwind, under the paper's sampled model and the
// momentum model. Writes table.md and runs.csv; every plan uses the default
// preset.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "output_stage.hpp"
#include "progress_bar.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/presets.hpp"

namespace uavplan::cli {

namespace {

struct EnergyBenchArgs {
  std::string orchard = "examples/orchard.yaml";
  std::string hill = "examples/terrain-hill.yaml";
  std::string out = "out/bench-energy";
  int runs = 5;
};

// One mission under one energy model and speed rule.
struct Setting {
  std::string mission;  // table label
  std::string model;    // paper | momentum
  std::string speeds;   // "3 m/s fixed" | "chosen in [1, 15]"
  mission::Mission m;
};

struct Outcome {
  std::vector<double> aware, ignored;  // energy_J per seed
  int aware_flyable = 0, ignored_flyable = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<Setting> settings(const EnergyBenchArgs& a) {
  const auto orchard = mission::load_mission_file(a.orchard);
  const auto hill = mission::load_mission_file(a.hill);
  // The orchard's route runs towards 71 deg (clockwise from north): wind
  // from 250 deg is nearly a tailwind, from 70 deg nearly a headwind.
  auto tailwind = orchard, headwind = orchard;
  tailwind.wind = {6, 250};
  headwind.wind = {6, 70};
  std::vector<Setting> out;
  for (const auto& [label, base] : {std::pair{"orchard", orchard}, std::pair{"hill", hill},
                                    std::pair{"orchard, 6 m/s tailwind (from 250 deg)", tailwind},
                                    std::pair{"orchard, 6 m/s headwind (from 70 deg)", headwind}}) {
    auto paper = base;
    paper.vehicle.energy.model = mission::EnergyModelKind::paper;
    paper.wind = {};  // the paper model has no wind: the calm mission
    paper.vehicle.speed_range.reset();
    auto fixed = base;
    fixed.vehicle.speed_range.reset();
    auto free = base;
    free.vehicle.speed_range = mission::SpeedRange{1, 15};
    out.push_back({label, "paper",
                   "3 m/s fixed" + std::string(base.wind.speed_mps > 0 ? " (no wind in this model)" : ""), paper});
    out.push_back({label, "momentum", "3 m/s fixed", fixed});
    out.push_back({label, "momentum", "chosen in [1, 15] m/s", free});
  }
  for (auto& s : out) {
    s.m.vehicle.cruise_speed_mps = 3;
    s.m.planner = planning::with_preset(s.m.planner, planning::kDefaultPreset, false);
  }
  return out;
}

std::string table_md(const EnergyBenchArgs& a, const std::vector<Setting>& all, const std::vector<Outcome>& results) {
  std::ostringstream s;
  char row[512];
  s << "# Energy-aware planning, measured\n\n"
    << a.runs << " seeds per row (1.." << a.runs
    << "), the default preset, median energy_J. Energy-ignored planning (p_energy = 0) flies the cruise speed "
       "(cost-model.md 4e), so against a row with chosen speeds it measures both levers at once.\n\n"
    << "| Mission | Energy model | Speeds | Energy-aware (J) | Energy-ignored (J) | Saving | Flyable, aware / ignored "
       "|\n|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto& o = results[i];
    const double aware = median(o.aware), ignored = median(o.ignored);
    std::snprintf(row, sizeof row, "| %s | %s | %s | %.1f | %.1f | %.2f %% | %d/%zu / %d/%zu |\n",
                  all[i].mission.c_str(), all[i].model.c_str(), all[i].speeds.c_str(), aware, ignored,
                  100 * (ignored - aware) / ignored, o.aware_flyable, o.aware.size(), o.ignored_flyable,
                  o.ignored.size());
    s << row;
  }
  s << "\n## Chosen speeds against the fixed cruise speed (momentum model, energy-aware)\n\n"
    << "| Mission | 3 m/s fixed (J) | Chosen speeds (J) | Saving |\n|---|---|---|---|\n";
  for (std::size_t i = 0; i + 1 < all.size(); ++i) {
    if (all[i].model != "momentum" || all[i + 1].model != "momentum") continue;
    const double fixed = median(results[i].aware), chosen = median(results[i + 1].aware);
    std::snprintf(row, sizeof row, "| %s | %.1f | %.1f | %.1f %% |\n", all[i].mission.c_str(), fixed, chosen,
                  100 * (fixed - chosen) / fixed);
    s << row;
  }
  return s.str();
}

int run_energy_bench(const EnergyBenchArgs& a) {
  const auto all = settings(a);
  std::vector<Outcome> results(all.size());
  std::ostringstream csv;
  csv << "mission,model,speeds,seed,energy_ignored,energy_J,length_m,J_total,flight_time_s,flyable\n";
  ProgressBar bar("bench-energy", static_cast<int>(all.size()) * a.runs * 2);
  int done = 0;
  for (std::size_t i = 0; i < all.size(); ++i)
    for (int seed = 1; seed <= a.runs; ++seed)
      for (const bool ignored : {false, true}) {
        mission::Mission m = all[i].m;
        m.planner.seed = static_cast<std::uint64_t>(seed);
        const auto r = planning::plan_mission(m, {ignored}, {});
        // Both columns in the energy the mission's model gives them.
        auto& o = results[i];
        (ignored ? o.ignored : o.aware).push_back(r.cost.energy_J);
        (ignored ? o.ignored_flyable : o.aware_flyable) += r.cost.flyable;
        csv << '"' << all[i].mission << "\"," << all[i].model << ",\"" << all[i].speeds << "\"," << seed << ","
            << ignored << "," << r.cost.energy_J << "," << r.cost.length_m << "," << r.cost.J_total << ","
            << r.cost.flight_time_s << "," << r.cost.flyable << "\n";
        bar.update(++done, r.cost.J_total);
      }
  bar.finish();
  const std::string table = table_md(a, all, results);
  OutputStage stage(a.out);
  stage.write("table.md", table);
  stage.write("runs.csv", csv.str());
  stage.commit({"table.md", "runs.csv"});
  std::printf("%s\nwrote %s/table.md, runs.csv\n", table.c_str(), a.out.c_str());
  return kSuccess;
}

}  // namespace

Action add_energy_bench_command(CLI::App& app) {
  auto a = std::make_shared<EnergyBenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench-energy",
      "Energy-aware against energy-ignored planning and chosen against fixed speeds, on the orchard, a hill and a "
      "windy orchard, under both energy models: table.md, runs.csv");
  cmd->add_option("--orchard", a->orchard, "The orchard mission (also flown in wind)")->capture_default_str();
  cmd->add_option("--hill", a->hill, "The hill mission")->capture_default_str();
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--runs", a->runs, "Seeds per row")->check(CLI::Range(1, 100))->capture_default_str();
  return [a] { return exit_code_of([&] { return run_energy_bench(*a); }); };
}

}  // namespace uavplan::cli
