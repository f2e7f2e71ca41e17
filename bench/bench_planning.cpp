// Whole runs on the orchard mission: one GEPSO 100 x 100 swarm, and a
// 4-island archipelago (on this 2-core machine: 4 threads on 2 cores).
#include <benchmark/benchmark.h>

#include "bench_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/island/archipelago.hpp"
#include "uavplan/optim/registry.hpp"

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

void gepso_run(benchmark::State& state, std::map<std::string, double> params) {
  const cost::CostModel cost(bench::orchard());
  const planning::PathProblem problem(bench::orchard(), cost, 10);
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

BENCHMARK_CAPTURE(gepso_run, paper_100x100, std::map<std::string, double>{})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gepso_run, init_line_vrand_decay_100x100,
                  std::map<std::string, double>{{"init_line", 0.1}, {"vrand_decay", 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(archipelago)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();
