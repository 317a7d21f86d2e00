// Wall centring: offset and direction from the side walls, one-sided with a width hint,
// nothing from one wall alone, and the reversing curvature's sign.
#include <catch2/catch.hpp>
#include <cmath>

#include "control/wall_centring.h"
#include "support/segment_scan.h"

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

// Step 6: a narrow passage ahead, measured by a 1-degree laser (the simulator's) from the
// wide drift before its mouth.
namespace {

using testing::Segment;

// The mouth of narrow_passage: a 4 m drift (walls y = +-2) up to x = 21, the faces at x = 21
// out to the drift's walls, and a passage `width_m` wide centred on y = 0 beyond it.
std::vector<Segment> MouthWorld(double width_m) {
  const double h = 0.5 * width_m;
  return {{-10, 2, 21, 2}, {-10, -2, 21, -2}, {21, h, 21, 2}, {21, -h, 21, -2}, {21, h, 40, h}, {21, -h, 40, -h}};
}

// The simulator's front laser: 1 m ahead of the base, 181 beams over 180 deg.
const MountPose kFront{1.0, 0.0, 0.5, 0.0, 0.0, 0.0};

// A scan of `world` by kFront, the vehicle at T_world_base.
LaserScan ScanOf(const std::vector<Segment>& world, const Pose2& T_world_base) {
  return testing::ScanOfSegments(world, T_world_base, kFront, 30.0f);
}

}  // namespace

TEST_CASE("narrow passage: its centre line from the walls beyond the mouth, not the faces beside it") {
  const WallCentringParams params;
  // 0.1 m right of the passage's axis, heading 0.05 rad to the left, 3 m before the mouth.
  const LaserScan scan = ScanOf(MouthWorld(1.5), Pose2{18.0, -0.1, 0.05});
  // The walls beside the vehicle are the 4 m drift's: step 5 does not see a narrow passage.
  const auto beside = MeasureWallCentring(scan, kFront, params);
  CHECK((!beside || beside->width_m > params.narrow_width_m_max));
  const auto ahead = MeasureNarrowPassage(scan, kFront, params, 1.2);
  REQUIRE(ahead.has_value());
  CHECK(ahead->offset_m == Approx(-0.1 / std::cos(0.05)).margin(0.01));  // the vehicle is right of the line
  CHECK(ahead->corridor_yaw_rad == Approx(-0.05).margin(0.005));
  CHECK(ahead->width_m == Approx(1.5).margin(0.01));
}

TEST_CASE("narrow passage: none in a wide drift, a passage narrower than the vehicle or a face") {
  const WallCentringParams params;
  const Pose2 vehicle{18.0, 0.0, 0.0};
  CHECK_FALSE(MeasureNarrowPassage(ScanOf(MouthWorld(4.0), vehicle), kFront, params, 1.2).has_value());
  CHECK_FALSE(MeasureNarrowPassage(ScanOf(MouthWorld(1.0), vehicle), kFront, params, 1.2).has_value());
  const std::vector<Segment> dead_end{{-10, 2, 21, 2}, {-10, -2, 21, -2}, {21, -2, 21, 2}};
  CHECK_FALSE(MeasureNarrowPassage(ScanOf(dead_end, vehicle), kFront, params, 1.2).has_value());
  // Wider than narrow_width_m_max: the walls beside steer in such a drift, or the plan does.
  CHECK_FALSE(MeasureNarrowPassage(ScanOf(MouthWorld(2.0), vehicle), kFront, params, 1.2).has_value());
}

TEST_CASE("narrow passage: the law lines the vehicle up on the axis before the mouth") {
  // The front bumper (1 m ahead of the base) 3 m before the mouth, 0.12 m right of the axis
  // heading 0.04 rad further right (narrow_passage seed 18 came within 0.5 m of the mouth
  // so); 0.3 m/s, 50 ms steps, a scan each step, until the bumper reaches the mouth (x = 20).
  const WallCentringParams params;
  for (const bool steer : {true, false}) {
    double x = 17.0, y = -0.12, yaw = -0.04;
    while (x < 20.0) {
      double curvature = 0.0;
      if (steer) {
        const auto ahead = MeasureNarrowPassage(ScanOf(MouthWorld(1.5), Pose2{x, y, yaw}), kFront, params, 1.2);
        if (ahead) curvature = ForwardCentringCurvature(*ahead, params);
      }
      const double ds = 0.3 * 0.05;
      yaw += ds * curvature;
      x += ds * std::cos(yaw);
      y += ds * std::sin(yaw);
    }
    INFO("steering by the walls ahead: " << steer << ", y " << y << ", yaw " << yaw);
    // 0.15 m a side for a 1.2 m vehicle: the corner at 1 m ahead stays clear only with both small.
    const bool lined_up = std::abs(y) < 0.04 && std::abs(yaw) < 0.03;
    CHECK(lined_up == steer);
  }
}

TEST_CASE("narrow passage: only a path into the passage lets its walls steer") {
  const WallCentringParams params;
  const Pose2 T_odom_base{18.0, -0.1, 0.0};
  const auto passage = MeasureNarrowPassage(ScanOf(MouthWorld(1.5), T_odom_base), kFront, params, 1.2);
  REQUIRE(passage.has_value());
  std::vector<Point2> straight, away, short_path;
  for (double x = 18.0; x <= 23.0; x += 0.3) straight.push_back({x, -0.05});
  for (double x = 18.0; x <= 23.0; x += 0.3) away.push_back({x, x < 19.5 ? -0.1 : -0.1 + (x - 19.5)});  // turns left
  for (double x = 18.0; x <= 19.2; x += 0.3) short_path.push_back({x, -0.1});  // ends before the window
  CHECK(PathEntersPassage(straight, T_odom_base, *passage));
  CHECK_FALSE(PathEntersPassage(away, T_odom_base, *passage));
  CHECK_FALSE(PathEntersPassage(short_path, T_odom_base, *passage));
}

TEST_CASE("narrow passage: near the exit its walls beside the vehicle, and a path that turns after it") {
  // The passage (walls y = +-0.75) opens into a 4 m drift at x = 29; the base at 27.2, its
  // front laser at 28.2: step 5's window (to 4 m ahead of the base) takes in the wide drift.
  const std::vector<Segment> exit{{0, 0.75, 29, 0.75}, {0, -0.75, 29, -0.75}, {29, 0.75, 29, 2},
                                  {29, -0.75, 29, -2}, {29, 2, 60, 2},       {29, -2, 60, -2}};
  const WallCentringParams params;
  const Pose2 T_odom_base{27.2, 0.03, 0.0};
  const LaserScan scan = ScanOf(exit, T_odom_base);
  const auto beside = MeasureWallCentring(scan, kFront, params);
  CHECK((!beside || beside->width_m > params.narrow_width_m_max));
  const auto passage = MeasureNarrowPassage(scan, kFront, params, 1.2);
  REQUIRE(passage.has_value());
  CHECK(passage->offset_m == Approx(0.03).margin(0.01));
  CHECK(passage->width_m == Approx(1.5).margin(0.01));
  CHECK(passage->along_to_m <= 29.0 - 27.2 + 0.05);
  // A path on the axis that turns right into a lane of the wide drift after the exit.
  std::vector<Point2> path;
  for (double x = 27.2; x <= 32.0; x += 0.3) path.push_back({x, x < 29.5 ? 0.0 : -0.8 * (x - 29.5)});
  CHECK(PathEntersPassage(path, T_odom_base, *passage));
}
