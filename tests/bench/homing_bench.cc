// Homing's cost (core/start_homing.h): one match of the front and rear scans to the start's,
// the correlative search over +-3 m and +-0.15 rad then ICP. The scans are of a 4.5 m drift
// with its end face 5 m behind the start (mathies' portal), cast by the 181-beam lasers of the
// simulator's vehicle: accepted 6 m from the start, refused (nothing fixes the pose along
// the drift) 25 m from it. The retract runs one per metre over its last 25 m.
//   ninja -C build homing_bench && taskset -c 1 build/tests/homing_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/start_homing.h"
#include "support/segment_scan.h"

namespace {

using adit::MountPose;
using adit::PointCloud2;
using adit::Pose2;

constexpr double kPi = 3.14159265358979323846;
using adit::testing::Segment;
const std::vector<Segment> kDrift = {{-5, 2.25, 400, 2.25}, {-5, -2.25, 400, -2.25}, {-5, -2.25, -5, 2.25}};
const MountPose kFront{1.0, 0.0, 0.5, 0.0, 0.0, 0.0};
const MountPose kRear{-1.0, 0.0, 0.5, 0.0, 0.0, kPi};

PointCloud2 ScanOf(const Pose2& T_world_base, const MountPose& mount) {
  return adit::ScanToPointCloud(adit::testing::ScanOfSegments(kDrift, T_world_base, mount), mount);
}

void BM_HomingMatch(benchmark::State& state) {
  const double from_start_m = static_cast<double>(state.range(0));
  const Pose2 start{0.0, 0.0, 0.0};
  const Pose2 truth{from_start_m, 0.2, 0.04};
  const Pose2 odometry{from_start_m + 1.5, 0.0, 0.0};
  const PointCloud2 front = ScanOf(truth, kFront);
  const PointCloud2 rear = ScanOf(truth, kRear);
  adit::Route route;
  for (double x = 0.0; x <= 40.0 + 1e-9; x += 0.5) route.breadcrumbs.push_back({x, 0.0});
  bool accepted = false;
  for (auto _ : state) {
    state.PauseTiming();
    adit::StartHoming homing{adit::HomingParams{}};
    homing.ObserveStart(ScanOf(start, kFront), false, start, 0.0);
    homing.ObserveStart(ScanOf(start, kRear), true, start, 0.0);
    homing.BeginRetract(route, Pose2{40.0, 0.0, 0.0}, 40.0);
    state.ResumeTiming();
    const std::vector<adit::Event> events = homing.Update(front, rear, odometry, 80.0 - odometry.x_m);
    benchmark::DoNotOptimize(events.data());
    accepted = homing.corrected();
  }
  state.counters["accepted"] = accepted ? 1.0 : 0.0;
}
BENCHMARK(BM_HomingMatch)->Arg(6)->Arg(25)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
