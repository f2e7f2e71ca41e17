// What a user waits for: `uavplan plan MISSION --out DIR` as a process, on
// one core, start to exit (loading, seeding, search, every file and plot).
// Issue 15's target: a 3,000-tree forest over 1 km in <= 4 s.
//
// The mission is written fresh (a seeded forest with a geodetic origin, so
// the vehicle files are written too); the command runs pinned to CPU 0
// (bench_process.hpp: no shell, no taskset).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "bench_process.hpp"

namespace {

namespace fs = std::filesystem;

// `trees` trees over `side_m` x `side_m` at 47.4 N, start and goal in
// opposite corners, the orchard's altitude band.
fs::path write_forest(const fs::path& dir, int trees, double side_m) {
  std::mt19937_64 rng(static_cast<unsigned>(trees));
  std::uniform_real_distribution<double> xy(10, side_m - 10), r(0.6, 1.8), h(5, 9);
  const fs::path file = dir / ("forest-" + std::to_string(trees) + ".yaml");
  std::ofstream out(file);
  out << "name: forest-" << trees << "\nframe: enu\narea: {size_m: [" << side_m << ", " << side_m
      << "], height_m: 30, origin: {lat: 47.397742, lon: 8.545594}}\n"
      << "start: {x: 3, y: 3, agl_m: 2}\ngoal: {x: " << side_m - 3 << ", y: " << side_m - 3 << ", agl_m: 2}\n"
      << "altitude_band_m: [0.5, 4.0]\nobstacles:\n";
  for (int k = 0; k < trees; ++k) {
    const double x = xy(rng), y = xy(rng), radius = r(rng), height = h(rng);
    out << "  - {id: tree-" << k + 1 << ", x: " << x << ", y: " << y << ", radius_m: " << radius
        << ", height_m: " << height << "}\n";
  }
  return file;
}

void cli_plan_forest(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / ("uavplan-bench-cli-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path mission = write_forest(dir, static_cast<int>(state.range(0)), static_cast<double>(state.range(1)));
  int exit_code = 0, seed = 0;
  for (auto _ : state) {
    exit_code = uavplan::bench::run_on_one_core({std::string(UAVPLAN_BIN_DIR) + "/uavplan", "plan", mission.string(),
                                                 "--out", (dir / "out").string(), "--seed", std::to_string(++seed)});
    if (exit_code != 0) state.SkipWithError(("uavplan plan exited " + std::to_string(exit_code)).c_str());
  }
  state.counters["flyable"] = exit_code == 0;
  state.counters["vehicle_file"] = fs::exists(dir / "out" / "mission.waypoints");
  fs::remove_all(dir);
}

}  // namespace

BENCHMARK(cli_plan_forest)
    ->Args({3000, 1000})
    ->Args({300, 150})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
