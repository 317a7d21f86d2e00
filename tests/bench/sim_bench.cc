// Simulator benchmarks. The figure: >= 20 million exact 2-D rays per second on one
// core in the Bruceton world. Rays are laser scans (181 beams over 180 degrees, 80 m range)
// from poses drawn uniformly over the free pixels of fixtures/worlds/bruceton.png (0.5 m
// or more from rock) with a fixed seed; items_per_second is rays per second.
//   ninja -C build-sim sim_bench && build-sim/tests/sim_bench --benchmark_filter=CastRay2
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sim/floor_plan.h"
#include "sim/random.h"
#include "sim/ray_cast.h"

namespace {

using namespace adit::sim;
using adit::Outcome;

constexpr double kPi = 3.14159265358979323846;
const std::string kBruceton = std::string(ADIT_SOURCE_DIR) + "/fixtures/worlds/bruceton.png";

struct Ray {
  adit::Point2 origin;
  double dx, dy;
};

// cell_m 0 takes the WorldParams default.
World LoadBruceton(double cell_m) {
  FloorPlanParams params;
  const adit::Point2 start = PixelCenter(params, 1612, 438, 1580);  // SR portal
  params.start_x_m = start.x_m;
  params.start_y_m = start.y_m;
  WorldParams world_params;
  if (cell_m > 0) world_params.grid_cell_m = cell_m;
  Outcome<World> world = LoadFloorPlan(kBruceton, params, world_params);
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", world.error().message.c_str());
    std::abort();
  }
  return std::move(world).value();
}

// Scan origins on free pixels at least 2 px (0.5 m) from rock, so that they are inside the
// simplified walls too (floor_plan.h, step 3), 181 beams each.
std::vector<Ray> ScanRays(int scans) {
  Outcome<Image> image = ReadPng(kBruceton, 1);
  if (!image.ok()) std::abort();
  const Image& im = image.value();
  std::vector<adit::Point2> free;
  for (int row = 2; row + 2 < im.height; ++row) {
    for (int col = 2; col + 2 < im.width; ++col) {
      bool clear = true;
      for (int j = -2; j <= 2 && clear; ++j)
        for (int i = -2; i <= 2 && clear; ++i) clear = im.At(col + i, row + j) == 255;
      if (clear) free.push_back(PixelCenter(FloorPlanParams{}, im.height, col, row));
    }
  }
  Rng rng(20240613);
  std::vector<Ray> rays;
  for (int s = 0; s < scans; ++s) {
    const adit::Point2 o = free[rng.UniformIndex(free.size())];
    const double yaw = rng.Uniform(-kPi, kPi);
    for (int b = 0; b < 181; ++b) {
      const double a = yaw - kPi / 2 + b * kPi / 180;
      rays.push_back(Ray{o, std::cos(a), std::sin(a)});
    }
  }
  return rays;
}

void BM_CastRay2_Bruceton(benchmark::State& state) {
  const double cell_m = state.range(0) / 100.0;
  const World world = LoadBruceton(cell_m);
  const std::vector<Ray> rays = ScanRays(2000);
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const Ray& r = rays[i];
    const RayHit2 hit = CastRay2(world, r.origin, r.dx, r.dy, 80.0);
    sum += hit.t;
    benchmark::DoNotOptimize(sum);
    if (++i == rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["walls"] = static_cast<double>(world.walls().size());
  state.counters["mean_range_m"] = 0.0;
  double total = 0.0;
  for (const Ray& r : rays) total += CastRay2(world, r.origin, r.dx, r.dy, 80.0).t;
  state.counters["mean_range_m"] = total / rays.size();
}
BENCHMARK(BM_CastRay2_Bruceton)->Arg(0)->Arg(100)->Arg(200)->Arg(400);  // cell cm; 0 = default (3 m)

void BM_CastRay3_Bruceton(benchmark::State& state) {
  const World world = LoadBruceton(0.0);
  const std::vector<Ray> rays = ScanRays(500);
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const Ray& r = rays[i];
    // A beam of the vertical laser: tilted 20 degrees up from 0.6 m.
    const Eigen::Vector3d o(r.origin.x_m, r.origin.y_m, 0.6);
    const Eigen::Vector3d d(r.dx * std::cos(0.35), r.dy * std::cos(0.35), std::sin(0.35));
    sum += CastRay3(world, o, d, 80.0).t;
    benchmark::DoNotOptimize(sum);
    if (++i == rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CastRay3_Bruceton);

void BM_LoadBruceton(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(LoadBruceton(0.0).walls().size());
}
BENCHMARK(BM_LoadBruceton)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
