// The sweep's points: mount, tilt and planar pose applied in the right order; non-returns
// dropped.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "nav/sweep_cloud.h"

using namespace adit;

namespace {

TiltScan Line(double tilt_rad, std::vector<float> ranges) {
  TiltScan line;
  line.tilt_rad = tilt_rad;
  line.scan.angle_min_rad = -M_PI / 2;
  line.scan.angle_increment_rad = M_PI / 2;  // beams at -90, 0, +90 deg
  line.scan.range_max_m = 30.0f;
  line.scan.ranges_m = std::move(ranges);
  return line;
}

}  // namespace

TEST_CASE("sweep cloud: a 45 deg down line from 0.9 m hits the floor 0.9 m ahead") {
  MountPose mount;
  mount.x_m = 0.9;
  mount.z_m = 0.9;
  nav::SweepCloud cloud;
  const float r = static_cast<float>(0.9 * std::sqrt(2.0));
  cloud.Add(Line(M_PI / 4, {0.0f, r, 30.0f}), mount, Pose2{});
  REQUIRE(cloud.points().size() == 1);  // 0 (no return) and range_max (nothing) are dropped
  CHECK(cloud.beams_dropped() == 2);
  CHECK(cloud.points()[0].x_m == Approx(1.8));
  CHECK(cloud.points()[0].y_m == Approx(0.0).margin(1e-6));
  CHECK(cloud.points()[0].z_m == Approx(0.0).margin(1e-6));
}

TEST_CASE("sweep cloud: the planar pose moves and turns the points; z stays the base's") {
  MountPose mount;
  mount.z_m = 1.0;
  nav::SweepCloud cloud;
  // Level line, beam at +90 deg (left), 2 m: base point (0, 2, 1).
  cloud.Add(Line(0.0, {30.0f, 30.0f, 2.0f}), mount, Pose2{10.0, 5.0, M_PI / 2});
  REQUIRE(cloud.points().size() == 1);
  CHECK(cloud.points()[0].x_m == Approx(8.0));  // left of a vehicle facing +y is -x
  CHECK(cloud.points()[0].y_m == Approx(5.0));
  CHECK(cloud.points()[0].z_m == Approx(1.0));
  CHECK(cloud.lines() == 1);
  cloud.Clear();
  CHECK(cloud.points().empty());
  CHECK(cloud.lines() == 0);
}

TEST_CASE("sweep cloud: NaN and negative ranges are not points") {
  nav::SweepCloud cloud;
  cloud.Add(Line(0.0, {std::numeric_limits<float>::quiet_NaN(), -1.0f, 1.0f}), MountPose{}, Pose2{});
  CHECK(cloud.points().size() == 1);
  CHECK(cloud.beams_dropped() == 2);
}
