// Homing (core/start_homing.h): the route's point at the odometer's distance, the hand-over
// only when odometry is off the route, and matches to the start's scans that are accepted
// where the face behind the start is in view and refused in a featureless drift.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/start_homing.h"
#include "support/segment_scan.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

using testing::Segment;

// A drift 4.5 m wide along +x, with its end face at x = face_x_m (mathies: the portal's face
// 5 m behind the start), and a cross-cut opening northwards at x = 100.
std::vector<Segment> Drift(double face_x_m) {
  return {{face_x_m, 2.25, 98, 2.25},  {102, 2.25, 400, 2.25}, {face_x_m, -2.25, 400, -2.25},
          {face_x_m, -2.25, face_x_m, 2.25}, {98, 2.25, 98, 20},   {102, 2.25, 102, 20}};
}

// The simulator's lasers: front 1 m ahead facing forwards, rear 1 m behind facing back;
// 181 beams over 180 deg out to 80 m.
const MountPose kFront{1.0, 0.0, 0.5, 0.0, 0.0, 0.0};
const MountPose kRear{-1.0, 0.0, 0.5, 0.0, 0.0, kPi};

// The laser's returns in the base frame, the vehicle at T_world_base.
PointCloud2 ScanOf(const std::vector<Segment>& world, const Pose2& T_world_base, const MountPose& mount) {
  return ScanToPointCloud(testing::ScanOfSegments(world, T_world_base, mount), mount);
}

// Breadcrumbs every 0.5 m from the origin along +x to x_end_m.
Route StraightRoute(double x_end_m) {
  Route route;
  for (double x = 0.0; x <= x_end_m + 1e-9; x += 0.5) route.breadcrumbs.push_back({x, 0.0});
  route.spacing_m = 0.5;
  return route;
}

bool HasEvent(const std::vector<Event>& events, const std::string& name) {
  return std::any_of(events.begin(), events.end(), [&](const Event& e) { return e.name == name; });
}

// Homing with the start's scans of `world` taken at the origin, in retract from the end of a
// 40 m straight route (odometer 40).
StartHoming HomedAtOrigin(const std::vector<Segment>& world) {
  StartHoming homing{HomingParams{}};
  const Pose2 start{0.0, 0.0, 0.0};
  homing.ObserveStart(ScanOf(world, start, kFront), false, start, 0.0);
  homing.ObserveStart(ScanOf(world, start, kRear), true, start, 0.0);
  homing.BeginRetract(StraightRoute(40.0), Pose2{40.0, 0.0, 0.0}, 40.0);
  return homing;
}

}  // namespace

TEST_CASE("homing: the route's point at the odometer's distance back from the retract's start") {
  StartHoming homing{HomingParams{}};
  // An L-shaped route: 20 m east, then 10 m north; the retract starts at its end, odometer 30.
  Route route = StraightRoute(20.0);
  for (double y = 0.5; y <= 10.0 + 1e-9; y += 0.5) route.breadcrumbs.push_back({20.0, y});
  homing.BeginRetract(route, Pose2{20.0, 10.0, kPi / 2}, 30.0);
  const Pose2 odometry{55.0, -7.0, 1.0};  // any pose: the route's point does not use it
  const Pose2 a = homing.RoutePose(odometry, 34.0);  // 4 m back: on the northern leg
  CHECK(a.x_m == Approx(20.0).margin(1e-9));
  CHECK(a.y_m == Approx(6.0).margin(1e-9));
  CHECK(a.yaw_rad == Approx(kPi / 2).margin(1e-9));
  const Pose2 b = homing.RoutePose(odometry, 42.5);  // 12.5 m back: 7.5 m along the eastern leg
  CHECK(b.x_m == Approx(17.5).margin(1e-9));
  CHECK(b.y_m == Approx(0.0).margin(1e-9));
  CHECK(b.yaw_rad == Approx(0.0).margin(1e-9));
  CHECK(homing.FromStartM(odometry, 42.5) == Approx(17.5).margin(1e-9));
  const Pose2 c = homing.RoutePose(odometry, 100.0);  // past the start: the start
  CHECK(c.x_m == Approx(0.0).margin(1e-9));
  CHECK(homing.FromStartM(odometry, 100.0) == 0.0);
}

TEST_CASE("homing: breadcrumbs the vehicle backed away from are not the route back") {
  // It laid breadcrumbs to x = 20, then backed up to 18.5 (a back-up before a narrow mouth):
  // the route back starts at 18.5, heading along +x -- not back towards the crumbs at 20
  // (a route ending 18.5 <- 20 turned the route's heading by pi, and the retract ended at once).
  StartHoming homing{HomingParams{}};
  const Pose2 pose{18.5, 0.0, 0.02};
  homing.BeginRetract(StraightRoute(20.0), pose, 21.5);
  CHECK(homing.FromStartM(pose, 21.5) == Approx(18.5).margin(1e-9));
  const Pose2 on_route = homing.RoutePose(pose, 21.5);
  CHECK(on_route.x_m == Approx(18.5).margin(1e-9));
  CHECK(on_route.yaw_rad == Approx(0.0).margin(1e-9));
}

TEST_CASE("homing: the route's heading is the vehicle's way along it, forwards or backwards") {
  StartHoming homing{HomingParams{}};
  homing.BeginRetract(StraightRoute(20.0), Pose2{20.0, 0.0, 0.0}, 20.0);
  // Odometry says the vehicle faces -x (it drove this stretch backwards): the route's point
  // faces -x too, not +x.
  const Pose2 turned = homing.RoutePose(Pose2{10.0, 0.0, 3.0}, 30.0);
  CHECK(std::abs(WrapAngle(turned.yaw_rad - M_PI)) < 1e-9);
  const Pose2 straight = homing.RoutePose(Pose2{10.0, 0.0, 0.3}, 30.0);
  CHECK(straight.yaw_rad == Approx(0.0).margin(1e-9));
}

TEST_CASE("homing: due within radius_m of the start along the route, then once per every_m") {
  StartHoming homing{HomingParams{}};
  const Pose2 pose{40.0, 0.0, 0.0};
  CHECK_FALSE(homing.Due(pose, 0.0));  // no retract yet
  homing.BeginRetract(StraightRoute(40.0), pose, 40.0);
  CHECK_FALSE(homing.Due(pose, 54.0));  // 26 m from the start
  REQUIRE(homing.Due(pose, 55.0));      // 25 m
  homing.Update({}, {}, Pose2{15.0, 0.0, 0.0}, 55.0);
  CHECK_FALSE(homing.Due(Pose2{14.5, 0.0, 0.0}, 55.5));
  CHECK(homing.Due(Pose2{14.0, 0.0, 0.0}, 56.0));
}

TEST_CASE("homing: odometry on the route keeps its pose; odometry turned off it is replaced") {
  const std::vector<Segment> world = Drift(-5.0);
  SECTION("on the route") {
    StartHoming homing{HomingParams{}};
    homing.BeginRetract(StraightRoute(40.0), Pose2{40.0, 0.0, 0.0}, 40.0);
    const Pose2 odometry{25.3, 0.2, 0.03};  // 15 m back by the odometer: 25 m from the start; 0.36 m off
    const std::vector<Event> events = homing.Update({}, {}, odometry, 55.0);
    CHECK(events.empty());
    CHECK_FALSE(homing.corrected());
    const Pose2 pose = homing.Correct(odometry);
    CHECK(pose.x_m == odometry.x_m);
    CHECK(pose.yaw_rad == odometry.yaw_rad);
  }
  SECTION("turned off it (mathies seed 98: 39 m to the side, 0.22 rad)") {
    StartHoming homing{HomingParams{}};
    homing.BeginRetract(StraightRoute(40.0), Pose2{40.0, 0.0, 0.0}, 40.0);
    const Pose2 odometry{20.0, 39.0, -0.22};
    const std::vector<Event> events = homing.Update({}, {}, odometry, 55.0);
    CHECK(HasEvent(events, "homing"));
    REQUIRE(homing.corrected());
    const Pose2 pose = homing.Correct(odometry);
    CHECK(pose.x_m == Approx(25.0).margin(1e-9));
    CHECK(pose.y_m == Approx(0.0).margin(1e-9));
    CHECK(pose.yaw_rad == Approx(0.0).margin(1e-9));
    // Odometry's own increments go on from there, turned into the route's frame: 2 m more
    // backwards along odometry's heading is 2 m towards the start.
    const Pose2 later = homing.Correct(odometry * Pose2{-2.0, 0.0, 0.0});
    CHECK(later.x_m == Approx(23.0).margin(1e-9));
    CHECK(later.y_m == Approx(0.0).margin(1e-9));
  }
}

TEST_CASE("homing: a match where the face behind the start is in view moves the pose onto the truth") {
  const std::vector<Segment> world = Drift(-5.0);
  StartHoming homing = HomedAtOrigin(world);
  // The truth is 6 m from the start, 0.2 m left, heading 0.04 rad; odometry (on the route, so
  // no hand-over) thinks 7.5 m, on the axis, heading 0.
  const Pose2 truth{6.0, 0.2, 0.04};
  const Pose2 odometry{7.5, 0.0, 0.0};
  const std::vector<Event> events =
      homing.Update(ScanOf(world, truth, kFront), ScanOf(world, truth, kRear), odometry, 72.5);
  REQUIRE(HasEvent(events, "homing"));
  REQUIRE(homing.corrected());
  const Pose2 pose = homing.Correct(odometry);
  CHECK(std::hypot(pose.x_m - truth.x_m, pose.y_m - truth.y_m) < 0.05);
  CHECK(std::abs(pose.yaw_rad - truth.yaw_rad) < 0.01);
}

TEST_CASE("homing: the reference's walls are lines, so a match does not slide towards the start") {
  // rails seed 1's real scans (fixtures/homing/rails_seed1_match.txt says how they were
  // taken): the vehicle ~3.6 m from the start, odometry 0.35 m short. On the laser's samples
  // alone the match put it 0.31 m from the start with 75 % of the points fitting: the scans'
  // dense near parts on each other. The right answer is within handover_m, so the pose stays.
  std::ifstream in(std::string(ADIT_SOURCE_DIR) + "/fixtures/homing/rails_seed1_match.txt");
  REQUIRE(in.good());
  PointCloud2 start_front, start_rear, front, rear;
  Pose2 odometry;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string tag;
    fields >> tag;
    double x = 0.0, y = 0.0;
    if (tag == "#") {
      std::string kind;
      fields >> kind;
      if (kind == "match") fields >> tag >> odometry.x_m >> odometry.y_m >> odometry.yaw_rad;
      continue;
    }
    fields >> x >> y;
    PointCloud2* cloud = tag == "start_front" ? &start_front : tag == "start_rear" ? &start_rear : tag == "front" ? &front : &rear;
    cloud->points_m.emplace_back(x, y);
  }
  REQUIRE(start_front.size() > 150);
  REQUIRE(rear.size() > 150);
  StartHoming homing{HomingParams{}};
  homing.ObserveStart(start_rear, true, Pose2{}, 0.0);
  homing.ObserveStart(start_front, false, Pose2{}, 0.0);
  homing.BeginRetract(StraightRoute(60.0), Pose2{60.0, 0.0, 0.0}, 60.0);
  const double odometer_m = 60.0 + (60.0 - odometry.x_m);  // the route's point is odometry's
  const std::vector<Event> events = homing.Update(front, rear, odometry, odometer_m);
  CHECK(HasEvent(events, "homing"));  // accepted
  CHECK(homing.Correct(odometry).x_m > 3.0);
}

TEST_CASE("homing: in a featureless stretch the match is refused and the pose stays") {
  // The start 200 m along a 400 m drift: both end faces and the cross-cut beyond 80 m.
  std::vector<Segment> world = {{-100, 2.25, 500, 2.25}, {-100, -2.25, 500, -2.25}};
  StartHoming homing = HomedAtOrigin(world);
  const Pose2 truth{6.0, 0.2, 0.04};
  const Pose2 odometry{7.5, 0.0, 0.0};
  const std::vector<Event> events =
      homing.Update(ScanOf(world, truth, kFront), ScanOf(world, truth, kRear), odometry, 72.5);
  CHECK(HasEvent(events, "homing_failed"));
  CHECK_FALSE(homing.corrected());
  CHECK(homing.Correct(odometry).x_m == odometry.x_m);
}

TEST_CASE("homing: only the first scans at the start make the reference") {
  const std::vector<Segment> world = Drift(-5.0);
  StartHoming homing{HomingParams{}};
  const Pose2 start{0.0, 0.0, 0.0};
  homing.ObserveStart(ScanOf(world, start, kFront), false, start, 0.0);
  // A second front scan, or one after moving off, changes nothing: a reference from 30 m in
  // would make the match put the vehicle 30 m off.
  homing.ObserveStart(ScanOf(world, Pose2{30.0, 0.0, 0.0}, kFront), false, Pose2{30.0, 0.0, 0.0}, 0.0);
  homing.ObserveStart(ScanOf(world, Pose2{30.0, 0.0, 0.0}, kRear), true, Pose2{30.0, 0.0, 0.0}, 30.0);
  homing.ObserveStart(ScanOf(world, start, kRear), true, start, 0.0);
  homing.BeginRetract(StraightRoute(40.0), Pose2{40.0, 0.0, 0.0}, 40.0);
  const Pose2 truth{3.0, 0.0, 0.0};
  const std::vector<Event> events =
      homing.Update(ScanOf(world, truth, kFront), ScanOf(world, truth, kRear), Pose2{4.5, 0.0, 0.0}, 75.5);
  CHECK(HasEvent(events, "homing"));
  REQUIRE(homing.corrected());
  CHECK(homing.Correct(Pose2{4.5, 0.0, 0.0}).x_m == Approx(3.0).margin(0.05));
}

TEST_CASE("homing: params out of range are refused with the field's name") {
  HomingParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.radius_m = 0.0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("homing.radius_m") != std::string::npos);
  params = HomingParams{};
  params.window_m = 60.0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("homing.window_m") != std::string::npos);
}

}  // namespace adit
