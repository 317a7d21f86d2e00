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
#include "sim/sensors.h"
#include "sim/world_builder.h"

namespace {

using namespace adit::sim;
using adit::Outcome;
using adit::SensorKind;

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

// The closed-loop Mathies world (fixtures/scenarios/mathies.yaml: a 1.5 km drift with a
// bend, four cross-cuts and the broken beam) and the beams of the four lasers of a run
// (sensors.h default mounts and fields) from 400 vehicle poses along the drift, seeded.
// Arg 0: CastRay3 (culled, walls last); Arg 1: CastRay3Unculled, the original order. Both
// give the same bits (tests/sim/world_test.cc); the ratio is the culling's gain.
//   build-bench/tests/bench/sim_bench --benchmark_filter=Mathies
struct Ray3 {
  Eigen::Vector3d origin, direction;
};

World BuildMathies() {
  WorldBuilder b("mathies");
  b.AddDrift({"main", {{-5, 0}, {600, 0}, {1500, -70}}, {}, 4.5, 2.4});
  b.AddDrift({"xc1", {{100, 0}, {100, 20}}, {}, 4.0, 2.4});
  b.AddDrift({"xc2", {{200, 0}, {200, -20}}, {}, 4.0, 2.4});
  b.AddDrift({"xc3", {{400, 0}, {400, 20}}, {}, 4.0, 2.4});
  b.AddDrift({"xc4", {{500, 0}, {500, -20}}, {}, 4.0, 2.4});
  b.AddBeam(Eigen::Vector3d(307.5, -2.25, 0.3), Eigen::Vector3d(308.5, 2.25, 0.9), 0.12);
  b.SetStart({0, 0, 0});
  Outcome<World> world = World::Build(b.Finish());
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", world.error().message.c_str());
    std::abort();
  }
  return std::move(world).value();
}

std::vector<Ray3> MathiesRays(const World& world) {
  Rng rng(20261214);
  std::vector<Ray3> rays;
  const LaserParams laser;
  const TiltParams tilt;
  for (int k = 0; k < 400; ++k) {
    const double x = rng.Uniform(2.0, 310.0);  // the run drives to the beam at 308 m and back
    const double y = x < 600 ? rng.Uniform(-1.0, 1.0) : -70.0 * (x - 600) / 900 + rng.Uniform(-1.0, 1.0);
    const double yaw = (x < 600 ? 0.0 : std::atan2(-70.0, 900.0)) + (rng.Bernoulli(0.5) ? 0.0 : kPi) +
                       rng.Uniform(-0.1, 0.1);
    const Isometry3 T_world_base = VehiclePose3(world, adit::Pose2{x, y, yaw}, 2.0, 1.2);
    for (const SensorKind kind : {SensorKind::kLaserHorizontal, SensorKind::kLaserVertical,
                                  SensorKind::kLaserUpward, SensorKind::kLaserTilt}) {
      const Isometry3 T = T_world_base * MountToIsometry(DefaultMount(kind));
      const double t = kind == SensorKind::kLaserTilt ? rng.Uniform(tilt.tilt_min_rad, tilt.tilt_max_rad) : 0.0;
      const Eigen::Matrix3d R = T.linear() * Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY()).toRotationMatrix();
      for (int i = 0; i < laser.beams; ++i) {
        const double a = -0.5 * laser.fov_rad + i * laser.fov_rad / (laser.beams - 1);
        rays.push_back(Ray3{T.translation(), R * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)});
      }
    }
  }
  return rays;
}

void BM_CastRay3_Mathies(benchmark::State& state) {
  const World world = BuildMathies();
  const std::vector<Ray3> rays = MathiesRays(world);
  const bool unculled = state.range(0) == 1;
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const Ray3& r = rays[i];
    sum += (unculled ? CastRay3Unculled(world, r.origin, r.direction, 80.0)
                     : CastRay3(world, r.origin, r.direction, 80.0)).t;
    benchmark::DoNotOptimize(sum);
    if (++i == rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CastRay3_Mathies)->Arg(0)->Arg(1);

void BM_LoadBruceton(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(LoadBruceton(0.0).walls().size());
}
BENCHMARK(BM_LoadBruceton)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
