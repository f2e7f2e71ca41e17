// Cost evaluations per second on the orchard mission (N = 10, 29 trees).
#include <benchmark/benchmark.h>

#include <time.h>

#include "bench_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/cost/paper_energy.hpp"

using namespace uavplan;

namespace {

// The optimiser's objective per energy model: the paper's closed form, the
// momentum model at 3 m/s, with planner-chosen speeds, and those in wind;
// each on ArduCopter's flight (momentum_*, the default: the closed-form
// target) and on 4c's trapezoid profile (trapezoid_*). Issue 26's target:
// an evaluation under arducopter at most 3x one under trapezoid.
void evaluations(benchmark::State& state, bool near_converged, bench::Energy energy_model) {
  const mission::Mission m = bench::orchard(energy_model);
  const cost::CostModel cost(m);
  const planning::PathProblem problem(m, cost, 10);
  const auto xs = bench::decision_vectors(problem, near_converged);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(problem.evaluate(xs[i++ % xs.size()].data()));
  state.counters["evals/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Issue 26's speed target as one figure of one run: each iteration scores
// the same 1024 paths under `autopilot: arducopter` and under `trapezoid`,
// timing each; `ratio` is the first's time over the second's (target <= 3).
void arducopter_over_trapezoid(benchmark::State& state, bool near_converged) {
  const mission::Mission arducopter = bench::orchard(bench::Energy::momentum);
  const mission::Mission trapezoid = bench::orchard(bench::Energy::trapezoid);
  const cost::CostModel cost_a(arducopter), cost_t(trapezoid);
  const planning::PathProblem problem_a(arducopter, cost_a, 10), problem_t(trapezoid, cost_t, 10);
  const auto xs = bench::decision_vectors(problem_a, near_converged);
  // This thread's CPU time, as the benchmark's own CPU column: the machine is shared.
  const auto cpu_s = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  double time_a = 0, time_t = 0;
  for (auto _ : state) {
    const double t0 = cpu_s();
    for (const auto& x : xs) benchmark::DoNotOptimize(problem_a.evaluate(x.data()));
    const double t1 = cpu_s();
    for (const auto& x : xs) benchmark::DoNotOptimize(problem_t.evaluate(x.data()));
    time_a += t1 - t0;
    time_t += cpu_s() - t1;
  }
  const double evals = static_cast<double>(state.iterations() * xs.size());
  state.counters["arducopter_us"] = 1e6 * time_a / evals;
  state.counters["trapezoid_us"] = 1e6 * time_t / evals;
  state.counters["ratio"] = time_a / time_t;
  state.SetLabel(time_a <= 3 * time_t ? "target ratio <= 3: met" : "target ratio <= 3: NOT met");
}

// The spec's energy loop sample by sample, for the ratio against the closed form.
void sampled_energy(benchmark::State& state, bool near_converged) {
  const cost::CostModel cost(bench::orchard());
  const planning::PathProblem problem(bench::orchard(), cost, 10);
  const auto xs = bench::decision_vectors(problem, near_converged);
  const cost::PaperEnergy energy(bench::orchard().vehicle.energy, bench::orchard().vehicle.cruise_speed_mps);
  std::size_t i = 0;
  for (auto _ : state) {
    const Path p = problem.to_path(xs[i++ % xs.size()].data());
    benchmark::DoNotOptimize(energy.energy_j_sampled(p));
  }
  state.counters["evals/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

// The exact momentum profile (17 inflow solves a segment), which the
// objective's tables replace: what reported figures cost.
void exact_momentum_energy(benchmark::State& state, bool near_converged) {
  const mission::Mission m = bench::orchard(bench::Energy::momentum);
  const cost::CostModel cost(m);
  const planning::PathProblem problem(m, cost, 10);
  const auto xs = bench::decision_vectors(problem, near_converged);
  std::size_t i = 0;
  for (auto _ : state) {
    const Path p = problem.to_path(xs[i++ % xs.size()].data());
    benchmark::DoNotOptimize(cost.energy().fly(p).energy_j);
  }
  state.counters["evals/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Every result field of a near-converged path: what the gate and the
// reports cost, ArduCopter's full flight (400 Hz closed loop) against 4c's.
void breakdowns(benchmark::State& state, bench::Energy energy_model) {
  const mission::Mission m = bench::orchard(energy_model);
  const cost::CostModel cost(m);
  const planning::PathProblem problem(m, cost, 10);
  const auto xs = bench::decision_vectors(problem, true, 64);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(cost.breakdown(problem.to_path(xs[i++ % xs.size()].data())).J_total);
  state.counters["evals/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(breakdowns, arducopter, bench::Energy::momentum)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(breakdowns, trapezoid, bench::Energy::trapezoid)->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(arducopter_over_trapezoid, random_paths, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(arducopter_over_trapezoid, near_converged, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(evaluations, random_paths, false, bench::Energy::paper);
BENCHMARK_CAPTURE(evaluations, near_converged, true, bench::Energy::paper);
BENCHMARK_CAPTURE(evaluations, momentum_random_paths, false, bench::Energy::momentum);
BENCHMARK_CAPTURE(evaluations, momentum_near_converged, true, bench::Energy::momentum);
BENCHMARK_CAPTURE(evaluations, momentum_speeds_random_paths, false, bench::Energy::momentum_speeds);
BENCHMARK_CAPTURE(evaluations, momentum_speeds_near_converged, true, bench::Energy::momentum_speeds);
BENCHMARK_CAPTURE(evaluations, momentum_wind_random_paths, false, bench::Energy::momentum_wind);
BENCHMARK_CAPTURE(evaluations, momentum_wind_near_converged, true, bench::Energy::momentum_wind);
BENCHMARK_CAPTURE(evaluations, trapezoid_random_paths, false, bench::Energy::trapezoid);
BENCHMARK_CAPTURE(evaluations, trapezoid_near_converged, true, bench::Energy::trapezoid);
BENCHMARK_CAPTURE(evaluations, trapezoid_speeds_near_converged, true, bench::Energy::trapezoid_speeds);
BENCHMARK_CAPTURE(exact_momentum_energy, random_paths_energy_only, false);
BENCHMARK_CAPTURE(sampled_energy, random_paths_energy_loop_only, false);
BENCHMARK_CAPTURE(sampled_energy, near_converged_energy_loop_only, true);
