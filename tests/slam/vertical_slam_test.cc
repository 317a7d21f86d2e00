// Tests of vertical SLAM (slam/vertical_slam.h), its plane matcher and its filters, on scans
// the simulator casts in worlds built in code (vertical_slam_sim.h): the height and pitch
// along a simulated 5 % ramp against the simulator's truth; the identity on a flat floor; the
// wall-grazing filter and the floor-hit filter each shown to matter by a case that goes wrong
// without it; degenerate scans (empty, NaN, all "nothing within range", a mount that is not
// vertical) give a failure value, not a crash; the same calls give the same numbers.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "slam/scan_matcher.h"
#include "slam/vertical_plane_matcher.h"
#include "slam/vertical_slam.h"
#include "vertical_slam_sim.h"

namespace adit::slam {
namespace {

const MountPose kHorizontalMount = sim::DefaultMount(SensorKind::kLaserHorizontal);
const MountPose kVerticalMount = sim::DefaultMount(SensorKind::kLaserVertical);

PlaneScan ToPlane(const LaserScan& scan) {
  PlaneScan plane;
  plane.origin_m = Eigen::Vector2d(kVerticalMount.x_m, kVerticalMount.z_m);
  std::string why;
  REQUIRE(VerticalScanToPlane(scan, kVerticalMount, &plane.points, &why));
  return plane;
}

// Drives `world` from plan pose `from` along +x by `length_m` in steps of `step_m`, feeding
// the true plan pose plus the simulator's wheel odometry noise as the horizontal estimate.
struct DriveResult {
  double z_error_end_m = 0.0;
  double pitch_error_max_rad = 0.0;  // once the vehicle is settled on the grade
  double pitch_error_rms_rad = 0.0;  // over the same stretch
  double yaw_error_key_max_rad = 0.0;  // over the same stretch, at the key scans (between keys the
                                       // heading is the horizontal estimate's increment since the key)
  double truth_rise_m = 0.0;
  VerticalSlamStats stats;
};

DriveResult DriveRamp(const sim::World& world, double x_from_m, double x_to_m, double step_m,
                      double settled_from_m, double settled_to_m, std::uint64_t seed, double weave_m = 0.0,
                      bool wall_filter = true, double key_distance_m = VerticalSlamParams{}.key_distance_m,
                      std::int64_t key_scans = VerticalSlamParams{}.key_scans,
                      bool key_heading_from_scans = VerticalSlamParams{}.key_heading_from_scans,
                      std::int64_t key_references = VerticalSlamParams{}.key_references) {
  sim::LaserParams laser;
  sim::Rng rng(seed);
  sim::OdometryModel odometry(sim::OdometryParams{}, 4);
  // A lateral weave of weave_m amplitude and 20 m wavelength (yaw +-atan(2 pi weave_m / 20)).
  auto plan_at = [&](double x_m) {
    const double k = 2.0 * 3.14159265358979323846 / 20.0, s = x_m - x_from_m;
    return Pose2{x_m, weave_m * std::sin(k * s), std::atan(weave_m * k * std::cos(k * s))};
  };
  Pose2 plan = plan_at(x_from_m);
  const Pose3 start = vs_testing::TruthPose3(
      sim::VehiclePose3(world, plan, vs_testing::kVehicleLength_m, vs_testing::kVehicleWidth_m));
  VerticalSlamParams params;
  params.filters.wall_filter = wall_filter;
  params.key_distance_m = key_distance_m;
  params.key_scans = key_scans;
  params.key_heading_from_scans = key_heading_from_scans;
  params.key_references = key_references;
  VerticalSlam slam(params, start);
  DriveResult result;
  double sum_sq_rad2 = 0.0;
  std::int64_t settled = 0;
  Pose2 previous = plan;
  for (std::int64_t k = 0; plan.x_m <= x_to_m; ++k) {
    plan = plan_at(x_from_m + static_cast<double>(k) * step_m);
    const vs_testing::Reading r = vs_testing::Sense(world, plan, laser, rng);
    const Odometry odo = odometry.Update(previous, plan, sim::OdometryBias{}, rng);
    previous = plan;
    const HorizontalFilterResult filtered = slam.FilterHorizontal(r.horizontal, kHorizontalMount);
    slam.AddHorizontal(k * 13333, Pose2{odo.x_m, odo.y_m, odo.yaw_rad},
                       ScanToPointCloud(filtered.scan, kHorizontalMount));
    const VerticalSlamUpdate u = slam.AddVerticalScan(k * 13333, r.vertical, kVerticalMount);
    REQUIRE(u.ok());
    const Pose3 truth = vs_testing::TruthPose3(r.T_world_base);
    result.z_error_end_m = (u.T_world_base.z_m - start.z_m) - (truth.z_m - start.z_m);
    result.truth_rise_m = truth.z_m - start.z_m;
    if (plan.x_m >= settled_from_m && plan.x_m <= settled_to_m) {
      const double e_rad = u.T_world_base.pitch_rad - truth.pitch_rad;
      result.pitch_error_max_rad = std::max(result.pitch_error_max_rad, std::abs(e_rad));
      const double yaw_e_rad = std::remainder(u.T_world_base.yaw_rad - truth.yaw_rad, 2.0 * 3.14159265358979323846);
      if (u.new_key) result.yaw_error_key_max_rad = std::max(result.yaw_error_key_max_rad, std::abs(yaw_e_rad));
      sum_sq_rad2 += e_rad * e_rad;
      ++settled;
    }
  }
  if (settled > 0) result.pitch_error_rms_rad = std::sqrt(sum_sq_rad2 / static_cast<double>(settled));
  result.stats = slam.stats();
  return result;
}

TEST_CASE("On a simulated 5 % ramp the height and pitch follow the simulator's truth") {
  vs_testing::RampSpec spec;
  spec.grade_m = 30.0;
  const sim::World world = vs_testing::RampWorld(spec);
  // From level floor 5 m before the grade to its top, in 2 cm steps (75 Hz at 1.5 m/s).
  const DriveResult r = DriveRamp(world, -5.0, 30.0, 0.02, 3.0, 28.0, 7);
  CHECK(r.truth_rise_m == Approx(1.5).margin(1e-6));
  CHECK(std::abs(r.z_error_end_m) <= 0.05);        // 3 % of the 1.5 m climbed
  CHECK(r.pitch_error_max_rad <= 3e-3);            // 6 % of the 50 mrad grade
  CHECK(r.stats.failures == 0);
  CHECK(r.stats.keys >= 8);                        // the key chain really ran (4 m keys)
}

// Weaving up the grade (yaw +-5.4 degrees), the vertical plane grazes the side walls 20-40 m
// ahead; their crossings slide with every sideways step and turn, and the plane matcher takes
// them for a face: the height drifts. With the wall-grazing filter it drifts less. Pinned to
// 0.5 m keys, where it shows: with the default 4 m keys (and the key keeping its roll) both
// stay within 0.04 m on this 60 m grade, without the filter 0.009 m, with it 0.032 m.
TEST_CASE("The wall-grazing filter matters when the vehicle weaves up a grade") {
  vs_testing::RampSpec spec;
  spec.grade_m = 60.0;
  const sim::World world = vs_testing::RampWorld(spec);
  // Driven from -5 m to 25 m of the 60 m grade (30 m, 2240 scans a run; it was -5 to 60 m, 65 m:
  // the CI's slowest test, 980 s in Debug). The far part of the grade stays in view.
  // Also pinned to keys of one scan (key_scans 1): with 16, +0.015 m with and +0.026 m without.
  const DriveResult with = DriveRamp(world, -5.0, 25.0, 0.0134, 3.0, 23.0, 7, 0.3, true, 0.5, 1);
  const DriveResult without = DriveRamp(world, -5.0, 25.0, 0.0134, 3.0, 23.0, 7, 0.3, false, 0.5, 1);
  CHECK(with.stats.wall_filtered_scans > 1000);
  CHECK(without.stats.wall_filtered_scans == 0);
  // 1 m/s at 75 Hz, seed 7, to x = 25 m: +0.002 m with the filter (1378 scans filtered), +0.037 m
  // without (to x = 60 m: +0.002 m and +0.116 m).
  CHECK(std::abs(with.z_error_end_m) < 0.05);
  CHECK(std::abs(without.z_error_end_m) > 3.0 * std::abs(with.z_error_end_m));
  CHECK(std::abs(without.z_error_end_m) > 0.02);  // the filter's effect is not a rounding of two small numbers
}

// A key of several scans (VerticalSlamParams::key_scans): the key chain's pitch is a random
// walk of the laser noise of the scan each key is the reference for; a key made of the key
// scan and the 15 scans before it (placed by their own matches) averages that noise. Level
// floor, true plan poses plus odometry noise, 1 cm range noise, 4 m keys, 60 m; three seeds.
TEST_CASE("A key made of several scans keeps the pitch closer to the truth") {
  vs_testing::RampSpec spec;
  spec.grade = 0.0;
  spec.grade_m = 80.0;
  const sim::World world = vs_testing::RampWorld(spec);
  double rms_one = 0.0, rms_many = 0.0;
  for (const std::uint64_t seed : {3u, 4u, 5u}) {
    // (Each key matched against the newest key only: the key's own scans are what is shown.)
    const DriveResult one = DriveRamp(world, -5.0, 55.0, 0.02, 0.0, 55.0, seed, 0.0, true, 4.0, 1, true, 1);
    const DriveResult many = DriveRamp(world, -5.0, 55.0, 0.02, 0.0, 55.0, seed, 0.0, true, 4.0, 16, true, 1);
    CHECK(one.stats.failures == 0);
    CHECK(many.stats.failures == 0);
    CHECK(many.stats.keys >= 12);  // the key chain really ran
    rms_one += one.pitch_error_rms_rad * one.pitch_error_rms_rad;
    rms_many += many.pitch_error_rms_rad * many.pitch_error_rms_rad;
  }
  rms_one = std::sqrt(rms_one / 3.0), rms_many = std::sqrt(rms_many / 3.0);
  UNSCOPED_INFO("pitch error RMS: 1 scan a key " << rms_one << " rad, 16 scans " << rms_many << " rad");
  CHECK(rms_many < 0.7 * rms_one);
}

// Each new key matched against the three newest keys at once (VerticalSlamParams::
// key_references = 3, the default since session 8), not the newest alone: the step of the key
// chain's pitch walk is then an average over more of the floor and roof, so the walk is
// slower. Weaving 0.3 m up the 5 % grade, 100 m from the level start, three seeds.
TEST_CASE("A key matched against three keys keeps the pitch closer to the truth than against one") {
  vs_testing::RampSpec spec;
  spec.grade_m = 100.0;
  const sim::World world = vs_testing::RampWorld(spec);
  double rms_one = 0.0, rms_three = 0.0;
  for (const std::uint64_t seed : {3u, 4u, 5u}) {
    const VerticalSlamParams d;
    const DriveResult one = DriveRamp(world, -5.0, 100.0, 0.02, 0.0, 100.0, seed, 0.3, true, d.key_distance_m,
                                      d.key_scans, d.key_heading_from_scans, 1);
    const DriveResult three = DriveRamp(world, -5.0, 100.0, 0.02, 0.0, 100.0, seed, 0.3, true, d.key_distance_m,
                                        d.key_scans, d.key_heading_from_scans, 3);
    CHECK(one.stats.failures == 0);
    CHECK(three.stats.failures == 0);
    rms_one += one.pitch_error_rms_rad * one.pitch_error_rms_rad;
    rms_three += three.pitch_error_rms_rad * three.pitch_error_rms_rad;
  }
  rms_one = std::sqrt(rms_one / 3.0), rms_three = std::sqrt(rms_three / 3.0);
  UNSCOPED_INFO("pitch error RMS: against 1 key " << rms_one << " rad, against 3 keys " << rms_three << " rad");
  CHECK(rms_three < 0.9 * rms_one);  // measured: 0.81x
}

// Key to key, the heading comes from the horizontal returns (VerticalSlamParams::
// key_heading_from_scans), not from wheel odometry's 0.005 rad/sqrt(m): the plane match cannot
// see a heading error, and off the fall line by E the vehicle climbs cos(E) of the grade
// (weaving seed 7 over 300 m: -0.170 m with odometry's heading, -0.087 m with the scans').
// Weaving up the 5 % grade, 60 m from the level start, three seeds: the largest heading error
// of a key (the chain carries it; a scan between keys adds the horizontal estimate's increment).
TEST_CASE("The key-to-key heading from the horizontal returns holds where wheel odometry drifts") {
  vs_testing::RampSpec spec;
  spec.grade_m = 60.0;
  const sim::World world = vs_testing::RampWorld(spec);
  double worst_scans = 0.0, worst_odometry = 0.0;
  for (const std::uint64_t seed : {3u, 4u, 7u}) {
    const DriveResult scans = DriveRamp(world, -5.0, 55.0, 0.02, 0.0, 55.0, seed, 0.3, true,
                                        VerticalSlamParams{}.key_distance_m, VerticalSlamParams{}.key_scans, true);
    const DriveResult odometry = DriveRamp(world, -5.0, 55.0, 0.02, 0.0, 55.0, seed, 0.3, true,
                                           VerticalSlamParams{}.key_distance_m, VerticalSlamParams{}.key_scans, false);
    CHECK(scans.stats.failures == 0);
    CHECK(scans.stats.keys >= 20);  // the key chain really ran (weaving: a key per 0.05 rad of yaw too)
    CHECK(scans.stats.heading_matched_keys >= scans.stats.keys - 2);
    CHECK(odometry.stats.heading_matched_keys == 0);
    UNSCOPED_INFO("seed " << seed << ": largest heading error " << scans.yaw_error_key_max_rad << " rad from the scans, "
                          << odometry.yaw_error_key_max_rad << " rad from odometry");
    worst_scans = std::max(worst_scans, scans.yaw_error_key_max_rad);
    worst_odometry = std::max(worst_odometry, odometry.yaw_error_key_max_rad);
  }
  CHECK(worst_scans < 0.003);
  CHECK(worst_scans < 0.3 * worst_odometry);
}

TEST_CASE("On a flat floor, standing still, the pose stays the identity") {
  vs_testing::RampSpec spec;
  spec.grade = 0.0;
  const sim::World world = vs_testing::RampWorld(spec);
  sim::Rng rng(3);
  const Pose2 plan{-10.0, 0.0, 0.0};
  VerticalSlam slam{VerticalSlamParams{}};
  for (int k = 0; k < 200; ++k) {  // 200 noisy scans from one pose
    const vs_testing::Reading r = vs_testing::Sense(world, plan, sim::LaserParams{}, rng);
    slam.AddHorizontal(k * 13333, Pose2{}, ScanToPointCloud(r.horizontal, kHorizontalMount));
    REQUIRE(slam.AddVerticalScan(k * 13333, r.vertical, kVerticalMount).ok());
  }
  const Pose3 p = slam.T_world_base();
  CHECK(std::abs(p.x_m) < 0.02);
  CHECK(std::abs(p.y_m) < 1e-12);
  CHECK(std::abs(p.z_m) < 0.005);
  CHECK(std::abs(p.pitch_rad) < 5e-4);
  CHECK(std::abs(p.yaw_rad) < 1e-12);
  CHECK(slam.stats().keys == 1);

  // And a noise-free scan matched to itself is the identity to rounding.
  sim::LaserParams exact;
  exact.range_sigma_m = 0.0;
  const PlaneScan a = ToPlane(vs_testing::Sense(world, plan, exact, rng).vertical);
  const PlaneMatchResult m = MatchPlaneScans(a, a, Pose2{}, PlaneMatchParams{});
  REQUIRE(m.ok());
  CHECK(std::abs(m.T_ref_scan.x_m) < 1e-8);
  CHECK(std::abs(m.T_ref_scan.y_m) < 1e-8);
  CHECK(std::abs(m.T_ref_scan.yaw_rad) < 1e-8);
  CHECK(m.degenerate);  // floor, roof and a face 30 m off: u is held by the prior
}

TEST_CASE("A known pitch and height step between two noise-free scans is recovered") {
  vs_testing::RampSpec spec;
  const sim::World world = vs_testing::RampWorld(spec);
  sim::LaserParams exact;
  exact.range_sigma_m = 0.0;
  sim::Rng rng(1);
  // Both on the grade: the same view, so the truth relative pose is the plan step along it.
  const vs_testing::Reading a = vs_testing::Sense(world, Pose2{10.0, 0.0, 0.0}, exact, rng);
  const vs_testing::Reading b = vs_testing::Sense(world, Pose2{10.4, 0.0, 0.0}, exact, rng);
  const Eigen::Isometry3d T_a_b = a.T_world_base.inverse() * b.T_world_base;
  const PlaneMatchResult m =
      MatchPlaneScans(ToPlane(a.vertical), ToPlane(b.vertical), Pose2{T_a_b.translation().x(), 0.03, 0.01},
                      PlaneMatchParams{});
  REQUIRE(m.ok());
  CHECK(m.T_ref_scan.x_m == Approx(T_a_b.translation().x()).margin(1e-3));
  CHECK(m.T_ref_scan.y_m == Approx(T_a_b.translation().z()).margin(1e-4));
  CHECK(m.T_ref_scan.yaw_rad == Approx(0.0).margin(1e-5));
}

// Yawed 5.4 degrees on the level floor 15 m before a 5 % grade, the vertical plane meets the
// side wall 21 m ahead, so its last roof returns are sparse and straddle the roof's bend at the
// foot of the grade: three returns 1.5 and 2.2 m apart, the last 19 mm up. A window through
// them deviates 4 mm from straight; with a 2 mm floor on the straightness test's sigma
// (straight_sigma_m_min = surface_sigma_m, as before) it passed as a line, tilted, and level
// returns 13 cm along it were read as a pitch of 0.13 mrad, noise-free, with the true guess:
// the weaving runs' positive lean (docs/notes-vertical-lean.md).
TEST_CASE("A window of sparse returns across a slight bend is no line") {
  vs_testing::RampSpec spec;
  spec.grade_m = 30.0;
  const sim::World world = vs_testing::RampWorld(spec);
  sim::LaserParams exact;
  exact.range_sigma_m = 0.0;
  sim::Rng rng(1);
  // The eval's weave (0.3 m, 20 m wavelength) at its start and 0.133 m later.
  auto plan_at = [](double s_m) {
    const double k = 2.0 * 3.14159265358979323846 / 20.0;
    return Pose2{-15.0 + s_m, 0.3 * std::sin(k * s_m), std::atan(0.3 * k * std::cos(k * s_m))};
  };
  const Pose2 plan_a = plan_at(0.0), plan_b = plan_at(20 * 0.0066666);
  auto plane_of = [&](const vs_testing::Reading& r) {
    PlaneScan plane = ToPlane(r.vertical);
    const WallCrossing wall = FindWallCrossing(ScanToPointCloud(r.horizontal, kHorizontalMount), kVerticalMount.y_m,
                                               VerticalFilterParams{});
    REQUIRE(wall.grazed);
    DropBeyond(wall.forward_m - VerticalFilterParams{}.wall_margin_m, &plane.points);
    return plane;
  };
  const PlaneScan a = plane_of(vs_testing::Sense(world, plan_a, exact, rng));
  const PlaneScan b = plane_of(vs_testing::Sense(world, plan_b, exact, rng));
  const Pose2 guess{Between(plan_a, plan_b).x_m, 0.0, 0.0};  // the truth: level floor, no pitch
  const PlaneMatchResult now = MatchPlaneScans(a, b, guess, PlaneMatchParams{});
  PlaneMatchParams before;
  before.straight_sigma_m_min = before.surface_sigma_m;
  const PlaneMatchResult then = MatchPlaneScans(a, b, guess, before);
  REQUIRE(now.ok());
  REQUIRE(then.ok());
  CHECK(std::abs(now.T_ref_scan.yaw_rad) < 1e-6);
  CHECK(std::abs(then.T_ref_scan.yaw_rad) > 5e-5);  // the case shows the bend (0.13 mrad)
}

// The joint match (VerticalSlamParams::key_references > 1): an earlier scan brought into the
// reference's frame by the true pose pulls the match to the same truth; a reference given twice
// changes nothing but the weights' scale.
TEST_CASE("A scan matched against two references at once recovers the true step") {
  vs_testing::RampSpec spec;
  const sim::World world = vs_testing::RampWorld(spec);
  sim::LaserParams exact;
  exact.range_sigma_m = 0.0;
  sim::Rng rng(1);
  const vs_testing::Reading a = vs_testing::Sense(world, Pose2{10.0, 0.0, 0.0}, exact, rng);
  const vs_testing::Reading earlier = vs_testing::Sense(world, Pose2{6.0, 0.0, 0.0}, exact, rng);
  const vs_testing::Reading b = vs_testing::Sense(world, Pose2{10.4, 0.0, 0.0}, exact, rng);
  const Eigen::Isometry3d T_a_b = a.T_world_base.inverse() * b.T_world_base;
  const Eigen::Isometry3d T_a_e = a.T_world_base.inverse() * earlier.T_world_base;
  PlaneScan e_in_a;
  const PlaneScan e = ToPlane(earlier.vertical);
  for (const Eigen::Vector2d& p : e.points.points_m) {
    const Eigen::Vector3d q = T_a_e * Eigen::Vector3d(p.x(), 0.0, p.y());
    e_in_a.points.points_m.emplace_back(q.x(), q.z());
  }
  const Eigen::Vector3d o = T_a_e * Eigen::Vector3d(e.origin_m.x(), 0.0, e.origin_m.y());
  e_in_a.origin_m = Eigen::Vector2d(o.x(), o.z());
  const Pose2 guess{T_a_b.translation().x(), 0.03, 0.01};
  const PlaneMatchResult joint = MatchPlaneScansJoint({ToPlane(a.vertical), e_in_a}, ToPlane(b.vertical), guess,
                                                      PlaneMatchParams{});
  REQUIRE(joint.ok());
  CHECK(joint.T_ref_scan.x_m == Approx(T_a_b.translation().x()).margin(1e-3));
  CHECK(joint.T_ref_scan.y_m == Approx(T_a_b.translation().z()).margin(1e-4));
  CHECK(joint.T_ref_scan.yaw_rad == Approx(0.0).margin(1e-5));
  const PlaneMatchResult single = MatchPlaneScans(ToPlane(a.vertical), ToPlane(b.vertical), guess, PlaneMatchParams{});
  const PlaneMatchResult twice =
      MatchPlaneScansJoint({ToPlane(a.vertical), ToPlane(a.vertical)}, ToPlane(b.vertical), guess, PlaneMatchParams{});
  REQUIRE(single.ok());
  REQUIRE(twice.ok());
  CHECK(twice.T_ref_scan.y_m == Approx(single.T_ref_scan.y_m).margin(1e-9));
  CHECK(twice.T_ref_scan.yaw_rad == Approx(single.T_ref_scan.yaw_rad).margin(1e-9));
}

// The side walls' returns beyond ~20 m cut (as the floor-hit filter does on a grade), the
// plane yawed 0.06 rad towards the left wall: no return pair straddles its trace, yet the
// vertical laser sees the wall ~33 m ahead. The left wall's last returns are extended to it;
// the right wall runs away from the trace. Before session h22 nothing was found here and the
// wall's vertical returns biased the pitch while weaving (docs/notes-volumetric.md).
TEST_CASE("The wall-grazing filter extends a cut side wall to the plane") {
  const sim::World world = vs_testing::BendWorld(80.0, 0.0, 0.0);
  sim::Rng rng(2);
  const vs_testing::Reading r = vs_testing::Sense(world, Pose2{5.0, 0.0, 0.06}, sim::LaserParams{}, rng);
  PointCloud2 cut = ScanToPointCloud(r.horizontal, kHorizontalMount);
  DropBeyond(20.0, &cut);
  const WallCrossing c = FindWallCrossing(cut, 0.0, VerticalFilterParams{});
  REQUIRE(c.found);
  CHECK(c.grazed);
  CHECK(c.incidence_rad == Approx(0.06).margin(0.02));
  CHECK(c.forward_m == Approx(2.0 / std::sin(0.06)).margin(5.0));
}

// The wall-grazing filter's detection: a vehicle yawed 0.17 rad towards the left wall of a
// straight 4 m drift; the vertical plane meets that wall ~12 m ahead at ~10 degrees.
TEST_CASE("The wall-grazing filter finds the wall the vertical plane grazes") {
  // The crossing itself: found ahead, at a grazing incidence of about 10 degrees.
  const sim::World world = vs_testing::BendWorld(60.0, 0.0, 0.0);
  sim::Rng rng(2);
  const vs_testing::Reading r = vs_testing::Sense(world, Pose2{5.0, 0.0, 0.17}, sim::LaserParams{}, rng);
  const WallCrossing c = FindWallCrossing(ScanToPointCloud(r.horizontal, kHorizontalMount), 0.0, VerticalFilterParams{});
  REQUIRE(c.found);
  CHECK(c.grazed);
  CHECK(c.incidence_rad == Approx(0.17).margin(0.03));
  CHECK(c.forward_m == Approx(2.0 / std::sin(0.17)).margin(0.3));  // from the base origin

  // Switched on, VerticalSlam drops the vertical returns from there on.
  VerticalSlamParams params;
  params.filters.wall_filter = true;
  VerticalSlam slam(params);
  slam.AddHorizontal(0, Pose2{}, ScanToPointCloud(r.horizontal, kHorizontalMount));
  const VerticalSlamUpdate u = slam.AddVerticalScan(0, r.vertical, kVerticalMount);
  REQUIRE(u.ok());
  CHECK(u.wall.grazed);
  CHECK(u.wall_points_dropped > 5);
}

TEST_CASE("A dead end square ahead is not grazed: its returns stay and fix the forward distance") {
  const sim::World world = vs_testing::BendWorld(20.0, 0.0, 0.0);
  sim::Rng rng(2);
  const vs_testing::Reading r = vs_testing::Sense(world, Pose2{5.0, 0.0, 0.0}, sim::LaserParams{}, rng);
  const WallCrossing c = FindWallCrossing(ScanToPointCloud(r.horizontal, kHorizontalMount), 0.0, VerticalFilterParams{});
  REQUIRE(c.found);
  CHECK_FALSE(c.grazed);
  CHECK(c.forward_m == Approx(15.0).margin(0.1));  // the dead end at x 20, 15 m ahead
}

// Consecutive horizontal scans matched in 2-D as the vehicle drives over the foot of the
// grade (level floor, then 5 %): while it pitches, the horizontal plane cuts the rising
// floor along a line across the drift that races away, and the 2-D matcher, with nothing
// else along the drift, reads it as motion. Returns the summed error of the matched forward
// distance against the truth plan steps.
double ForwardErrorOverTheFoot(bool floor_filter, std::int64_t* dropped) {
  vs_testing::RampSpec spec;
  const sim::World world = vs_testing::RampWorld(spec);
  VerticalFilterParams filters;
  ScanMatchParams matcher;
  matcher.correlative_on_poor_fit = false;
  sim::Rng rng(9);
  const double step_m = 0.0067;  // 0.5 m/s at 75 Hz
  PointCloud2 previous;
  double error_m = 0.0;
  *dropped = 0;
  for (int k = 0; k <= 450; ++k) {
    const Pose2 plan{-1.0 + step_m * k, 0.0, 0.0};
    const vs_testing::Reading r = vs_testing::Sense(world, plan, sim::LaserParams{}, rng);
    LaserScan horizontal = r.horizontal;
    if (floor_filter) {
      const PlaneScan plane = ToPlane(r.vertical);
      const HorizontalFilterResult f = FilterHorizontalScan(
          horizontal, kHorizontalMount, FindPlaneCut(plane.points, kHorizontalMount.z_m, filters), filters);
      horizontal = f.scan;
      *dropped += f.dropped;
    }
    const PointCloud2 cloud = ScanToPointCloud(horizontal, kHorizontalMount);
    if (k > 0) {
      const ScanMatchResult m = MatchScans(previous, cloud, Pose2{step_m, 0.0, 0.0}, matcher);
      REQUIRE(m.ok());
      error_m += m.T_ref_scan.x_m - step_m;
    }
    previous = cloud;
  }
  return std::abs(error_m);
}

TEST_CASE("The floor-hit filter keeps the rising floor out of the horizontal scans at a grade change") {
  std::int64_t dropped_with = 0, dropped_without = 0;
  const double with_m = ForwardErrorOverTheFoot(true, &dropped_with);
  const double without_m = ForwardErrorOverTheFoot(false, &dropped_without);
  // 450 scan-to-scan matches: 0.98 m with the filter (small biases of the chained 2-D
  // matches, all in the same direction), 28 m without (seed 9).
  CHECK(with_m < 2.0);
  CHECK(without_m > 10.0);
  CHECK(without_m > 10.0 * with_m);
  CHECK(dropped_with > 1000);
}

TEST_CASE("Degenerate vertical scans give a failure value, never a crash") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  LaserScan base;
  base.angle_min_rad = -1.5707963267948966;
  base.angle_increment_rad = 3.14159265358979323846 / 180.0;
  base.range_max_m = 80.0f;
  std::vector<LaserScan> bad(4, base);
  bad[1].ranges_m.assign(181, nan);      // all NaN
  bad[2].ranges_m.assign(181, 80.0f);    // all "nothing within range"
  bad[3].ranges_m.assign(181, 0.0f);     // all "no valid return"
  for (const LaserScan& scan : bad) {    // bad[0]: no beams at all
    VerticalSlam slam{VerticalSlamParams{}};
    slam.AddHorizontal(0, Pose2{}, PointCloud2{});
    slam.AddHorizontal(1, Pose2{0.3, 0.0, 0.0}, PointCloud2{});
    const VerticalSlamUpdate u = slam.AddVerticalScan(1, scan, kVerticalMount);
    CHECK_FALSE(u.ok());
    CHECK(u.failure.find("real returns") != std::string::npos);
    CHECK(u.T_world_base.x_m == Approx(0.3));  // dead reckoning on the horizontal estimate
    CHECK(std::isfinite(u.T_world_base.z_m));
    CHECK(slam.stats().failures == 1);
    // The floor-hit filter has no profile yet: it leaves the horizontal scan alone.
    const HorizontalFilterResult f = slam.FilterHorizontal(scan, kHorizontalMount);
    CHECK(f.dropped == 0);
    CHECK_FALSE(f.not_applied.empty());
  }
  // A good scan with a mount whose plane is not vertical.
  vs_testing::RampSpec spec;
  const sim::World world = vs_testing::RampWorld(spec);
  sim::Rng rng(1);
  const vs_testing::Reading r = vs_testing::Sense(world, Pose2{-10.0, 0.0, 0.0}, sim::LaserParams{}, rng);
  VerticalSlam slam{VerticalSlamParams{}};
  const VerticalSlamUpdate u = slam.AddVerticalScan(0, r.vertical, kHorizontalMount);
  CHECK_FALSE(u.ok());
  CHECK(u.failure.find("not the base x-z plane") != std::string::npos);
  // The matcher and the filters on empty and NaN input.
  const PlaneMatchResult m = MatchPlaneScans(PlaneScan{}, PlaneScan{}, Pose2{}, PlaneMatchParams{});
  CHECK_FALSE(m.ok());
  CHECK_FALSE(FindWallCrossing(PointCloud2{}, 0.0, VerticalFilterParams{}).found);
  CHECK(FindPlaneCut(PointCloud2{}, 0.5, VerticalFilterParams{}) == kNoCut_m);
  CHECK(FilterHorizontalScan(bad[1], kHorizontalMount, 3.0, VerticalFilterParams{}).dropped == 0);
  PlaneScan nan_guess = ToPlane(r.vertical);
  CHECK_FALSE(MatchPlaneScans(nan_guess, nan_guess, Pose2{std::nan(""), 0.0, 0.0}, PlaneMatchParams{}).ok());
}

TEST_CASE("The same calls give the same numbers") {
  vs_testing::RampSpec spec;
  spec.grade_m = 10.0;
  const sim::World world = vs_testing::RampWorld(spec);
  const DriveResult a = DriveRamp(world, -2.0, 4.0, 0.02, 0.0, 0.0, 11);
  const DriveResult b = DriveRamp(world, -2.0, 4.0, 0.02, 0.0, 0.0, 11);
  CHECK(a.z_error_end_m == b.z_error_end_m);
  CHECK(a.stats.keys == b.stats.keys);
}

// The horizontal forward step is a plan distance (the simulator's odometry integrates plan
// increments): pitched on a grade, 1 m of plan is 1 / cos(pitch) along the floor. A scan
// with no returns fails, so the pose is the guess alone: its plan advance shows the step.
TEST_CASE("The forward step is a plan distance unless forward_is_plan is false") {
  auto plan_advance = [](bool forward_is_plan) {
    VerticalSlamParams params;
    params.forward_is_plan = forward_is_plan;
    Pose3 start;
    start.pitch_rad = -std::atan(0.05);  // nose up on a 5 % grade
    VerticalSlam slam(params, start);
    LaserScan empty;
    empty.range_max_m = 80.0f;
    empty.ranges_m.assign(181, 0.0f);
    empty.angle_min_rad = -1.5708f;
    empty.angle_increment_rad = 0.01745f;
    slam.AddHorizontal(0, Pose2{0.0, 0.0, 0.0}, PointCloud2{});
    CHECK_FALSE(slam.AddVerticalScan(0, empty, kVerticalMount).ok());
    slam.AddHorizontal(13333, Pose2{1.0, 0.0, 0.0}, PointCloud2{});
    const VerticalSlamUpdate u = slam.AddVerticalScan(13333, empty, kVerticalMount);
    CHECK_FALSE(u.ok());
    return u.T_world_base;
  };
  const Pose3 plan = plan_advance(true), floor = plan_advance(false);
  CHECK(plan.x_m == Approx(1.0).margin(1e-9));
  CHECK(plan.z_m == Approx(0.05).margin(1e-9));
  CHECK(floor.x_m == Approx(std::cos(std::atan(0.05))).margin(1e-9));
}

TEST_CASE("Params are validated") {
  VerticalSlamParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.key_distance_m = 0.0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("key_distance_m") != std::string::npos);
  params = VerticalSlamParams{};
  params.filters.wall_incidence_rad_min = 2.0;
  CHECK_FALSE(params.IsValid(&why));
  params = VerticalSlamParams{};
  params.matcher.guess_u_sigma_m = 0.0;
  CHECK_FALSE(params.IsValid(&why));
  params = VerticalSlamParams{};
  params.key_references = 0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("key_references") != std::string::npos);
  params = VerticalSlamParams{};
  params.key_scans = 0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("key_scans") != std::string::npos);
  params = VerticalSlamParams{};
  params.heading_matcher.guess_u_sigma_m = 0.0;
  CHECK_FALSE(params.IsValid(&why));
}

}  // namespace
}  // namespace adit::slam
