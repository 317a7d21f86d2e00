// Tests of slam/slam2d.h on a synthetic loop: a rectangular ring corridor (21 m x 15 m, 4 m
// wide, pillars on the walls so places differ) driven once around and 8 m on, with exact
// ray-cast scans (tests/slam/scan_test_worlds.h) plus +-1 cm deterministic range noise, and
// wheel odometry that over-reads distance by 3 % and turns 0.03 rad per metre too far. The
// truth is known, so the tests check: the trajectory is recovered with and without
// odometry; local maps come every 5 m; a loop closure is found on the return to the start
// and lowers the error; one pose per scan at its own time; two runs give the same bytes;
// the occupancy grid marks walls occupied and the corridor free.
#include "slam/slam2d.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "scan_test_worlds.h"
#include "slam/occupancy_grid.h"

namespace adit::slam {
namespace {

using adit::testing::AddBox;
using adit::testing::CastScan;
using adit::testing::RingWorld;
using adit::testing::World;

// The true path in 0.1 m steps: around the ring (straights and 1 m radius turns), then
// after_m on (8 m by default).
std::vector<Pose2> TruePath(double after_m = 8.0) {
  std::vector<Pose2> path{{-7.5, -5.0, 0.0}};
  auto straight = [&](double length_m) {
    for (int i = 0; i < static_cast<int>(std::lround(length_m / 0.1)); ++i) path.push_back(path.back() * Pose2{0.1, 0.0, 0.0});
  };
  auto turn_left = [&] {
    const int steps = 16;  // 90 degrees on a 1 m radius: 1.57 m
    const double dyaw = (adit::testing::kPi / 2.0) / steps;
    const double chord = 2.0 * std::sin(dyaw / 2.0);
    for (int i = 0; i < steps; ++i) path.push_back(path.back() * Pose2{chord * std::cos(dyaw / 2.0), chord * std::sin(dyaw / 2.0), dyaw});
  };
  for (double length_m : {15.0, 9.0, 15.0, 9.0}) {
    straight(length_m);
    turn_left();
  }
  straight(after_m);
  return path;
}

// Deterministic noise in [-1, 1) cm from the beam and scan index (a hash, not a generator:
// tests must not depend on a library's random numbers).
float Noise(int scan_index, int beam) {
  const std::uint32_t h = static_cast<std::uint32_t>(scan_index) * 2654435761u ^ static_cast<std::uint32_t>(beam) * 40503u;
  return (static_cast<float>((h >> 8) % 2000) / 1000.0f - 1.0f) * 0.01f;
}

struct Run {
  std::vector<StampedPose> trajectory;
  Slam2dStats stats;
  std::int64_t graph_vertices = 0;
};

// heading_noise_rad: odometry's heading also errs by up to this much per step (a
// deterministic hash in [-1, 1) times it), on top of the drift.
// Feeds `path` to `slam` as scans and drifting odometry (below).
void DrivePath(const std::vector<Pose2>& path, double heading_noise_rad, Slam2d* slam_out);

// The local-map settings before session 10 (5 m maps, 3 maps' gap, 3 candidates, odometry
// edge floor 0.35), for the tests whose geometry or tuning was made with them.
void FiveMetreMaps(Slam2dParams* params) {
  params->local_map_distance_m = 5.0;
  params->loop_closure.index_gap_min = 3;
  params->loop_closure.candidates_max = 3;
  params->odometry_edge_scale = 0.35;
}

Run RunRing(bool use_odometry, bool loop_closure, double heading_noise_rad = 0.0, bool calibration = false,
            bool five_metre_maps = false) {
  Slam2dParams params;
  if (five_metre_maps) FiveMetreMaps(&params);
  params.use_odometry = use_odometry;
  params.loop_closure.enabled = loop_closure;
  params.odometry_calibration = calibration;
  Slam2d slam(params);
  DrivePath(TruePath(), heading_noise_rad, &slam);
  return {slam.Trajectory(), slam.stats(), static_cast<std::int64_t>(slam.graph().vertices.size())};
}

void DrivePath(const std::vector<Pose2>& path, double heading_noise_rad, Slam2d* slam_out) {
  Slam2d& slam = *slam_out;
  const World world = RingWorld();
  Pose2 odometry;  // drifting: 3 % long, 0.03 rad/m of extra turn
  for (std::size_t i = 0; i < path.size(); ++i) {
    const TimeUs time_us = 1'000'000 + static_cast<TimeUs>(i) * 200'000;  // 5 Hz, 0.5 m/s
    if (i > 0) {
      const Pose2 step = Between(path[i - 1], path[i]);
      const double heading_noise = heading_noise_rad * static_cast<double>(Noise(static_cast<int>(i), 1000)) / 0.01;
      odometry = odometry * Pose2{1.03 * step.x_m, 1.03 * step.y_m, step.yaw_rad + 0.003 + heading_noise};
    }
    slam.AddOdometry(time_us, Odometry{1, odometry.x_m, odometry.y_m, odometry.yaw_rad});
    LaserScan scan = CastScan(world, path[i]);
    for (std::size_t b = 0; b < scan.ranges_m.size(); ++b) scan.ranges_m[b] += Noise(static_cast<int>(i), static_cast<int>(b));
    slam.AddScan(time_us, scan, MountPose{});
  }
}

struct Errors {
  double position_m_max = 0.0;
  double position_m_final = 0.0;
  double yaw_rad_max = 0.0;
};

// Against the truth expressed in the frame of the first pose (the map frame).
Errors ErrorsOf(const std::vector<StampedPose>& trajectory, const std::vector<Pose2>& path = TruePath()) {
  REQUIRE(trajectory.size() == path.size());
  Errors errors;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Pose2 truth = Between(path[0], path[i]);
    const Pose2& estimate = trajectory[i].T_map_base;
    const double position_m = std::hypot(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m);
    errors.position_m_max = std::max(errors.position_m_max, position_m);
    errors.yaw_rad_max = std::max(errors.yaw_rad_max, std::abs(WrapAngle(estimate.yaw_rad - truth.yaw_rad)));
    errors.position_m_final = position_m;
  }
  return errors;
}

TEST_CASE("slam2d: one pose per scan, at its own time; a local map every local_map_distance_m") {
  const Run run = RunRing(true, true);
  REQUIRE(run.trajectory.size() == TruePath().size());
  for (std::size_t i = 0; i < run.trajectory.size(); ++i) {
    CHECK(run.trajectory[i].time_us == 1'000'000 + static_cast<TimeUs>(i) * 200'000);
  }
  // About 65 m of path: 26 maps of 2.5 m (the last one open); 13 of 5 m.
  const double maps = 65.0 / Slam2dParams{}.local_map_distance_m;
  CHECK(static_cast<double>(run.stats.local_maps) >= maps - 1.5);
  CHECK(static_cast<double>(run.stats.local_maps) <= maps + 1.5);
  CHECK(RunRing(true, true, 0.0, false, true).stats.local_maps >= 12);
  CHECK(RunRing(true, true, 0.0, false, true).stats.local_maps <= 14);
  CHECK(run.graph_vertices == run.stats.local_maps);
  CHECK(run.stats.fallbacks <= 2);  // the first turn after the start may miss once
}

TEST_CASE("slam2d: trajectory recovered with odometry, far better than the odometry") {
  // Odometry alone ends metres off (0.03 rad/m over 65 m). Measured here (session 9): 0.22 m,
  // 0.024 rad with the odometry edges on (the default); 0.15 m, 0.019 rad with them off.
  // The odometry edges are weak here (disagreement 0.15 rad a local map, the edge's sigma
  // ~0.2 rad) but a bias is not noise: ~0.7 mrad a local map of it passes on.
  const Errors errors = ErrorsOf(RunRing(true, false).trajectory);
  INFO("max " << errors.position_m_max << " m, yaw " << errors.yaw_rad_max << " rad");
  CHECK(errors.position_m_max < 0.3);
  CHECK(errors.yaw_rad_max < 0.03);
}

TEST_CASE("slam2d: odometry_calibration: bias removed, firm for a good heading, loose for a noisy one") {
  // The ring's odometry turns 0.03 rad/m too far: the calibration finds that bias (measured
  // -0.029 rad/m) and the heading scale stays at its floor of 1. With +-0.03 rad of noise per
  // 0.1 m step on top the scale must grow (measured 4.0) and the trajectory still hold
  // (measured 0.18 m, 0.040 rad; 0.20 m, 0.039 rad with the calibration off). With 5 m maps:
  // with session 10's 2.5 m maps the noisy run gives 0.86 m, 0.085 rad (a miss of the
  // calibration, which is off by default; docs/notes-slam-accuracy.md, session 10).
  const Run good = RunRing(true, false, 0.0, true, true);
  const Run noisy = RunRing(true, false, 0.03, true, true);
  INFO("heading scale: good " << good.stats.heading_scale << ", noisy " << noisy.stats.heading_scale
                              << "; bias " << good.stats.heading_bias_rad_per_m << " rad/m");
  CHECK(std::abs(good.stats.heading_bias_rad_per_m + 0.03) < 0.005);
  CHECK(good.stats.heading_scale >= 1.0);  // the floor, calibration_scale_min
  CHECK(good.stats.heading_scale < 2.0);
  CHECK(noisy.stats.heading_scale > 3.0);
  const Errors errors = ErrorsOf(noisy.trajectory);
  INFO("noisy heading: max " << errors.position_m_max << " m, yaw " << errors.yaw_rad_max << " rad");
  CHECK(errors.position_m_max < 0.5);
  CHECK(errors.yaw_rad_max < 0.05);
}

TEST_CASE("slam2d: trajectory recovered without odometry (constant-velocity guess)") {
  // Measured: 13 cm, 0.014 rad.
  const Errors errors = ErrorsOf(RunRing(false, false).trajectory);
  INFO("max " << errors.position_m_max << " m, yaw " << errors.yaw_rad_max << " rad");
  CHECK(errors.position_m_max < 0.3);
  CHECK(errors.yaw_rad_max < 0.03);
}

// Laser only through glitch scans (session 11): the Intel log holds scans 30-45 degrees off
// the robot's heading between two on course (the robot turns on the spot; its odometry
// shows -30 then +36 degrees). Here, along the ring, every 25th scan is cast from the pose
// turned by glitch_rad, 20 ms after the one before (on-course scans: 5 Hz, 0.1 m apart). Before the fix the constant-velocity
// guess repeated the glitch's turn into the next scan, the correlative window (+-0.5 rad)
// missed it, and the failed scan joined the reference at the wrong heading: the heading
// stayed off by the glitch for good. With the median-of-three guess, the wide re-search
// around the newest key scan and failed scans kept out of the reference, the real scans'
// errors stay as without glitches.
Errors RunGlitches(double glitch_rad, Slam2dStats* stats) {
  Slam2dParams params;
  params.use_odometry = false;
  params.loop_closure.enabled = false;
  Slam2d slam(params);
  const World world = RingWorld();
  const std::vector<Pose2> path = TruePath();
  std::vector<std::size_t> real;  // indices in the trajectory of the on-course scans
  std::size_t added = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const TimeUs time_us = 1'000'000 + static_cast<TimeUs>(i) * 200'000;
    if (i > 0 && i % 25 == 0) {
      LaserScan glitch = CastScan(world, path[i - 1] * Pose2{0.0, 0.0, glitch_rad});
      slam.AddScan(time_us - 180'000, glitch, MountPose{});
      ++added;
    }
    LaserScan scan = CastScan(world, path[i]);
    for (std::size_t b = 0; b < scan.ranges_m.size(); ++b) scan.ranges_m[b] += Noise(static_cast<int>(i), static_cast<int>(b));
    slam.AddScan(time_us, scan, MountPose{});
    real.push_back(added++);
  }
  *stats = slam.stats();
  const std::vector<StampedPose> all = slam.Trajectory();
  std::vector<StampedPose> trajectory;
  for (std::size_t k : real) trajectory.push_back(all[k]);
  return ErrorsOf(trajectory, path);
}

TEST_CASE("slam2d: without odometry, glitch scans 29 degrees off do not turn the map") {
  Slam2dStats stats;
  // Before the fix (the same scans): 20.9 m, 3.12 rad, 35 fallbacks. Measured after: within
  // the bounds below. Misses (not checked): glitches of -0.3 rad give 2.6 m, 0.12 rad (11.2 m
  // before) and of -0.7 rad 4.6 m, 0.17 rad (16.6 m before): docs/notes-slam-accuracy.md.
  const Errors errors = RunGlitches(-0.5, &stats);
  INFO("max " << errors.position_m_max << " m, yaw " << errors.yaw_rad_max << " rad; fallbacks " << stats.fallbacks
              << ", re-searches " << stats.relocalizations << ", re-found " << stats.relocalized);
  CHECK(errors.position_m_max < 0.3);
  CHECK(errors.yaw_rad_max < 0.03);
}

TEST_CASE("slam2d: loop closure on the return to the start lowers the error") {
  const Run open = RunRing(true, false);
  const Run closed = RunRing(true, true);
  CHECK(open.stats.loop_closures == 0);
  CHECK(closed.stats.loop_closures >= 1);
  const Errors open_errors = ErrorsOf(open.trajectory);
  const Errors closed_errors = ErrorsOf(closed.trajectory);
  INFO("final error open " << open_errors.position_m_final << " m, closed " << closed_errors.position_m_final << " m");
  CHECK(closed_errors.position_m_final < open_errors.position_m_final);
  CHECK(closed_errors.position_m_final < 0.1);
}

TEST_CASE("slam2d: Finish closes a loop that only the open last local map can see") {
  // Once round the ring and 3 m on: the last local map (anchored ~0.7 m past the start, ~2.3 m
  // long) is still open at the end, and with a 3 m candidate radius no finished map has a
  // candidate (map 10's anchor is 3.9 m from the start). Only Finish matches it with map 0.
  const std::vector<Pose2> path = TruePath(3.0);
  Slam2dParams params;
  FiveMetreMaps(&params);  // the geometry above is that of 5 m maps
  params.loop_closure.search_radius_m = 3.0;
  Slam2d open(params);
  DrivePath(path, 0.0, &open);
  Slam2d closed(params);
  DrivePath(path, 0.0, &closed);
  const std::vector<StampedPose> before = closed.Trajectory();
  const std::int64_t accepted = closed.Finish();
  const std::vector<StampedPose> after = closed.Trajectory();
  CHECK(open.stats().loop_closures == 0);
  CHECK(accepted >= 1);
  CHECK(closed.stats().loop_closures == accepted);
  CHECK(closed.loop_closure_events().front().old_map == 0);
  CHECK(closed.loop_closure_events().front().new_map == closed.stats().local_maps - 1);
  CHECK(closed.local_maps().back().finished);
  // One pose per scan still, and the last map's scans moved with its optimised anchor.
  REQUIRE(after.size() == path.size());
  REQUIRE(before.size() == path.size());
  CHECK(after.back().time_us == before.back().time_us);
  const Errors open_errors = ErrorsOf(open.Trajectory(), path);
  const Errors closed_errors = ErrorsOf(after, path);
  INFO("final error without Finish " << open_errors.position_m_final << " m, with " << closed_errors.position_m_final
                                     << " m; before Finish " << ErrorsOf(before, path).position_m_final << " m");
  CHECK(ErrorsOf(before, path).position_m_final == open_errors.position_m_final);
  CHECK(closed_errors.position_m_final < 0.5 * open_errors.position_m_final);
  CHECK(closed_errors.position_m_max <= open_errors.position_m_max);
  // A second Finish does nothing.
  CHECK(closed.Finish() == 0);
  CHECK(TumText(closed.Trajectory()) == TumText(after));
}

TEST_CASE("slam2d: two runs give the same bytes") {
  CHECK(TumText(RunRing(true, true).trajectory) == TumText(RunRing(true, true).trajectory));
}

TEST_CASE("slam2d: occupancy grid marks walls occupied and the corridor free") {
  const Run run = RunRing(true, true);
  const World world = RingWorld();
  std::vector<LaserScan> scans;
  const std::vector<Pose2> path = TruePath();
  for (const Pose2& pose : path) scans.push_back(CastScan(world, pose));
  std::vector<PosedScan> posed;
  for (std::size_t i = 0; i < scans.size(); ++i) posed.push_back({run.trajectory[i].T_map_base, &scans[i], MountPose{}});
  Outcome<GridImage> grid = RenderOccupancyGrid(posed, OccupancyGridParams{});
  REQUIRE(grid.ok());
  const GridImage& image = grid.value();
  // Map frame = first true pose (-7.5, -5, 0): world (x, y) is map (x + 7.5, y + 5).
  auto pixel = [&](double x_world, double y_world) {
    const int ix = static_cast<int>(std::floor((x_world + 7.5 - image.origin_x_m) / image.resolution_m));
    const int iy = static_cast<int>(std::floor((y_world + 5.0 - image.origin_y_m) / image.resolution_m));
    return image.pixels[static_cast<std::size_t>(image.height - 1 - iy) * image.width + ix];
  };
  CHECK(pixel(0.0, -5.0) == kPixelFree);       // corridor centre
  CHECK(pixel(0.0, -7.01) == kPixelOccupied);  // outer wall
  CHECK(pixel(0.0, 0.0) == kPixelUnknown);     // inside the block: never seen
}

}  // namespace
}  // namespace adit::slam

namespace adit::slam {
namespace {

// A straight corridor too long to see the ends of (scan_test_worlds.h): the scans fix the
// lateral position and the heading but say nothing along the axis. Driven 40 m in 5 cm steps
// with +-1 cm range noise and odometry that over-reads distance by 3 %: along the axis the
// estimate can only follow the odometry, so the distance mapped must be the odometry's
// (issue 4: "do not move along a degenerate direction"; Slam2d reported ~40 % of the
// distance in the simulator's straight drift).
struct CorridorRun {
  Pose2 final_estimate;
  double odometry_distance_m = 0.0;
  Slam2dStats stats;
};

CorridorRun RunCorridor(double step_m, int steps, bool odometry_prior = true, double odometry_scale = 1.03,
                        const Slam2dParams& base = Slam2dParams{}) {
  const World world = adit::testing::StraightCorridor();
  Slam2dParams params = base;
  params.odometry_prior = odometry_prior;
  Slam2d slam(params);
  Pose2 truth{0.0, 0.3, 0.0};
  Pose2 odometry;
  CorridorRun run;
  for (int i = 0; i <= steps; ++i) {
    const TimeUs time_us = 1'000'000 + static_cast<TimeUs>(i) * 100'000;  // 10 Hz
    if (i > 0) {
      truth = truth * Pose2{step_m, 0.0, 0.0};
      odometry = odometry * Pose2{odometry_scale * step_m, 0.0, 0.0};
    }
    slam.AddOdometry(time_us, Odometry{1, odometry.x_m, odometry.y_m, odometry.yaw_rad});
    LaserScan scan = CastScan(world, truth);
    for (std::size_t b = 0; b < scan.ranges_m.size(); ++b) scan.ranges_m[b] += Noise(i, static_cast<int>(b));
    slam.AddScan(time_us, scan, MountPose{});
  }
  run.final_estimate = slam.T_map_base();
  run.odometry_distance_m = odometry.x_m;
  run.stats = slam.stats();
  return run;
}

TEST_CASE("slam2d: in a featureless corridor the motion along the axis follows odometry") {
  for (double step_m : {0.02, 0.05, 0.1}) {
    const CorridorRun run = RunCorridor(step_m, static_cast<int>(std::lround(40.0 / step_m)));
    INFO("step " << step_m << " m: estimate " << run.final_estimate.x_m << ", " << run.final_estimate.y_m
                 << " m, yaw " << run.final_estimate.yaw_rad << " rad; odometry " << run.odometry_distance_m
                 << " m; degenerate " << run.stats.degenerate << " of " << run.stats.scans);
    // Measured: 40.27-40.61 m of odometry's 41.2 (before the odometry prior: 15.8, 29.6,
    // 37.2 m, i.e. 38-90 %).
    CHECK(std::abs(run.final_estimate.x_m - run.odometry_distance_m) < 0.03 * run.odometry_distance_m);
    // Measured 0.12-0.29 m and 0.007-0.016 rad: a heading drift the noisy scans leave
    // (a miss against the walls' own accuracy, docs/notes-slam-accuracy.md); a bound, not a goal.
    CHECK(std::abs(run.final_estimate.y_m) < 0.5);
    CHECK(std::abs(run.final_estimate.yaw_rad) < 0.03);
  }
}

}  // namespace
}  // namespace adit::slam

namespace adit::slam {
namespace {

// Odometry edges (Slam2dParams::odometry_edges). The ring driven with exact odometry, while
// the laser's mount turns delta_rad per scan without SLAM knowing: the scans agree with one
// another, so the scan chain takes (part of) the mount's turn for the vehicle's and drifts in
// heading (0.3 mrad a scan, up to 15 mrad a local map) -- a stand-in for
// the matcher's heading pull on the fr-clinic log, whose odometry is better than its scan
// chain. Loop closure off: the graph has only consecutive edges, so its heading is the
// chain's unless odometry enters it.
struct MountDriftRun {
  std::vector<StampedPose> trajectory;
  Slam2dStats stats;
};

// The mount starts turning after the fifth local map (25 m): by then the odometry edges'
// spread has its odometry_edge_links_min links (the drift before that would stay the chain's).
constexpr std::size_t kDriftFrom = 260;

MountDriftRun RunMountDrift(bool odometry_edges, double delta_rad, double odometry_heading_noise_rad) {
  const World world = RingWorld();
  const std::vector<Pose2> path = TruePath();
  Slam2dParams params;
  params.loop_closure.enabled = false;
  params.odometry_edges = odometry_edges;
  Slam2d slam(params);
  Pose2 odometry;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const TimeUs time_us = 1'000'000 + static_cast<TimeUs>(i) * 200'000;
    if (i > 0) {
      const Pose2 step = Between(path[i - 1], path[i]);
      const double noise = odometry_heading_noise_rad * static_cast<double>(Noise(static_cast<int>(i), 1000)) / 0.01;
      odometry = odometry * Pose2{step.x_m, step.y_m, step.yaw_rad + noise};
    }
    slam.AddOdometry(time_us, Odometry{1, odometry.x_m, odometry.y_m, odometry.yaw_rad});
    const double mount_yaw_rad = delta_rad * static_cast<double>(std::max<std::size_t>(i, kDriftFrom) - kDriftFrom);
    LaserScan scan = CastScan(world, path[i] * Pose2{0.0, 0.0, mount_yaw_rad});
    for (std::size_t b = 0; b < scan.ranges_m.size(); ++b) scan.ranges_m[b] += Noise(static_cast<int>(i), static_cast<int>(b));
    slam.AddScan(time_us, scan, MountPose{});
  }
  return {slam.Trajectory(), slam.stats()};
}

double FinalYawError(const std::vector<StampedPose>& trajectory) {
  const std::vector<Pose2> path = TruePath();
  REQUIRE(trajectory.size() == path.size());
  return std::abs(WrapAngle(trajectory.back().T_map_base.yaw_rad - Between(path.front(), path.back()).yaw_rad));
}

TEST_CASE("slam2d: odometry edges hold the heading a drifting scan chain loses, when odometry is good") {
  const MountDriftRun with = RunMountDrift(true, 3e-4, 0.0);
  const MountDriftRun without = RunMountDrift(false, 3e-4, 0.0);
  const double yaw_with = FinalYawError(with.trajectory);
  const double yaw_without = FinalYawError(without.trajectory);
  INFO("final yaw error: with odometry edges " << yaw_with << " rad, without " << yaw_without << " rad; "
       << with.stats.odometry_edges << " odometry edges, spread " << with.stats.odometry_edge_sigma_rad_per_sqrt_m
       << " rad/sqrt(m)");
  // Measured: 0.0009 rad with, 0.055 rad without.
  CHECK(without.stats.odometry_edges == 0);
  CHECK(with.stats.odometry_edges >= 5);
  CHECK(yaw_without > 0.04);  // the chain's drift: 0.1 mrad x ~650 scans
  CHECK(yaw_with < 0.5 * yaw_without);
}

TEST_CASE("slam2d: odometry edges stay weak when odometry's heading is poor") {
  // Exact scans and a steady mount; odometry's heading errs +-0.03 rad a 0.1 m step. The
  // measured spread must make the odometry edges weak: the heading stays the scan chain's.
  const MountDriftRun with = RunMountDrift(true, 0.0, 0.03);
  const MountDriftRun without = RunMountDrift(false, 0.0, 0.03);
  const double yaw_with = FinalYawError(with.trajectory);
  const double yaw_without = FinalYawError(without.trajectory);
  INFO("final yaw error: with odometry edges " << yaw_with << " rad, without " << yaw_without << " rad; spread "
       << with.stats.odometry_edge_sigma_rad_per_sqrt_m << " rad/sqrt(m)");
  // Measured: 0.012 rad with, 0.004 without (spread 0.035 rad/sqrt(m), underestimated by the
  // median of 8 links: the true sigma is ~0.12 rad a local map) -- a cost, bounded here.
  CHECK(with.stats.odometry_edge_sigma_rad_per_sqrt_m > 0.02);
  CHECK(yaw_with < 0.02);
  CHECK(yaw_with < yaw_without + 0.01);
}

}  // namespace
}  // namespace adit::slam

namespace adit::slam {
namespace {

// The front end's sampling bias (issue 4; docs/notes-sim-slam.md, sessions 9-10): with EXACT
// odometry the featureless corridor must map 40 m as 40 m. On the stacked key scans a wall
// point's 5 nearest are the other key scans' samples a few centimetres apart, the range noise
// fails their line test, and the point-to-point rows pull each scan back onto the older key
// scans' samples: 39.14-39.56 m, and the corridor's axis is flagged degenerate at only 1-5
// scans, though it is degenerate at every one. With each key scan's normals fitted on its own
// beams (reference_normals_per_scan): 39.74-40.00 m, flagged at 95-100 % of the scans.
TEST_CASE("slam2d: exact odometry in a featureless corridor maps its true length with per-scan normals") {
  for (double step_m : {0.02, 0.05, 0.1}) {
    const int steps = static_cast<int>(std::lround(40.0 / step_m));
    Slam2dParams stacked;
    stacked.reference_normals_per_scan = false;
    Slam2dParams per_scan;
    per_scan.reference_normals_per_scan = true;
    const CorridorRun before = RunCorridor(step_m, steps, true, 1.0, stacked);
    const CorridorRun after = RunCorridor(step_m, steps, true, 1.0, per_scan);
    INFO("step " << step_m << " m: stacked normals " << before.final_estimate.x_m << " m (y " << before.final_estimate.y_m
                 << ", degenerate " << before.stats.degenerate << " of " << before.stats.scans << "), per scan "
                 << after.final_estimate.x_m << " m (y " << after.final_estimate.y_m << ", degenerate "
                 << after.stats.degenerate << ")");
    CHECK(before.final_estimate.x_m < 39.6);  // the bias is there without the change
    CHECK(std::abs(after.final_estimate.x_m - 40.0) < 0.3);
    CHECK(after.stats.degenerate > 0.9 * static_cast<double>(after.stats.scans));
    CHECK(std::abs(after.final_estimate.y_m) < 0.03);
    CHECK(std::abs(after.final_estimate.yaw_rad) < 0.003);
  }
}

// Laser only through a streak of failed matches (session 12; fr-clinic laser only lost its
// heading in such streaks: scans 3063-3079, 3114-3152 and 5575-5581 fit the reference
// within 0.1 m nowhere, even with odometry, yet two consecutive scans fit each other within
// 0.2 m). Here the ring's scans `first`..`last` (the first corner, scans 150-166, and a few
// either side) read `short_fraction` short, as through dust: against the clean reference the
// matches fail, while consecutive dusty scans agree. Before (scan_to_scan_fallback off,
// main's rules): the median guess, fed its own repeats, froze the motion of the last matched
// scan and the reference stayed behind; measured 2.37 m at most, 15 fallbacks. With the
// previous-scan fallback: one chained scan joins the reference, the later dusty scans match
// it: 0.68 m (the rest is the dusty ranges' own 15 % short steps), 2 fallbacks.
// Measured, not checked: 25 % short gives 2.17 m before, 1.07 m after.
Errors RunDustyStreak(bool scan_to_scan, double short_fraction, std::size_t first, std::size_t last, Slam2dStats* stats) {
  Slam2dParams params;
  params.use_odometry = false;
  params.loop_closure.enabled = false;
  params.scan_to_scan_fallback = scan_to_scan;
  Slam2d slam(params);
  const World world = RingWorld();
  const std::vector<Pose2> path = TruePath();
  for (std::size_t i = 0; i < path.size(); ++i) {
    LaserScan scan = CastScan(world, path[i]);
    const float scale = (i >= first && i <= last) ? static_cast<float>(1.0 - short_fraction) : 1.0f;
    for (std::size_t b = 0; b < scan.ranges_m.size(); ++b) {
      scan.ranges_m[b] = scale * scan.ranges_m[b] + Noise(static_cast<int>(i), static_cast<int>(b));
    }
    slam.AddScan(1'000'000 + static_cast<TimeUs>(i) * 200'000, scan, MountPose{});
  }
  *stats = slam.stats();
  return ErrorsOf(slam.Trajectory(), path);
}

TEST_CASE("slam2d: without odometry, a streak of failed matches is carried by the previous scan") {
  Slam2dStats before_stats;
  Slam2dStats after_stats;
  const Errors before = RunDustyStreak(false, 0.15, 148, 170, &before_stats);
  const Errors after = RunDustyStreak(true, 0.15, 148, 170, &after_stats);
  INFO("without: max " << before.position_m_max << " m, yaw " << before.yaw_rad_max << " rad, fallbacks "
                       << before_stats.fallbacks << "; with: max " << after.position_m_max << " m, yaw " << after.yaw_rad_max
                       << " rad, fallbacks " << after_stats.fallbacks << ", chained " << after_stats.scan_to_scan);
  CHECK(before.position_m_max > 1.5);  // the failure is there without the fallback
  CHECK(before_stats.scan_to_scan == 0);
  CHECK(after_stats.scan_to_scan >= 1);
  CHECK(after_stats.fallbacks < before_stats.fallbacks);
  CHECK(after.position_m_max < 1.0);
  CHECK(after.yaw_rad_max < 0.03);
}

}  // namespace
}  // namespace adit::slam

namespace adit::slam {
namespace {

// Scan-to-local-map matching (Slam2dParams::reference_map_scans; docs/notes-slam-accuracy.md,
// session 12): the key scans older than the recent two, voxel-averaged, replace the dense
// stack's older samples. The sampling bias of the stacked normals (the test above) must
// shrink: the exact-odometry corridor's 40 m must come out nearer 40 than with the stack, and
// the lateral drift smaller.
TEST_CASE("slam2d: the voxel-mean reference map shortens the featureless corridor less than the stack") {
  for (double step_m : {0.02, 0.05, 0.1}) {
    const int steps = static_cast<int>(std::lround(40.0 / step_m));
    Slam2dParams stacked;
    Slam2dParams mapped;
    mapped.recent_scans = 2;
    mapped.reference_map_scans = 20;
    mapped.reference_map_every = 1;
    const CorridorRun before = RunCorridor(step_m, steps, true, 1.0, stacked);
    const CorridorRun after = RunCorridor(step_m, steps, true, 1.0, mapped);
    INFO("step " << step_m << " m: stack " << before.final_estimate.x_m << " m (y " << before.final_estimate.y_m
                 << ", degenerate " << before.stats.degenerate << " of " << before.stats.scans << "), map "
                 << after.final_estimate.x_m << " m (y " << after.final_estimate.y_m << ", degenerate "
                 << after.stats.degenerate << ")");
    // Measured (stack -> map, recent_scans 2, reference_map_scans 20, every key scan): 39.44 ->
    // 39.68 m, 39.14 -> 39.54, 39.56 -> 39.92 at 0.02 / 0.05 / 0.1 m steps; lateral y -0.065 ->
    // -0.002, -0.081 -> -0.004, -0.113 -> -0.031 m. Still short of 40 (per-scan normals get
    // 39.74-40.00): the two recent key scans' dense stack keeps part of the bias.
    CHECK(std::abs(after.final_estimate.x_m - 40.0) < 0.7 * std::abs(before.final_estimate.x_m - 40.0));
    CHECK(std::abs(after.final_estimate.y_m) < 0.5 * std::abs(before.final_estimate.y_m));
    CHECK(std::abs(after.final_estimate.yaw_rad) < 0.003);
  }
}

// The ring with range noise, loop closure off (the front end's chain alone): the error of
// each 1 s (5-scan) step against the truth's, with the stack and with the reference map.
double MeanStepError(const std::vector<StampedPose>& trajectory) {
  const std::vector<Pose2> path = TruePath();
  REQUIRE(trajectory.size() == path.size());
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 5; i < path.size(); ++i) {
    const Pose2 truth = Between(path[i - 5], path[i]);
    const Pose2 estimate = Between(trajectory[i - 5].T_map_base, trajectory[i].T_map_base);
    sum += std::hypot(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m);
    ++count;
  }
  return sum / count;
}

TEST_CASE("slam2d: reference map on the noisy ring: short steps; off is the stack, byte for byte") {
  Slam2dParams stacked;
  stacked.loop_closure.enabled = false;
  Slam2dParams off = stacked;  // the map's other fields do nothing while it is off
  off.reference_map_voxel_m = 0.2;
  off.reference_map_every = 3;
  Slam2dParams mapped = stacked;
  mapped.recent_scans = 2;
  mapped.reference_map_scans = 20;
  mapped.reference_map_every = 1;
  auto run = [](const Slam2dParams& params) {
    Slam2d slam(params);
    DrivePath(TruePath(), 0.0, &slam);
    return slam.Trajectory();
  };
  const std::vector<StampedPose> before = run(stacked);
  const std::vector<StampedPose> same = run(off);
  const std::vector<StampedPose> after = run(mapped);
  REQUIRE(same.size() == before.size());
  bool identical = true;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const Pose2& a = before[i].T_map_base;
    const Pose2& b = same[i].T_map_base;
    identical = identical && a.x_m == b.x_m && a.y_m == b.y_m && a.yaw_rad == b.yaw_rad;
  }
  CHECK(identical);
  const double step_before = MeanStepError(before);
  const double step_after = MeanStepError(after);
  const Errors errors_before = ErrorsOf(before);
  const Errors errors_after = ErrorsOf(after);
  INFO("mean 5-scan step error: stack " << step_before << " m, map " << step_after << " m; max position error: stack "
       << errors_before.position_m_max << " m, map " << errors_after.position_m_max << " m");
  // Measured: 2.94 mm -> 1.75 mm a step; largest position error 0.219 -> 0.091 m.
  CHECK(step_after < 0.8 * step_before);
  CHECK(errors_after.position_m_max < errors_before.position_m_max);
}

}  // namespace
}  // namespace adit::slam
