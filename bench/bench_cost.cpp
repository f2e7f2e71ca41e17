// Cost evaluations per second on the orchard mission (N = 10, 29 trees).
#include <benchmark/benchmark.h>

#include "bench_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"

using namespace uavplan;

namespace {

void evaluations(benchmark::State& state, bool near_converged) {
  const cost::CostModel cost(bench::orchard());
  const planning::PathProblem problem(bench::orchard(), cost, 10);
  const auto xs = bench::decision_vectors(problem, near_converged);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(problem.evaluate(xs[i++ % xs.size()].data()));
  state.counters["evals/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The spec's energy loop sample by sample, for the ratio against the closed form.
void sampled_energy(benchmark::State& state, bool near_converged) {
  const cost::CostModel cost(bench::orchard());
  const planning::PathProblem problem(bench::orchard(), cost, 10);
  const auto xs = bench::decision_vectors(problem, near_converged);
  const cost::EnergyModel energy(bench::orchard().vehicle.energy, bench::orchard().vehicle.cruise_speed_mps);
  std::size_t i = 0;
  for (auto _ : state) {
    const Path p = problem.to_path(xs[i++ % xs.size()].data());
    benchmark::DoNotOptimize(energy.energy_j_sampled(p));
  }
  state.counters["evals/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(evaluations, random_paths, false);
BENCHMARK_CAPTURE(evaluations, near_converged, true);
BENCHMARK_CAPTURE(sampled_energy, random_paths_energy_loop_only, false);
BENCHMARK_CAPTURE(sampled_energy, near_converged_energy_loop_only, true);
