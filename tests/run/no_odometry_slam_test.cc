// Slam2d laser only on the simulator's no_odometry log (seed 1: 41 m into a featureless drift
// on a 3-minute budget and back out, 23 k scans at 75 Hz), judged on the simulator's truth.
// Without odometry the matching guess is the last step repeated; in the drift the matcher can
// hold the weak axis near it, so one badly registered step (0.1-0.2 m a scan, 10-15 m/s)
// was repeated on and on: 94 local maps (470 m of path) for a truth path of 79 m, ATE 74.8 m
// aligned. Slam2dParams::guess_speed_mps_max bounds the guess at 2 m/s: 9.2 m, still a miss
// against the 0.2 m (the front end's sampling bias: docs/notes-sim-slam.md). Since
// session 11 the guess is the median of the last three steps (guess_median_scans), which
// alone stops the runaway; the runaway case keeps the old guess (guess_median_scans 1).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>
#include <variant>
#include <vector>

#include "io/file.h"
#include "io/frame_log_reader.h"
#include "io/map_writers.h"
#include "run/runner.h"
#include "run/scenario_yaml.h"
#include "slam/slam2d.h"
#include "slam/trajectory_error.h"

namespace adit::run {
namespace {

struct LaserOnlyFigures {
  double ate_aligned_m = 0.0;
  std::int64_t local_maps = 0;
};

LaserOnlyFigures MapLaserOnly(const FrameLogContents& log, const std::vector<StampedPose>& truth,
                              double guess_speed_mps_max, std::int64_t guess_median_scans) {
  slam::Slam2dParams params;
  params.use_odometry = false;
  params.guess_speed_mps_max = guess_speed_mps_max;
  params.guess_median_scans = guess_median_scans;
  slam::Slam2d slam(params);
  const SensorInfo* laser = nullptr;  // the first laser's: the horizontal one
  for (const Frame& frame : log.frames) {
    const auto* scan = std::get_if<LaserScan>(&frame.data);
    if (scan == nullptr) continue;
    if (laser == nullptr) {
      laser = log.sensors.Find(scan->sensor_id);
      REQUIRE(laser != nullptr);
    }
    if (scan->sensor_id != laser->id) continue;
    slam.AddScan(frame.time_us, *scan, laser->T_base_sensor);
  }
  slam.Finish();
  const slam::TrajectoryErrorResult error =
      slam::EvaluateTrajectory(slam.Trajectory(), truth, slam::TrajectoryErrorParams{});
  return {error.aligned.translation_rmse_m, slam.stats().local_maps};
}

}  // namespace

TEST_CASE("laser-only SLAM on no_odometry's log does not run away along the drift") {
  Outcome<Scenario> s = LoadScenario(std::string(ADIT_SOURCE_DIR) + "/fixtures/scenarios/no_odometry.yaml");
  REQUIRE(s.ok());
  Outcome<sim::World> world = BuildScenarioWorld(s.value());
  REQUIRE(world.ok());
  const std::string dir = "/tmp/adit_no_odometry_slam_test";
  std::system(("rm -rf " + dir).c_str());
  RunOptions options;
  options.out_dir = dir;
  options.seed = 1;
  REQUIRE(RunScenario(s.value(), world.value(), options).ok());
  Outcome<FrameLogContents> log = ReadFrameLogFile(dir + "/" + kFramesFile);
  REQUIRE(log.ok());
  Outcome<std::string> truth_text = ReadFile(dir + "/" + kTruthFile);
  REQUIRE(truth_text.ok());
  Outcome<std::vector<StampedPose>> truth = ParseTum(truth_text.value(), kTruthFile);
  REQUIRE(truth.ok());

  // The guess before session 11 (the last step alone), unbounded: the runaway.
  const LaserOnlyFigures unbounded = MapLaserOnly(log.value(), truth.value(), 0.0, 1);
  const LaserOnlyFigures bounded = MapLaserOnly(log.value(), truth.value(), 2.0, 3);
  // Session 11: the guess is the median of the last 3 steps; unbounded too.
  const LaserOnlyFigures median = MapLaserOnly(log.value(), truth.value(), 0.0, 3);
  INFO("ATE aligned: unbounded " << unbounded.ate_aligned_m << " m (" << unbounded.local_maps
                                 << " local maps), bounded " << bounded.ate_aligned_m << " m ("
                                 << bounded.local_maps << " local maps), median guess unbounded "
                                 << median.ate_aligned_m << " m (" << median.local_maps
                                 << " local maps); truth path 79 m");
  // The case is what it claims: unbounded, the estimate runs away (measured 74.8 m, 94 maps
  // of 5 m; with session 10's 2.5 m maps 88.0 m, 285 maps; since session 11's re-search
  // and failed scans kept out of the reference, 47.7 m, 100 maps of 5 m).
  CHECK(unbounded.ate_aligned_m > 40.0);
  // Local maps stand for path length: 5 m each before session 10, 2.5 m since.
  const double map_m = slam::Slam2dParams{}.local_map_distance_m;
  CHECK(static_cast<double>(unbounded.local_maps) * map_m > 300.0);
  // Bounded: measured 9.2 m and 23 local maps of 5 m (115 m of path for 79); with 2.5 m maps
  // 8.24 m and 45 maps (112 m). A miss against the
  // issue's 0.2 m, held here as a bound against the runaway coming back.
  CHECK(bounded.ate_aligned_m < 15.0);
  CHECK(static_cast<double>(bounded.local_maps) * map_m < 150.0);
  // The median of three alone stops the runaway, without the bound: one badly registered
  // step is outvoted by the two before it (session 11, measured 6.06 m, 22 maps of 5 m; the
  // bounded default 9.54 m, 19 maps).
  CHECK(median.ate_aligned_m < 15.0);
  CHECK(static_cast<double>(median.local_maps) * map_m < 150.0);
}

}  // namespace adit::run
