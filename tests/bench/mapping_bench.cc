// Map update per scan (issue 6 figure: <= 0.5 ms): VolumetricMap::AddScan on the
// simulator's upward-laser scans in a 4 x 2.2 m drift, driven at 0.5 m/s (a scan every
// 6.7 mm at 75 Hz), true poses. Each iteration is one scan: voxel update (every scan) plus,
// every 10 cm, a section and its mesh strip -- the mix a real run has. Args: beams, fov_deg.
// Run: build-map/tests/mapping_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "mapping/volumetric_map.h"
#include "sim/sensors.h"
#include "sim/world.h"
#include "sim/world_builder.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Drive {
  std::vector<LaserScan> scans;
  std::vector<Eigen::Isometry3d> poses;
  SensorInfo laser;
};

Drive MakeDrive(std::int64_t beams, double fov_deg) {
  sim::WorldBuilder builder("mapping_bench");
  sim::DriftSpec drift;
  drift.centreline = {{0, 0}, {60, 0}};
  builder.AddDrift(drift);
  builder.SetStart({2, 0, 0});
  Outcome<sim::World> world = sim::World::Build(builder.Finish());
  Drive d;
  d.laser.id = 2;
  d.laser.kind = SensorKind::kLaserUpward;
  d.laser.T_base_sensor = sim::DefaultMount(SensorKind::kLaserUpward);
  sim::LaserParams params;
  params.beams = beams;
  params.fov_rad = fov_deg * kPi / 180.0;
  sim::Rng rng(1);
  for (int i = 0; i < 7500; ++i) {  // 50 m at 0.5 m/s
    const Pose2 pose{2.0 + 0.5 * 0.013333 * i, 0.1, 0.0};
    const Eigen::Isometry3d T = sim::VehiclePose3(world.value(), pose, 1.6, 1.2);
    d.poses.push_back(T);
    d.scans.push_back(sim::SimulateScan(world.value(), T * sim::MountToIsometry(d.laser.T_base_sensor), params, 2, rng));
  }
  return d;
}

void BM_AddScan(benchmark::State& state) {
  const Drive d = MakeDrive(state.range(0), static_cast<double>(state.range(1)));
  Outcome<mapping::VolumetricMap> map = mapping::VolumetricMap::Create(mapping::MappingParams{});
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % d.scans.size();
    Status s = map.value().AddScan(static_cast<TimeUs>(i) * 13333, d.scans[k], 0.0, d.laser, d.poses[k]);
    benchmark::DoNotOptimize(s);
  }
  state.counters["sections"] = static_cast<double>(map.value().stats().sections);
}
BENCHMARK(BM_AddScan)->Args({181, 180})->Args({271, 270})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace adit

BENCHMARK_MAIN();
