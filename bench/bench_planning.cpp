// Whole runs on the orchard mission: one GEPSO 100 x 100 swarm, and a
// 4-island archipelago (on this 2-core machine: 4 threads on 2 cores).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "bench_fixture.hpp"
#include "mission_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/island/archipelago.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/reference_routes.hpp"

using namespace uavplan;

namespace {

optim::SwarmSettings paper_settings(std::map<std::string, double> params = {}) {
  optim::SwarmSettings s;
  s.particles = 100;
  s.iterations = 100;
  s.seed = 1;
  s.params = std::move(params);
  return s;
}

// One 100 x 100 GEPSO swarm on the orchard under each energy model: the
// paper's sampled one, and the momentum model (target: <= 40 ms).
void gepso_run(benchmark::State& state, std::map<std::string, double> params, bench::Energy energy_model) {
  const mission::Mission m = bench::orchard(energy_model);
  const cost::CostModel cost(m);
  const planning::PathProblem problem(m, cost, 10);
  const auto gepso = optim::find_algorithm("gepso");
  std::uint64_t seed = 1;
  double best = 0;
  for (auto _ : state) {
    auto s = paper_settings(params);
    s.seed = seed++;
    best = optim::run_swarm(*gepso, problem, s, {}).best.cost;
    benchmark::DoNotOptimize(best);
  }
  state.counters["last_best"] = best;
}

void archipelago(benchmark::State& state) {
  const cost::CostModel cost(bench::orchard());
  const planning::PathProblem problem(bench::orchard(), cost, 10);
  const auto gepso = optim::find_algorithm("gepso");
  const island::MigrationPolicy policy{10, 2, std::chrono::milliseconds(200)};
  double wait_ms = 0;
  for (auto _ : state) {
    const auto r =
        island::run_archipelago(static_cast<int>(state.range(0)), *gepso, problem, paper_settings(), policy, {});
    for (const auto& i : r.islands)
      wait_ms += std::chrono::duration<double, std::milli>(i.stats.wait_time).count() / i.stats.epochs;
  }
  state.counters["wait_ms_per_epoch"] =
      wait_ms / static_cast<double>(state.iterations() * static_cast<std::size_t>(state.range(0)));
}

}  // namespace

BENCHMARK_CAPTURE(gepso_run, paper_100x100, std::map<std::string, double>{}, bench::Energy::paper)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gepso_run, momentum_100x100, std::map<std::string, double>{}, bench::Energy::momentum)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gepso_run, momentum_speed_range_100x100, std::map<std::string, double>{},
                  bench::Energy::momentum_speeds)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gepso_run, init_line_vrand_decay_100x100,
                  std::map<std::string, double>{{"init_line", 0.1}, {"vrand_decay", 1}}, bench::Energy::paper)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(archipelago)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

// Issue 7's scale target: a 2 km forest, planned with the default preset on
// one core (one island), the reference routes (seeding) included; and the
// routes alone.
namespace {

mission::Mission forest(int trees) {
  mission::Mission m;
  m.name = "forest";
  m.world.area.x_max_m = m.world.area.y_max_m = 2000;
  m.world.area.height_m = 30;
  m.start = {5, 5, 2};
  m.goal = {1995, 1995, 2};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(20, 1980);
  for (int k = 0; k < trees; ++k) {
    world::Cylinder c;
    c.id = std::to_string(k);  // (not "t" + ...: a GCC 12 -Wrestrict false positive)
    c.center = {u(rng), u(rng)};
    c.radius = 0.8;
    c.height = 6;
    m.world.obstacles.push_back(c);
  }
  m.world.settle_obstacles_on_terrain();
  m.planner = planning::with_preset(m.planner, planning::kDefaultPreset, false);
  m.planner.islands = 1;
  m.planner.particles = 50;
  m.planner.iterations = 60;
  m.planner.waypoints = 0;  // auto
  return m;
}

void plan_forest(benchmark::State& state) {
  const auto m = forest(static_cast<int>(state.range(0)));
  double j = 0, slowest_s = 0;
  bool flyable = false;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = planning::plan_mission(
        m, {true}, optim::Termination(optim::Termination::Clock::now() + std::chrono::seconds(60)));
    slowest_s = std::max(slowest_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    j = r.cost.J_total;
    flyable = r.cost.flyable;
  }
  state.counters["J_total"] = j;
  state.counters["flyable"] = flyable;
  state.counters["of_2s_target"] = slowest_s / 2.0;  // issue 29: 10,000 trees in at most 2 s on one core
}

void routes_forest(benchmark::State& state) {
  const auto m = forest(static_cast<int>(state.range(0)));
  double length = 0;
  for (auto _ : state) length = planning::reference_routes(m).front().length_2d_m;
  state.counters["length_m"] = length;
}

}  // namespace

BENCHMARK(plan_forest)->Arg(2000)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(routes_forest)->Arg(2000)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(3);

// Issue 29's long mission: a 2.5 km x 40 m corridor of 4,000 trees, the
// default preset and deadline (10 s), `auto` waypoints. Counters: the
// route's waypoints, the share of the deadline the routes took (at most
// planning::kRouteShare and one stage), and of the whole plan.
namespace {

void plan_corridor(benchmark::State& state) {
  auto m = test::corridor_mission(2500, 4000, 40, 30);
  m.planner = planning::with_preset(m.planner, planning::kDefaultPreset, false);
  m.planner.waypoints = 0;
  double routes_s = 0, plan_s = 0;
  planning::PlanResult r;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto searched = planning::searched_mission(m, true);
    routes_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(searched.routes.size());
    const auto t1 = std::chrono::steady_clock::now();
    r = planning::plan_mission(
        m, {true},
        optim::Termination(optim::Termination::Clock::now() +
                           std::chrono::milliseconds(static_cast<long>(1000 * m.planner.deadline_s))));
    plan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  state.counters["flyable"] = r.cost.flyable;
  state.counters["battery_pct"] = r.cost.battery_percent;
  state.counters["clear_m"] = r.cost.min_clearance_m;
  state.counters["inside_area"] = r.cost.inside_area;
  state.counters["waypoints"] = static_cast<double>(r.path.size()) - 2;
  state.counters["routes_of_deadline"] = routes_s / m.planner.deadline_s;
  state.counters["plan_of_deadline"] = plan_s / m.planner.deadline_s;
  state.counters["J_total"] = r.cost.J_total;
}

}  // namespace

BENCHMARK(plan_corridor)->Unit(benchmark::kMillisecond)->Iterations(1);
