// Wall centring: offset and direction from the side walls, one-sided with a width hint,
// nothing from one wall alone, and the reversing curvature's sign.
#include <catch2/catch.hpp>
#include <cmath>

#include "control/wall_centring.h"

using namespace adit;

namespace {

// A scan from a laser at the base origin, facing +x, 361 beams over 180 deg, of a corridor
// whose walls are the lines y = left_m and y = right_m (in the base frame), optionally with
// a gap in the right wall for x in [gap_from, gap_to).
LaserScan CorridorScan(double left_m, double right_m, double gap_from = 1e9, double gap_to = 1e9) {
  LaserScan scan;
  scan.angle_min_rad = -M_PI / 2;
  scan.angle_increment_rad = M_PI / 360;
  scan.range_max_m = 30.0f;
  for (int i = 0; i <= 360; ++i) {
    const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
    const double s = std::sin(a), c = std::cos(a);
    double range = 30.0;
    if (s > 1e-9) range = left_m / s;
    if (s < -1e-9) {
      range = right_m / s;
      const double x = range * c;
      if (x >= gap_from && x < gap_to) range = 30.0;
    }
    scan.ranges_m.push_back(static_cast<float>(std::min(range, 30.0)));
  }
  return scan;
}

}  // namespace

TEST_CASE("wall centring: offset left of the centre line and the width") {
  const auto c = MeasureWallCentring(CorridorScan(1.5, -2.5), MountPose{}, WallCentringParams{});
  REQUIRE(c.has_value());
  CHECK(c->offset_m == Approx(0.5).margin(1e-6));  // walls at +1.5 and -2.5: centre at -0.5
  CHECK(c->width_m == Approx(4.0).margin(1e-6));
  CHECK(c->corridor_yaw_rad == Approx(0.0).margin(1e-6));
  CHECK_FALSE(c->one_sided);
  // Left of centre: reversing, the curvature is negative (the rear swings right).
  CHECK(ReverseCentringCurvature(*c, WallCentringParams{}) == Approx(-0.5));
}

TEST_CASE("wall centring: a gap in one wall needs the width hint") {
  // The right wall missing from 0 to 5 m: no right line at all.
  const LaserScan gap = CorridorScan(2.0, -2.0, 0.0, 5.0);
  CHECK_FALSE(MeasureWallCentring(gap, MountPose{}, WallCentringParams{}).has_value());
  const auto c = MeasureWallCentring(gap, MountPose{}, WallCentringParams{}, 4.0);
  REQUIRE(c.has_value());
  CHECK(c->one_sided);
  CHECK(c->offset_m == Approx(0.0).margin(1e-6));
}

TEST_CASE("wall centring: reversing with the law brings the vehicle onto the centre line") {
  // Integrate: corridor along x with walls at y = +-2 in the world; the vehicle reverses
  // (toward -x) from y = 0.8 at yaw 0.
  double x = 0.0, y = 0.8, yaw = 0.0;
  const WallCentringParams params;
  for (int i = 0; i < 400; ++i) {
    // Walls in the base frame: y_base of a wall at world Y is (Y - y) / cos(yaw) at x_base 0,
    // and the lines slope by -tan(yaw).
    WallCentring c;
    c.offset_m = y;
    c.corridor_yaw_rad = -yaw;
    const double curvature = ReverseCentringCurvature(c, params);
    const double ds = -0.3 * 0.05;  // 0.3 m/s backwards, 50 ms
    yaw += ds * curvature;
    x += ds * std::cos(yaw);
    y += ds * std::sin(yaw);
  }
  CHECK(x < -5.0);
  CHECK(std::abs(y) < 0.05);
  CHECK(std::abs(yaw) < 0.05);
}

TEST_CASE("wall centring: driving forwards with the law brings the vehicle onto the centre line") {
  // The narrow-passage steering of explore: walls at y = +-0.75, the vehicle 0.1 m left of
  // the centre and 0.05 rad toward the left wall; 0.3 m/s forwards, 50 ms steps.
  double x = 0.0, y = 0.1, yaw = 0.05;
  const WallCentringParams params;
  for (int i = 0; i < 400; ++i) {
    WallCentring c;
    c.offset_m = y;
    c.corridor_yaw_rad = -yaw;
    const double curvature = ForwardCentringCurvature(c, params);
    if (i == 0) CHECK(curvature < 0.0);  // left of the line and heading left: turn right
    const double ds = 0.3 * 0.05;
    yaw += ds * curvature;
    x += ds * std::cos(yaw);
    y += ds * std::sin(yaw);
    CHECK(std::abs(y) < 0.15);  // never reaches the 0.15 m a side of a 1.2 m vehicle
  }
  CHECK(x > 5.0);
  CHECK(std::abs(y) < 0.01);
  CHECK(std::abs(yaw) < 0.01);
}

namespace adit {
namespace {

TEST_CASE("Reversing onto a line beside the centre: the offset recorded on the way in") {
  // As above, but the target is 0.4 m left of the centre (beside a rail, say).
  double y = -0.3, yaw = 0.0;
  const WallCentringParams params;
  for (int i = 0; i < 400; ++i) {
    WallCentring c;
    c.offset_m = y;
    c.corridor_yaw_rad = -yaw;
    const double ds = -0.3 * 0.05;
    yaw += ds * ReverseCentringCurvature(c, params, 0.4);
    y += ds * std::sin(yaw);
  }
  CHECK(y == Approx(0.4).margin(0.05));
  WallCentring on_line;
  on_line.offset_m = 0.4;
  CHECK(ReverseCentringCurvature(on_line, params, 0.4) == 0.0);
}

}  // namespace
}  // namespace adit
