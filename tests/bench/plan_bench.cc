// Plan cycle benchmark (issue 5). The figure: terrain map + C-space + A* for a 20 x 20 m map
// at 0.1 m with 32 headings, p99 <= 20 ms on one core. The sweep is synthetic: a 4 m wide
// corridor winding across the map (centre line y = 3 sin(x / 4) m), floor points every
// 5 cm with a 0.1 m rail along the centre line and rubble piles, walls to 2.5 m and a roof
// at 2.5 m (~120 k points); the plan runs from x = -8.5 m to x = +8.5 m on the centre line.
// Per-cycle times (thread CPU and wall) are kept for every iteration; p50/p99/max are
// reported as counters (milliseconds).
// Heap regimes (docs/notes-plan-speed.md): each repetition frees its 20 MB workspace at the
// end, which raises glibc's dynamic mmap / trim thresholds, so from the second repetition on
// the per-cycle arrays (terrain grid, C-space layers, ~8 MB) are reused from the heap. The
// first repetition is the regime of a process that keeps its workspace (the navigator): the
// freed heap top is trimmed after every cycle and faulted back in by the next. Run with
// GLIBC_TUNABLES=glibc.malloc.trim_threshold=268435456:glibc.malloc.mmap_threshold=33554432
// to see every repetition without those faults.
//   ninja -C build-nav plan_bench && taskset -c 1 build-nav/tests/plan_bench
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "plan/astar.h"
#include "plan/cspace.h"
#include "terrain/terrain_map.h"

namespace {

using adit::Point2;
using adit::Pose2;
using adit::VehicleParams;
using adit::terrain::Point3;

double CenterY(double x_m) { return 3.0 * std::sin(x_m / 4.0); }

std::vector<Point3> CorridorSweep() {
  std::vector<Point3> points;
  const double half_width_m = 2.0;
  for (double x = -10.0 + 0.025; x < 10.0; x += 0.05) {
    const double yc = CenterY(x);
    for (double y = yc - half_width_m; y <= yc + half_width_m; y += 0.05) {
      double z = 0.02 * std::sin(3.0 * x) * std::cos(2.0 * y);  // gentle floor
      if (std::fabs(y - yc) < 0.05) z += 0.1;                   // the rail
      const double dx = std::fmod(x + 10.0, 5.0) - 2.5;         // a rubble pile every 5 m, off-centre
      if (std::hypot(dx, y - (yc + 1.2)) < 0.4) z += 0.3;
      points.push_back({x, y, z});
      points.push_back({x, y, 2.5});  // the roof
    }
    for (double z = 0.0; z <= 2.5; z += 0.05) {  // the two walls
      points.push_back({x, yc - half_width_m - 0.05, z});
      points.push_back({x, yc + half_width_m + 0.05, z});
    }
  }
  return points;
}

double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const std::size_t i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size()))) - 1;
  return values[std::min(i, values.size() - 1)];
}

struct Cycle {
  bool ok = false;
  std::int64_t expansions = 0;
  double cost = 0.0;
};

Cycle PlanCycle(const std::vector<Point3>& sweep, adit::plan::AStarWorkspace* workspace) {
  const VehicleParams vehicle;
  adit::Outcome<adit::terrain::TerrainMap> map = adit::terrain::BuildTerrainMap(sweep, {}, vehicle);
  if (!map.ok()) return {};
  adit::Outcome<adit::plan::CSpace> cspace =
      adit::plan::BuildCSpace(adit::terrain::CostGrid(map.value()), adit::plan::FootprintParams{}, vehicle);
  if (!cspace.ok()) return {};
  const double yaw_start = std::atan(0.75 * std::cos(-8.5 / 4.0));
  const adit::plan::PlanResult plan = adit::plan::PlanPath(cspace.value(), Pose2{-8.5, CenterY(-8.5), yaw_start},
                                                           Point2{8.5, CenterY(8.5)}, adit::plan::AStarParams{},
                                                           workspace);
  return {plan.ok, plan.expansions, plan.cost};
}

void BM_PlanCycle(benchmark::State& state) {
  const std::vector<Point3> sweep = CorridorSweep();
  std::vector<double> cpu_ms, wall_ms;
  Cycle cycle;
  adit::plan::AStarWorkspace workspace;  // kept across cycles, as a planner object would
  for (auto _ : state) {
    const double cpu0 = ThreadCpuMs();
    const auto wall0 = std::chrono::steady_clock::now();
    cycle = PlanCycle(sweep, &workspace);
    benchmark::DoNotOptimize(cycle);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count());
    cpu_ms.push_back(ThreadCpuMs() - cpu0);
  }
  if (!cycle.ok) state.SkipWithError("the plan failed on the synthetic corridor");
  state.counters["points"] = static_cast<double>(sweep.size());
  state.counters["expansions"] = static_cast<double>(cycle.expansions);
  state.counters["path_cost"] = cycle.cost;
  state.counters["cpu_p50_ms"] = Percentile(cpu_ms, 0.50);
  state.counters["cpu_p99_ms"] = Percentile(cpu_ms, 0.99);
  state.counters["cpu_max_ms"] = Percentile(cpu_ms, 1.0);
  state.counters["wall_p50_ms"] = Percentile(wall_ms, 0.50);
  state.counters["wall_p99_ms"] = Percentile(wall_ms, 0.99);
}
BENCHMARK(BM_PlanCycle)->Unit(benchmark::kMillisecond)->Iterations(200);

// The stages alone, to see where a cycle's time goes.
void BM_TerrainMap(benchmark::State& state) {
  const std::vector<Point3> sweep = CorridorSweep();
  for (auto _ : state) benchmark::DoNotOptimize(adit::terrain::BuildTerrainMap(sweep, {}, VehicleParams{}));
}
BENCHMARK(BM_TerrainMap)->Unit(benchmark::kMillisecond);

void BM_CSpace(benchmark::State& state) {
  const auto map = adit::terrain::BuildTerrainMap(CorridorSweep(), {}, VehicleParams{});
  const auto grid = adit::terrain::CostGrid(map.value());
  for (auto _ : state) benchmark::DoNotOptimize(adit::plan::BuildCSpace(grid, {}, VehicleParams{}));
}
BENCHMARK(BM_CSpace)->Unit(benchmark::kMillisecond);

void BM_AStar(benchmark::State& state) {
  const VehicleParams vehicle;
  const auto map = adit::terrain::BuildTerrainMap(CorridorSweep(), {}, vehicle);
  const auto cspace = adit::plan::BuildCSpace(adit::terrain::CostGrid(map.value()), {}, vehicle);
  const double yaw_start = std::atan(0.75 * std::cos(-8.5 / 4.0));
  adit::plan::PlanResult plan;
  adit::plan::AStarWorkspace workspace;
  for (auto _ : state) {
    plan = adit::plan::PlanPath(cspace.value(), Pose2{-8.5, CenterY(-8.5), yaw_start}, Point2{8.5, CenterY(8.5)},
                                adit::plan::AStarParams{}, &workspace);
    benchmark::DoNotOptimize(plan);
  }
  state.counters["expansions"] = static_cast<double>(plan.expansions);
  state.counters["searches"] = static_cast<double>(plan.searches);
  state.counters["path_states"] = static_cast<double>(plan.path.size());
  if (!plan.ok) state.SkipWithError(plan.why.c_str());
}
BENCHMARK(BM_AStar)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
