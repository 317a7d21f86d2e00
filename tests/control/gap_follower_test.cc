// Tests of the explore gap follower (control/gap_follower.h) on hand-built fans of 181
// beams, one per degree from -90 to +90, from a laser at the front of the vehicle
// (x = 1 m). Defaults: free beyond 3 m, gaps at least 2 asin(1.6 / 6) = 30.9 deg wide,
// lookahead 2 m, cruise 0.3 m/s, stop at 0.5 m and full speed from 2 m of room ahead.
#include <catch2/catch.hpp>

#include <cmath>

#include "control/gap_follower.h"
#include "scan_test_util.h"

namespace adit {
namespace {

using testing::FanScan;
using testing::kDegToRad;
using testing::SetBeams;

MountPose FrontLaser() {
  MountPose mount;
  mount.x_m = 1.0;
  return mount;
}

GapFollowResult Follow(const LaserScan& scan, const GapFollowerParams& params = {}) {
  return FollowWidestGap(scan, FrontLaser(), VehicleParams{}, params);
}

// Walls 1.5 m away all round: in the lane (|y| <= 0.8 m) the nearest return is the beam at
// 32 deg, 1.5 cos(32 deg) ahead of the front, giving room (1.272 - 0.5) / 1.5.
const double kWallAheadM = 1.5 * std::cos(32.0 * kDegToRad);
const double kWallRoom = (kWallAheadM - 0.5) / 1.5;

TEST_CASE("A clear way: straight ahead at cruise speed") {
  const GapFollowResult result = Follow(FanScan(10.0f));
  REQUIRE(result.gap_found);
  CHECK(result.gap.width_rad >= 179.0 * kDegToRad);  // the +-90 deg beams sit on the edge
  CHECK(result.command.curvature_inv_m == Approx(0.0).margin(1e-12));
  CHECK(result.command.speed_mps == Approx(0.3));
  CHECK_FALSE(result.command.stop);
}

TEST_CASE("A corridor straight ahead: ~zero curvature, slowed by the walls") {
  LaserScan scan = FanScan(1.5f);
  SetBeams(&scan, 70, 110, 10.0f);  // -20 .. +20 deg open: 41 deg wide
  const GapFollowResult result = Follow(scan);
  REQUIRE(result.gap_found);
  CHECK(result.gap.width_rad == Approx(41.0 * kDegToRad));
  CHECK(result.gap.centre_rad == Approx(0.0).margin(1e-12));
  CHECK(result.command.curvature_inv_m == Approx(0.0).margin(1e-12));
  CHECK(result.nearest_ahead_m == Approx(kWallAheadM));
  CHECK(result.command.speed_mps == Approx(0.3 * kWallRoom));
}

TEST_CASE("A gap on the left: positive curvature 2 sin(50 deg) / 2, slower") {
  LaserScan scan = FanScan(1.5f);
  SetBeams(&scan, 120, 160, 10.0f);  // 30 .. 70 deg open, centre 50 deg
  const GapFollowResult result = Follow(scan);
  REQUIRE(result.gap_found);
  const double k = std::sin(50.0 * kDegToRad);  // 2 sin / 2 m
  CHECK(result.gap.centre_rad == Approx(50.0 * kDegToRad));
  CHECK(result.command.curvature_inv_m == Approx(k));
  CHECK(result.command.speed_mps == Approx(0.3 / (1.0 + k) * kWallRoom));
}

TEST_CASE("A gap on the right: negative curvature") {
  LaserScan scan = FanScan(1.5f);
  SetBeams(&scan, 20, 60, 10.0f);  // -70 .. -30 deg
  CHECK(Follow(scan).command.curvature_inv_m == Approx(-std::sin(50.0 * kDegToRad)));
}

TEST_CASE("The widest gap wins; equal widths go to the one nearer straight ahead") {
  LaserScan scan = FanScan(1.5f);
  SetBeams(&scan, 10, 50, 10.0f);    // 41 beams at -60 deg
  SetBeams(&scan, 120, 170, 10.0f);  // 51 beams at +55 deg: wider
  CHECK(Follow(scan).gap.first_beam == 120);
  LaserScan equal = FanScan(1.5f);
  SetBeams(&equal, 10, 50, 10.0f);    // centre -60 deg
  SetBeams(&equal, 115, 155, 10.0f);  // centre +45 deg: nearer ahead
  CHECK(Follow(equal).gap.first_beam == 115);
}

TEST_CASE("A mirror-image tie goes to the lowest beam index") {
  LaserScan scan = FanScan(1.5f);
  SetBeams(&scan, 20, 60, 10.0f);    // centre -50 deg
  SetBeams(&scan, 120, 160, 10.0f);  // centre +50 deg
  const GapFollowResult result = Follow(scan);
  CHECK(result.gap.first_beam == 20);
  CHECK(result.command.curvature_inv_m < 0.0);
}

TEST_CASE("No gap: speed 0 and stop, with the reason") {
  const GapFollowResult walls = Follow(FanScan(2.9f));
  CHECK_FALSE(walls.gap_found);
  CHECK(walls.command.speed_mps == 0.0);
  CHECK(walls.command.stop);
  CHECK(walls.reason == "no free gap: no run of beams >= 3.00 m wide enough for the vehicle");

  LaserScan narrow = FanScan(1.5f);
  SetBeams(&narrow, 75, 105, 10.0f);  // 31 beams: 31 deg >= 30.94 deg, the vehicle fits
  CHECK(Follow(narrow).gap_found);
  SetBeams(&narrow, 105, 105, 1.5f);  // 30 beams: 30 deg < 30.94 deg, it does not
  CHECK_FALSE(Follow(narrow).gap_found);
}

TEST_CASE("An all-zero scan is not open space: stop, and every figure finite") {
  const GapFollowResult result = Follow(FanScan(0.0f));
  CHECK_FALSE(result.gap_found);
  CHECK(result.command.speed_mps == 0.0);
  CHECK(result.command.stop);
  CHECK(std::isfinite(result.command.curvature_inv_m));

  GapFollowerParams trusting;
  trusting.no_return_is_free = true;  // the flag makes zeros open, as its doc says
  const GapFollowResult open = Follow(FanScan(0.0f), trusting);
  CHECK(open.gap_found);
  CHECK(std::isfinite(open.command.speed_mps));
  CHECK(open.command.speed_mps == Approx(0.3));
}

TEST_CASE("A return close ahead stops the vehicle inside a gap") {
  LaserScan scan = FanScan(10.0f);
  scan.ranges_m[90] = 0.4f;  // 0.4 m in front of the front
  const GapFollowResult result = Follow(scan);
  CHECK(result.gap_found);
  CHECK(result.command.speed_mps == 0.0);
  CHECK(result.command.stop);
  CHECK(result.reason == "return 0.40 m ahead <= 0.50 m");
}

TEST_CASE("Curvature is clamped to the vehicle's limit; the field of view is honoured") {
  LaserScan scan = FanScan(1.5f);
  SetBeams(&scan, 140, 180, 10.0f);  // centre 70 deg: 2 sin(70) / 2 = 0.94 > 0.8
  CHECK(Follow(scan).command.curvature_inv_m == Approx(0.8));

  GapFollowerParams narrow_view;
  narrow_view.field_of_view_rad = 60.0 * kDegToRad;  // +-30 deg only
  LaserScan side = FanScan(1.5f);
  SetBeams(&side, 120, 160, 10.0f);  // 30 .. 70 deg: outside but for beam 120
  CHECK_FALSE(Follow(side, narrow_view).gap_found);
}

TEST_CASE("GapFollowerParams::IsValid") {
  GapFollowerParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.slow_range_m = 0.4;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "gap_follower: 0 <= stop_range_m < slow_range_m <= 100 must hold");
}

}  // namespace
}  // namespace adit
