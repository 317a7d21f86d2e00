// Tests of scan-to-base conversion (control/scan_points.h): hand-placed beams through
// mounts that shift, turn and flip the laser, and the filter that keeps real returns only.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "control/scan_points.h"
#include "scan_test_util.h"

namespace adit {
namespace {

using testing::kDegToRad;

LaserScan ThreeBeams(float a, float b, float c) {
  LaserScan scan;
  scan.angle_min_rad = -90.0 * kDegToRad;
  scan.angle_increment_rad = 90.0 * kDegToRad;  // beams at -90, 0, +90 degrees
  scan.range_max_m = 8.0f;
  scan.ranges_m = {a, b, c};
  return scan;
}

TEST_CASE("A laser at the front, level: beams shift by the mount offset") {
  MountPose mount;
  mount.x_m = 1.0;
  mount.z_m = 0.5;
  const std::vector<Point2> points = ScanPointsInBase(ThreeBeams(1.0f, 2.0f, 3.0f), mount);
  REQUIRE(points.size() == 3);
  CHECK(points[0].x_m == Approx(1.0).margin(1e-12));
  CHECK(points[0].y_m == Approx(-1.0));
  CHECK(points[1].x_m == Approx(3.0));
  CHECK(points[1].y_m == Approx(0.0).margin(1e-12));
  CHECK(points[2].y_m == Approx(3.0));
}

TEST_CASE("A laser turned left by 90 degrees looks along +y") {
  MountPose mount;
  mount.yaw_rad = 90.0 * kDegToRad;
  const std::vector<Point2> points = ScanPointsInBase(ThreeBeams(1.0f, 2.0f, 3.0f), mount);
  REQUIRE(points.size() == 3);
  CHECK(points[1].x_m == Approx(0.0).margin(1e-12));
  CHECK(points[1].y_m == Approx(2.0));
  CHECK(points[2].x_m == Approx(-3.0));  // its left is the vehicle's back
}

TEST_CASE("An upside-down laser (roll = pi) mirrors left and right") {
  MountPose mount;
  mount.roll_rad = 180.0 * kDegToRad;
  const std::vector<Point2> points = ScanPointsInBase(ThreeBeams(1.0f, 2.0f, 3.0f), mount);
  REQUIRE(points.size() == 3);
  CHECK(points[2].y_m == Approx(-3.0));  // the sensor's +90 degree beam points right
  CHECK(BeamDirectionInBase(ThreeBeams(1, 1, 1), 2, mount) == Approx(-90.0 * kDegToRad));
}

TEST_CASE("Only real returns count: 0 < range < range_max, finite") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  CHECK(ScanPointsInBase(ThreeBeams(0.0f, 8.0f, 9.0f), MountPose{}).empty());
  CHECK(ScanPointsInBase(ThreeBeams(nan, std::numeric_limits<float>::infinity(), -1.0f),
                         MountPose{})
            .empty());
  CHECK(ScanPointsInBase(ThreeBeams(0.0f, 7.99f, 0.0f), MountPose{}).size() == 1);
  CHECK(IsRealReturn(0.001f, 8.0f));
  CHECK_FALSE(IsRealReturn(8.0f, 8.0f));
}

}  // namespace
}  // namespace adit
