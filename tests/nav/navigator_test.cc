// The plan cycle on hand-built sweeps: a clear corridor gives a path to the goal ahead; a
// hanging beam, a wall across, an empty or non-finite sweep give a failure with the reason.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "nav/navigator.h"

using namespace adit;
using adit::terrain::Point3;

namespace {

// A 4 m wide corridor along x from x0 to x1: floor every 5 cm, walls at y = +-2 up to 2.4 m.
std::vector<Point3> Corridor(double x0, double x1) {
  std::vector<Point3> points;
  for (double x = x0; x < x1; x += 0.05) {
    for (double y = -1.975; y < 2.0; y += 0.05) points.push_back({x, y, 0.0});
    for (double z = 0.0; z <= 2.4; z += 0.1) {
      points.push_back({x, -2.0, z});
      points.push_back({x, 2.0, z});
    }
  }
  return points;
}

void AddBeam(std::vector<Point3>* points, double x_m, double z_m) {
  for (double y = -2.0; y <= 2.0; y += 0.02) {
    for (double dx = -0.1; dx <= 0.1; dx += 0.05) points->push_back({x_m + dx, y, z_m});
  }
}

nav::NavPlan Plan(const std::vector<Point3>& sweep, const std::vector<Point3>* previous = nullptr) {
  nav::PlanRequest request;
  request.sweep = &sweep;
  request.previous_sweep = previous;
  request.T_odom_base = Pose2{0.0, 0.0, 0.0};
  request.corridor_yaw_rad = 0.0;
  return nav::PlanAhead(request, nav::NavigatorParams{}, VehicleParams{}, nullptr);
}

}  // namespace

TEST_CASE("navigator: a clear corridor gives a path from the vehicle to about 5 m ahead") {
  // Seen from the vehicle: floor from the blind band on (x >= 1.8), and behind it (previous).
  const std::vector<Point3> sweep = Corridor(1.8, 10.0);
  const std::vector<Point3> previous = Corridor(-6.0, 1.8);
  const nav::NavPlan plan = Plan(sweep, &previous);
  REQUIRE(plan.ok);
  CHECK(plan.path.front().x_m == 0.0);
  CHECK(plan.path.back().x_m == Approx(5.0).margin(0.6));
  CHECK(std::abs(plan.path.back().y_m) < 0.6);
  CHECK(plan.length_m == Approx(5.0).margin(0.7));
}

TEST_CASE("navigator: the first sweep takes the blind band ahead of the bumper as clear; later sweeps do not") {
  const std::vector<Point3> sweep = Corridor(1.8, 10.0);
  CHECK(Plan(sweep).ok);  // no previous sweep: the first of the mission
  // With a previous sweep that saw nothing of the band, the band stays unknown: blocked.
  const std::vector<Point3> previous = Corridor(-6.0, -1.5);
  const nav::NavPlan plan = Plan(sweep, &previous);
  CHECK_FALSE(plan.ok);
}

TEST_CASE("navigator: a beam hanging 0.8 m over the floor 3 m ahead blocks, with the reason") {
  std::vector<Point3> sweep = Corridor(1.8, 10.0);
  const std::vector<Point3> previous = Corridor(-6.0, 1.8);
  AddBeam(&sweep, 3.0, 0.8);
  const nav::NavPlan plan = Plan(sweep, &previous);
  CHECK_FALSE(plan.ok);
  CHECK(plan.why.find("no_goal_reachable") != std::string::npos);
  CHECK(plan.cells_untraversable > 0);
  // The same beam at 1.6 m is above the 1.1 m the vehicle needs: the way is open.
  std::vector<Point3> high = Corridor(1.8, 10.0);
  AddBeam(&high, 3.0, 1.6);
  CHECK(Plan(high, &previous).ok);
}

TEST_CASE("navigator: degenerate sweeps fail with a reason, never as free space") {
  const std::vector<Point3> empty;
  const nav::NavPlan none = Plan(empty);
  CHECK_FALSE(none.ok);
  CHECK(none.why == "the sweep has no points");
  std::vector<Point3> nan_sweep = Corridor(1.8, 10.0);
  nan_sweep[7].z_m = std::numeric_limits<double>::quiet_NaN();
  const nav::NavPlan bad = Plan(nan_sweep);
  CHECK_FALSE(bad.ok);
  CHECK(bad.why.find("point 7") != std::string::npos);
  const std::vector<Point3> far = {{500.0, 0.0, 0.0}};
  CHECK(Plan(far).why.find("no point of the sweep falls inside the map") != std::string::npos);
}

TEST_CASE("navigator: the stand-off keeps the path's end length_margin_m short of a face") {
  // A face across the corridor at x = 4.5: the vehicle's centre may come to 4.5 - 1 - 1 m.
  std::vector<Point3> sweep = Corridor(1.8, 4.5);
  for (double y = -2.0; y <= 2.0; y += 0.05) {
    for (double z = 0.0; z <= 2.4; z += 0.05) sweep.push_back({4.5, y, z});
  }
  const std::vector<Point3> previous = Corridor(-6.0, 1.8);
  const nav::NavPlan plan = Plan(sweep, &previous);
  if (plan.ok) {
    CHECK(plan.path.back().x_m <= 2.5 + 0.15);
  } else {
    CHECK(plan.why.find("no_goal_reachable") != std::string::npos);
  }
}

TEST_CASE("navigator: the previous sweep fills only cells this sweep did not measure") {
  // This sweep sees the corridor from the blind band on; the previous one (odometry turned
  // between them) has a wall 0.5 m inside the true one, across the whole corridor ahead --
  // where this sweep saw floor it is ignored, so the path is still there.
  const std::vector<Point3> sweep = Corridor(1.8, 10.0);
  std::vector<Point3> previous = Corridor(-6.0, 1.8);
  for (double x = 2.0; x < 10.0; x += 0.05) {
    for (double y = -2.0; y <= 2.0; y += 0.05) {
      for (double z = 0.0; z <= 2.0; z += 0.25) previous.push_back({x, y, z});  // a wall of points everywhere ahead
    }
  }
  const nav::NavPlan plan = Plan(sweep, &previous);
  REQUIRE(plan.ok);
  CHECK(plan.path.back().x_m == Approx(5.0).margin(0.6));
  // Where this sweep has nothing (behind the vehicle), the previous sweep's points count.
  const std::vector<Point3> wall_behind_only = Corridor(-6.0, 1.8);
  CHECK(Plan(sweep, &wall_behind_only).ok);
}

TEST_CASE("navigator: a narrow passage 0.05 rad off the odometry axes is planned on a grid laid along it") {
  // A 1.5 m passage (the vehicle is 1.2 m) along yaw 0.05 rad: with the odometry axes the
  // 0.1 m cells of its walls step across the rows every 2 m and only heading bin 0 fits
  // between them; laid along the passage, the grid's rows follow the walls.
  const double yaw = 0.05, c = std::cos(yaw), s = std::sin(yaw);
  auto passage = [&](double u0, double u1) {
    std::vector<Point3> points;
    for (double u = u0; u < u1; u += 0.05) {
      for (double v = -0.725; v < 0.75; v += 0.05) points.push_back({c * u - s * v, s * u + c * v, 0.0});
      for (double z = 0.0; z <= 2.4; z += 0.1) {
        for (double v : {-0.75, 0.75}) points.push_back({c * u - s * v, s * u + c * v, z});
      }
    }
    return points;
  };
  const std::vector<Point3> sweep = passage(1.8, 10.0);
  const std::vector<Point3> previous = passage(-6.0, 1.8);
  nav::PlanRequest request;
  request.sweep = &sweep;
  request.previous_sweep = &previous;
  request.T_odom_base = Pose2{0.0, 0.0, yaw};
  request.corridor_yaw_rad = yaw;
  const nav::NavPlan on_axes = nav::PlanAhead(request, nav::NavigatorParams{}, VehicleParams{}, nullptr);
  request.grid_yaw_rad = yaw;
  const nav::NavPlan along = nav::PlanAhead(request, nav::NavigatorParams{}, VehicleParams{}, nullptr);
  INFO("on the axes: " << on_axes.why << "; along: " << along.why);
  CHECK_FALSE(on_axes.ok);
  REQUIRE(along.ok);
  // The path is in the odometry frame: it starts at the vehicle and stays inside the passage.
  CHECK(along.path.front().x_m == Approx(0.0).margin(1e-12));
  CHECK(along.path.front().y_m == Approx(0.0).margin(1e-12));
  for (const Point2& p : along.path) {
    const double v = -s * p.x_m + c * p.y_m;  // across the passage
    CHECK(std::abs(v) < 0.15);
  }
  CHECK(c * along.path.back().x_m + s * along.path.back().y_m == Approx(5.0).margin(0.6));
}

TEST_CASE("navigator: in a narrow passage the laser measures, a failed plan is made again squeezed") {
  // A 1.4 m passage (the vehicle is 1.2 m): each wall comes out a cell or two thick in the
  // terrain map, so the whole footprint fits nowhere. The laser's measurement of the passage
  // lets the plan use a footprint 0.1 m narrower a side; the roof and the floor still count.
  auto passage = [](double x0, double x1, double half_width_m) {
    std::vector<Point3> points;
    for (double x = x0; x < x1; x += 0.05) {
      for (double y = -half_width_m + 0.025; y < half_width_m; y += 0.05) points.push_back({x, y, 0.0});
      for (double z = 0.0; z <= 2.4; z += 0.1) {
        points.push_back({x, -half_width_m, z});
        points.push_back({x, half_width_m, z});
      }
    }
    return points;
  };
  const std::vector<Point3> sweep = passage(1.8, 10.0, 0.7);
  const std::vector<Point3> previous = passage(-6.0, 1.8, 0.7);
  nav::PlanRequest request;
  request.sweep = &sweep;
  request.previous_sweep = &previous;
  request.T_odom_base = Pose2{0.0, 0.0, 0.0};
  request.corridor_yaw_rad = 0.0;
  const nav::NavPlan whole = nav::PlanAhead(request, nav::NavigatorParams{}, VehicleParams{}, nullptr);
  INFO("whole footprint: " << whole.why);
  CHECK_FALSE(whole.ok);

  request.narrow_width_m = 1.4;
  const nav::NavPlan squeezed = nav::PlanAhead(request, nav::NavigatorParams{}, VehicleParams{}, nullptr);
  INFO("squeezed: " << squeezed.why);
  REQUIRE(squeezed.ok);
  CHECK(squeezed.squeeze_m == 0.1);
  for (const Point2& p : squeezed.path) CHECK(std::abs(p.y_m) < 0.1);
  CHECK(squeezed.path.back().x_m == Approx(5.0).margin(0.6));

  // Narrower than the vehicle plus the squeeze: no retry.
  request.narrow_width_m = 1.3;
  CHECK_FALSE(nav::PlanAhead(request, nav::NavigatorParams{}, VehicleParams{}, nullptr).ok);
  // Off by its parameter.
  request.narrow_width_m = 1.4;
  nav::NavigatorParams off;
  off.squeeze_m = 0.0;
  CHECK_FALSE(nav::PlanAhead(request, off, VehicleParams{}, nullptr).ok);
  // A beam 0.8 m over the floor in the passage still blocks the squeezed plan.
  std::vector<Point3> beam = sweep;
  for (double y = -0.7; y <= 0.7; y += 0.02) {
    for (double dx = -0.1; dx <= 0.1; dx += 0.05) beam.push_back({3.0 + dx, y, 0.8});
  }
  request.sweep = &beam;
  const nav::NavPlan blocked = nav::PlanAhead(request, nav::NavigatorParams{}, VehicleParams{}, nullptr);
  CHECK_FALSE(blocked.ok);
  CHECK(blocked.cells_untraversable > 0);
}

TEST_CASE("navigator: the floor under A*'s start footprint counts as stood on, not only the exact outline") {
  // Stopped 2 m after the last sweep (a laser dropout mid-path), 0.06 rad off a heading bin:
  // neither sweep saw the floor under the rear of the vehicle. A* checks its start at the
  // nearest heading bin and the cell's centre, whose footprint pokes out of the exact outline.
  const std::vector<Point3> sweep = Corridor(1.8, 10.0);
  const std::vector<Point3> previous = Corridor(-0.3, 1.8);
  nav::PlanRequest request;
  request.sweep = &sweep;
  request.previous_sweep = &previous;
  request.corridor_yaw_rad = 0.0;
  for (const double yaw_rad : {0.03, 0.06, 0.09, -0.06, -0.09}) {
    for (const double y_m : {0.0, 0.05, 0.099}) {
      request.T_odom_base = Pose2{0.04, y_m, yaw_rad};
      const nav::NavPlan plan = nav::PlanAhead(request, nav::NavigatorParams{}, VehicleParams{}, nullptr);
      INFO("yaw " << yaw_rad << ", y " << y_m << ": " << plan.why);
      CHECK(plan.ok);
    }
  }
}

namespace {

// Step 6: the vehicle at the origin facing +x backs out towards -x over the sweeps of the
// way in: `newest` where explore stopped, then the older ones (newest first).
nav::NavPlan PlanBack(const std::vector<Point3>& newest, const std::vector<Point3>& previous,
                      const std::vector<const std::vector<Point3>*>& older) {
  nav::PlanRequest request;
  request.sweep = &newest;
  request.previous_sweep = &previous;
  request.older_sweeps = older;
  request.T_odom_base = Pose2{0.0, 0.0, 0.0};
  request.corridor_yaw_rad = M_PI;
  request.reversing = true;
  nav::NavigatorParams params;
  params.length_margin_m = params.retract_length_margin_m;
  return nav::PlanAhead(request, params, VehicleParams{}, nullptr);
}

}  // namespace

TEST_CASE("navigator: the retract plans backwards, facing the way it faced, goal_ahead_m back") {
  const std::vector<Point3> newest = Corridor(1.8, 10.0);
  const std::vector<Point3> previous = Corridor(-8.0, 1.8);
  const nav::NavPlan plan = PlanBack(newest, previous, {});
  REQUIRE(plan.ok);
  CHECK(plan.path.front().x_m == 0.0);
  CHECK(plan.path.back().x_m == Approx(-5.0).margin(0.6));
  CHECK(std::abs(plan.path.back().y_m) < 0.6);
  // Straight back, no turn: a 2 m vehicle cannot turn round in 4 m with its stand-off, and
  // the path never swings out to try.
  for (const Point2& p : plan.path) CHECK(std::abs(p.y_m) < 0.6);
  CHECK(plan.length_m == Approx(5.0).margin(0.7));
  // A wall behind at x = -3 blocks it, with the reason.
  std::vector<Point3> walled = previous;
  for (double y = -2.0; y <= 2.0; y += 0.05) {
    for (double z = 0.0; z <= 2.4; z += 0.05) walled.push_back({-3.0, y, z});
  }
  const nav::NavPlan blocked = PlanBack(newest, walled, {});
  CHECK_FALSE(blocked.ok);
  CHECK_FALSE(blocked.why.empty());
}

TEST_CASE("navigator: older sweeps fill the cells the newer ones did not measure") {
  // The newest sweep sees ahead, the previous one the 3 m behind the vehicle; the ground
  // from 3 m to 10 m back was seen only by the sweep before that.
  const std::vector<Point3> newest = Corridor(1.8, 10.0);
  const std::vector<Point3> previous = Corridor(-3.0, 1.8);
  const std::vector<Point3> older = Corridor(-10.0, -2.5);
  CHECK_FALSE(PlanBack(newest, previous, {}).ok);  // the goal 5 m back lies in unknown cells
  const nav::NavPlan plan = PlanBack(newest, previous, {&older});
  REQUIRE(plan.ok);
  CHECK(plan.path.back().x_m == Approx(-5.0).margin(0.6));
  // An older sweep's points never override a newer sweep's cells: a false wall in it
  // across the ground the previous sweep measured leaves the path.
  std::vector<Point3> older_with_wall = older;
  for (double y = -2.0; y <= 2.0; y += 0.05) {
    for (double z = 0.0; z <= 2.4; z += 0.05) older_with_wall.push_back({-1.0, y, z});
  }
  CHECK(PlanBack(newest, previous, {&older_with_wall}).ok);
}

TEST_CASE("navigator: the retract's stand-off must not exceed explore's") {
  nav::NavigatorParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.retract_length_margin_m = params.length_margin_m + 0.1;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("retract_length_margin_m") != std::string::npos);
}
