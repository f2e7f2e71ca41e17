// `uavplan bench MISSION`: the benchmark protocol of optimizers.md (paper
// Section 5.2): seeds 1..runs for GEPSO, PSO, theta-PSO and TLBO (and GEPSO
// with its options), RRT* at GEPSO's median wall time, and energy-aware
// against energy-ignored GEPSO. Writes runs.csv, table.md, convergence.png/.svg.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "commands.hpp"
#include "mission_ranges.hpp"
#include "output_stage.hpp"
#include "plots.hpp"
#include "progress_bar.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/reference_routes.hpp"

namespace uavplan::cli {

namespace {

struct BenchArgs {
  std::string mission;
  std::string out = "out/bench";
  int runs = 30;
  std::optional<int> iterations, particles;
  bool rrtstar = true;
};

struct Variant {
  std::string label;  // what table.md and runs.csv call it
  std::string algorithm;
  std::map<std::string, double> params;
  bool energy_ignored = false;
};

struct Run {
  Variant variant;  // by value: the variant list grows while runs are kept
  std::uint64_t seed = 0;
  planning::PlanResult result;
  int convergence_iteration = 0;
};

std::string options_text(const std::map<std::string, double>& params) {
  std::ostringstream s;
  for (const auto& [k, v] : params) s << (s.tellp() > 0 ? ";" : "") << k << "=" << v;
  return s.tellp() > 0 ? s.str() : "paper defaults";
}

// First iteration whose best is within 0.1 % of the run's final best.
int convergence_iteration(const std::vector<double>& curve) {
  if (curve.empty() || !std::isfinite(curve.back())) return static_cast<int>(curve.size());
  const double final = curve.back();
  for (std::size_t t = 0; t < curve.size(); ++t)
    if (std::abs(curve[t] - final) <= 1e-3 * std::abs(final)) return static_cast<int>(t + 1);
  return static_cast<int>(curve.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void write_runs_csv(const std::string& path, const std::vector<Run>& runs, double optimum) {
  std::ostringstream s;
  s << "variant,algorithm,options,seed,energy_ignored,J_total,J_area,length_m,energy_J,feasible,collision_free,"
       "above_terrain,within_band,inside_area,flyable,min_clearance_m,flight_time_s,battery_percent,"
       "evaluations,wall_time_s,convergence_iteration,time_to_first_solution_s,length_to_optimum\n";
  for (const Run& r : runs) {
    const auto& c = r.result.cost;
    s << r.variant.label << "," << r.variant.algorithm << "," << options_text(r.variant.params) << "," << r.seed << ","
      << r.variant.energy_ignored << "," << c.J_total << "," << c.J_area << "," << c.length_m << "," << c.energy_J
      << "," << c.feasible << "," << c.collision_free << "," << c.above_terrain << "," << c.within_band << ","
      << c.inside_area << "," << c.flyable << "," << c.min_clearance_m << "," << c.flight_time_s << ","
      << c.battery_percent << "," << r.result.evaluations << "," << r.result.wall_time_s << ","
      << r.convergence_iteration << "," << r.result.time_to_first_solution_s << ","
      << (optimum > 0 ? c.length_m / optimum : NAN) << "\n";
  }
  io::write_file_atomically(path, s.str());
}

std::vector<const Run*> runs_of(const std::vector<Run>& runs, const std::string& label) {
  std::vector<const Run*> out;
  for (const Run& r : runs)
    if (r.variant.label == label) out.push_back(&r);
  return out;
}

std::string table_md(const BenchArgs& a, const mission::Mission& m, const std::vector<Variant>& variants,
                     const std::vector<Run>& runs, double rrt_budget, double optimum) {
  std::ostringstream s;
  s << "# Benchmark: " << m.name << "\n\n"
    << a.runs << " runs per algorithm (seeds 1.." << a.runs << "), " << m.planner.particles << " particles x "
    << m.planner.iterations << " iterations, one swarm per run; RRT* at GEPSO's median wall time (" << rrt_budget * 1000
    << " ms; informed RRT* and BIT* likewise). Costs are J_total of cost-model.md; the exact optimum of "
       "energy-ignored planning (uavplan optimum) is "
    << (optimum > 0 ? std::to_string(optimum) + " m" : std::string("not defined here (terrain)"))
    << ". \"Median length / shortest\" compares like with like: the median path length against that shortest "
       "length (the costs add the energy term, which a length has not).\n\n"
    << "| Algorithm | Options | Min cost | Median cost | Max cost | Median length / shortest | Feasible | Flyable | "
       "Convergence iteration | Evaluations | Median wall time (ms) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Variant& v : variants) {
    const auto rs = runs_of(runs, v.label);
    if (rs.empty() || v.energy_ignored) continue;
    std::vector<double> j, wall, length;
    double iters = 0, evals = 0;
    int feasible = 0, flyable = 0;
    for (const Run* r : rs) {
      flyable += r->result.cost.flyable;
      j.push_back(r->result.cost.J_total);
      length.push_back(r->result.cost.length_m);
      wall.push_back(r->result.wall_time_s * 1000);
      iters += r->convergence_iteration;
      evals += static_cast<double>(r->result.evaluations);
      feasible += r->result.cost.feasible;
    }
    const auto n = static_cast<double>(rs.size());
    char row[512];
    char ratio[32] = "-";
    if (optimum > 0) std::snprintf(ratio, sizeof ratio, "%.4f", median(length) / optimum);
    std::snprintf(row, sizeof row, "| %s | %s | %.2f | %.2f | %.2f | %s | %d/%zu | %d/%zu | %s | %.0f | %.1f |\n",
                  v.label.c_str(), options_text(v.params).c_str(), *std::min_element(j.begin(), j.end()), median(j),
                  *std::max_element(j.begin(), j.end()), ratio, feasible, rs.size(), flyable, rs.size(),
                  planning::is_sampling_planner(v.algorithm)
                      ? "-"
                      : std::to_string(static_cast<int>(std::lround(iters / n))).c_str(),
                  evals / n, median(wall));
    s << row;
  }
  s << "\n## Energy-aware against energy-ignored planning\n\n"
    << "| GEPSO | median energy_J, energy-aware | median energy_J, energy-ignored | reduction | all constraints held "
       "|\n"
    << "|---|---|---|---|---|\n";
  for (const Variant& v : variants) {
    if (!v.energy_ignored) continue;
    const std::string aware_label = v.label.substr(0, v.label.find(" (energy-ignored)"));
    const auto aware = runs_of(runs, aware_label), ignored = runs_of(runs, v.label);
    std::vector<double> ea, ei;
    bool held = true;
    for (const Run* r : aware) ea.push_back(r->result.cost.energy_J), held &= r->result.cost.feasible;
    for (const Run* r : ignored) ei.push_back(r->result.cost.energy_J), held &= r->result.cost.feasible;
    char row[256];
    std::snprintf(row, sizeof row, "| %s | %.1f | %.1f | %.2f %% | %s |\n", aware_label.c_str(), median(ea), median(ei),
                  100 * (median(ei) - median(ea)) / median(ei), held ? "yes" : "no (see runs.csv)");
    s << row;
  }
  return s.str();
}

// Mean best cost per iteration for each algorithm (finite runs only), via gnuplot.
void plot_convergence(const std::string& dir, const std::vector<Variant>& variants, const std::vector<Run>& runs) {
  std::ofstream dat(dir + "/convergence.dat");
  std::vector<std::string> plotted;
  for (const Variant& v : variants) {
    if (v.energy_ignored || planning::is_sampling_planner(v.algorithm)) continue;
    const auto rs = runs_of(runs, v.label);
    std::size_t length = 0;
    for (const Run* r : rs) length = std::max(length, r->result.convergence.size());
    dat << "# " << v.label << "\n";
    for (std::size_t t = 0; t < length; ++t) {
      double sum = 0;
      int n = 0;
      for (const Run* r : rs)
        if (t < r->result.convergence.size() && std::isfinite(r->result.convergence[t]))
          sum += r->result.convergence[t], ++n;
      if (n > 0) dat << t + 1 << " " << sum / n << "\n";
    }
    dat << "\n\n";
    plotted.push_back(v.label);
  }
  dat.close();
  std::ostringstream plot;
  for (std::size_t i = 0; i < plotted.size(); ++i)
    plot << (i ? ", " : "") << "'../convergence.dat' index " << i << " with lines lw 2 title "
         << gnuplot_quote(plotted[i]) << " noenhanced";
  std::filesystem::create_directories(dir + "/plot-data");
  render_with_gnuplot(dir, "convergence",
                      "set title 'Mean best cost per iteration'\nset xlabel 'iteration'\nset ylabel 'J_{total}'\n"
                      "set logscale y\nset grid\nset key top right\nplot " +
                          plot.str() + "\n");
}

// The paths of seed 1: energy-aware and energy-ignored GEPSO (with its
// options) and RRT*, in the top view, altitude and power plots.
void plot_paths(const std::string& dir, const mission::Mission& m, const std::vector<Run>& runs) {
  std::vector<PlottedPath> paths;
  for (const auto& [label, title] :
       {std::pair{"GEPSO+options", "GEPSO+options, energy-aware"},
        std::pair{"GEPSO+options (energy-ignored)", "GEPSO+options, energy-ignored"}, std::pair{"RRT*", "RRT*"}})
    for (const Run* r : runs_of(runs, label))
      if (r->seed == 1 && r->result.path.size() >= 2) paths.push_back({title, r->result.path, r->result.speeds, {}});
  for (const auto& failure : write_path_plots(dir, m, paths))
    std::fprintf(stderr, "uavplan: warning: plot %s: %s\n", failure.plot.c_str(), failure.reason.c_str());
}

int run_bench(const BenchArgs& a) {
  mission::Mission m = mission::load_mission_file(a.mission);
  if (a.iterations) m.planner.iterations = *a.iterations;
  if (a.particles) m.planner.particles = *a.particles;
  m.planner.islands = 1;  // the protocol: one swarm per run
  m.planner.migration.migrants = std::min(m.planner.migration.migrants, m.planner.particles - 1);
  const std::map<std::string, double> tuned{{"init_line", 0.1}, {"vrand_decay", 1}};
  std::vector<Variant> variants{{"GEPSO", "gepso", {}},
                                {"PSO", "pso", {}},
                                {"theta-PSO", "theta-pso", {}},
                                {"TLBO", "tlbo", {}},
                                {"GEPSO+options", "gepso", tuned}};
  // Both readings of GEPSO's v_rand (optimizers.md), and both presets.
  variants.push_back({"GEPSO peer v_rand", "gepso", {{"vrand_peer", 1}}});
  variants.push_back({"GEPSO peer v_rand+init_line", "gepso", {{"vrand_peer", 1}, {"init_line", 0.1}}});
  const auto& best = *planning::find_preset(planning::kDefaultPreset);
  variants.push_back({"preset default", best.algorithm, best.params});
  variants.push_back({"GEPSO (energy-ignored)", "gepso", {}, true});
  variants.push_back({"GEPSO+options (energy-ignored)", "gepso", tuned, true});
  variants.push_back({"preset default (energy-ignored)", best.algorithm, best.params, true});
  std::vector<Run> runs;
  ProgressBar bar("bench", static_cast<int>(variants.size() + (a.rrtstar ? 3 : 0)) * a.runs);
  int done = 0;
  double best_so_far = std::numeric_limits<double>::infinity();  // the bar shows the best J so far
  for (const Variant& v : variants) {
    for (int seed = 1; seed <= a.runs; ++seed) {
      mission::Mission mv = m;
      mv.planner.algorithm = v.algorithm;
      mv.planner.params = v.params;
      mv.planner.seed = static_cast<std::uint64_t>(seed);
      Run r{v, mv.planner.seed, planning::plan_mission(mv, {v.energy_ignored}, {}), 0};
      r.convergence_iteration = convergence_iteration(r.result.convergence);
      runs.push_back(std::move(r));
      best_so_far = std::min(best_so_far, runs.back().result.cost.J_total);
      bar.update(++done, best_so_far);
    }
  }
  std::vector<double> gepso_wall;
  for (const Run* r : runs_of(runs, "GEPSO")) gepso_wall.push_back(r->result.wall_time_s);
  const double budget = std::max(0.01, median(gepso_wall));
  // OMPL's sampling planners at GEPSO's median wall time, scored by the same cost model.
  if (a.rrtstar)
    for (const Variant& sampler :
         {Variant{"RRT*", planning::kRrtStar, {}}, Variant{"informed RRT*", planning::kInformedRrtStar, {}},
          Variant{"BIT*", planning::kBitStar, {}}}) {
      variants.insert(variants.begin() + 4, sampler);
      for (int seed = 1; seed <= a.runs; ++seed) {
        mission::Mission mv = m;
        mv.planner.algorithm = sampler.algorithm;
        mv.planner.params = {{"budget_s", budget}};
        mv.planner.seed = static_cast<std::uint64_t>(seed);
        runs.push_back({sampler, mv.planner.seed, planning::plan_mission(mv, {}, {}), 0});
        bar.update(++done, best_so_far);
      }
    }
  bar.finish();
  // The exact optimum of energy-ignored planning, on flat terrain.
  double optimum = 0;
  if (m.world.terrain.is_flat()) {
    planning::RouteOptions exact;
    exact.count = 1;
    exact.margin_m = 0;
    if (const auto r = planning::reference_routes(m, exact); !r.empty()) optimum = r.front().length_2d_m;
  }
  // Staged and renamed into place (output_stage.hpp): nothing in --out is
  // written through a symlink, and a user's files there stay.
  OutputStage stage(a.out);
  write_runs_csv(stage.dir() + "/runs.csv", runs, optimum);
  const std::string table = table_md(a, m, variants, runs, budget, optimum);
  stage.write("table.md", table);
  plot_convergence(stage.dir(), variants, runs);
  plot_paths(stage.dir(), m, runs);
  stage.commit({"runs.csv", "table.md", "convergence.dat", "convergence.png", "convergence.svg", "top-view.png",
                "top-view.svg", "altitude.png", "altitude.svg", "power.png", "power.svg"});
  std::printf("%s\nwrote %s/runs.csv, table.md, convergence, top-view, altitude, power (.png, .svg)\n", table.c_str(),
              a.out.c_str());
  return kSuccess;
}

}  // namespace

Action add_bench_command(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "The paper's benchmark protocol: table, runs, convergence plot");
  cmd->add_option("MISSION", a->mission, "Mission file")->required();
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--runs", a->runs, "Runs (seeds 1..N) per algorithm")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--iterations", a->iterations, "Iterations (default: the mission's)")
      ->check(mission_range<int>("planner.iterations"));
  cmd->add_option("--particles", a->particles, "Particles (default: the mission's)")
      ->check(mission_range<int>("planner.particles"));
  cmd->add_flag("!--no-rrtstar", a->rrtstar, "Leave RRT* out");
  return [a] { return exit_code_of([&] { return run_bench(*a); }); };
}

}  // namespace uavplan::cli
