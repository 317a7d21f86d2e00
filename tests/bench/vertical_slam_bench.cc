// Vertical SLAM per-scan update time (slam/vertical_slam.h): AddVerticalScan on simulated
// SICK-like scans (181 beams, 1 cm noise) along the 5 % ramp of tests/slam/vertical_slam_sim.h,
// 6.7 mm apart (0.5 m/s at 75 Hz), with the horizontal estimate given; the scans are cast
// before timing. Also the floor-hit filter of one horizontal scan.
//   ninja -C build-vs vertical_slam_bench && build-vs/tests/vertical_slam_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "sim/sensors.h"
#include "slam/point_cloud2.h"
#include "slam/vertical_slam.h"
#include "vertical_slam_sim.h"

namespace {

using namespace adit;
using namespace adit::slam;

struct Recorded {
  std::vector<vs_testing::Reading> readings;
  std::vector<Pose2> plans;
  std::vector<PointCloud2> horizontal;
};

const Recorded& Record() {
  static const Recorded recorded = [] {
    Recorded r;
    vs_testing::RampSpec spec;
    spec.grade_m = 40.0;
    const sim::World world = vs_testing::RampWorld(spec);
    sim::Rng rng(1);
    const MountPose h = sim::DefaultMount(SensorKind::kLaserHorizontal);
    for (int k = 0; k < 3000; ++k) {  // 20 m: level floor, the foot of the grade, the grade
      const Pose2 plan{-10.0 + 0.0067 * k, 0.0, 0.0};
      r.plans.push_back(plan);
      r.readings.push_back(vs_testing::Sense(world, plan, sim::LaserParams{}, rng));
      r.horizontal.push_back(ScanToPointCloud(r.readings.back().horizontal, h));
    }
    return r;
  }();
  return recorded;
}

void BM_AddVerticalScan(benchmark::State& state) {
  const Recorded& r = Record();
  const MountPose v = sim::DefaultMount(SensorKind::kLaserVertical);
  VerticalSlamParams params;
  params.filters.wall_filter = state.range(0) != 0;
  std::size_t i = 0;
  VerticalSlam slam(params);
  for (auto _ : state) {
    if (i == r.readings.size()) {
      state.PauseTiming();
      slam = VerticalSlam(params);
      i = 0;
      state.ResumeTiming();
    }
    slam.AddHorizontal(static_cast<TimeUs>(i) * 13333, r.plans[i], r.horizontal[i]);
    benchmark::DoNotOptimize(slam.AddVerticalScan(static_cast<TimeUs>(i) * 13333, r.readings[i].vertical, v));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AddVerticalScan)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_FilterHorizontal(benchmark::State& state) {
  const Recorded& r = Record();
  const MountPose h = sim::DefaultMount(SensorKind::kLaserHorizontal);
  const MountPose v = sim::DefaultMount(SensorKind::kLaserVertical);
  VerticalSlam slam{VerticalSlamParams{}};
  slam.AddHorizontal(0, r.plans[1450], r.horizontal[1450]);
  slam.AddVerticalScan(0, r.readings[1450].vertical, v);  // at the foot of the grade
  for (auto _ : state) benchmark::DoNotOptimize(slam.FilterHorizontal(r.readings[1450].horizontal, h));
}
BENCHMARK(BM_FilterHorizontal)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
