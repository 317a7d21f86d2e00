// Tests of the retract route follower (control/route_follower.h): breadcrumb spacing and
// the memory bound on hand-computed routes, the reversing pure-pursuit command on a
// straight route, on a left arc (where the exact answer is the arc's own curvature) and
// on a hand-placed target, and a closed-loop run that reaches the start.
#include <catch2/catch.hpp>

#include <cmath>

#include "control/route_follower.h"

namespace adit {
namespace {

std::vector<double> Xs(const Route& route) {
  std::vector<double> xs;
  for (const Point2& p : route.breadcrumbs) xs.push_back(p.x_m);
  return xs;
}

// A recorder fed poses along +x every 0.125 m (binary-exact) from 0 to `to_m`.
RouteRecorder Straight(double to_m, const RouteParams& params) {
  RouteRecorder recorder;
  for (double x = 0.0; x <= to_m; x += 0.125) recorder.Observe(Pose2{x, 0.0, 0.0}, params);
  return recorder;
}

TEST_CASE("Breadcrumbs every breadcrumb_spacing_m, the first pose is the start") {
  const RouteRecorder recorder = Straight(2.0, RouteParams{});
  CHECK(Xs(recorder.route()) == std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0});
  CHECK(recorder.route().spacing_m == 0.5);
}

TEST_CASE("The route is bounded: at breadcrumbs_max every second crumb goes, the start stays") {
  RouteParams params;
  params.breadcrumbs_max = 8;
  const RouteRecorder recorder = Straight(10.0, params);
  // 0 .. 3.5 fills 8 crumbs; at 4 thin to 0 1 2 3 (spacing 1) and add 4; at 7 full again;
  // at 8 thin to 0 2 4 6 (spacing 2) and add 8; then 10.
  CHECK(Xs(recorder.route()) == std::vector<double>{0.0, 2.0, 4.0, 6.0, 8.0, 10.0});
  CHECK(recorder.route().spacing_m == 2.0);
}

TEST_CASE("A straight route reversed: zero curvature, negative speed") {
  Route route = Straight(10.0, RouteParams{}).route();
  const RouteFollowResult result =
      FollowRouteBackwards(&route, Pose2{10.0, 0.0, 0.0}, VehicleParams{}, RouteParams{});
  // 10, 9.5 and 9 are nearer than the 1.5 m lookahead and are consumed; 8.5 is the target.
  CHECK(result.breadcrumbs_left == 18);
  CHECK(result.target_base.x_m == Approx(-1.5));
  CHECK(result.command.curvature_inv_m == 0.0);
  CHECK(result.command.speed_mps == Approx(-0.3));
  CHECK_FALSE(result.command.stop);
  CHECK_FALSE(result.start_reached);
}

TEST_CASE("A hand-placed target behind and to the left: curvature 2 y / |p|^2 > 0") {
  Route route;
  route.breadcrumbs = {{-6.0, 2.0}, {-2.0, 1.0}};
  const RouteFollowResult result =
      FollowRouteBackwards(&route, Pose2{}, VehicleParams{}, RouteParams{});
  CHECK(result.command.curvature_inv_m == Approx(2.0 * 1.0 / 5.0));
  CHECK(result.command.speed_mps == Approx(-0.3 / 1.4));
}

TEST_CASE("A route that bent left is retraced backwards on the same circle: curvature +1/R") {
  // Forwards on a left arc of radius 2 m: pose(s) = (2 sin(s/2), 2 (1 - cos(s/2)), s/2).
  RouteRecorder recorder;
  auto on_arc = [](double s) {
    return Pose2{2.0 * std::sin(s / 2.0), 2.0 * (1.0 - std::cos(s / 2.0)), s / 2.0};
  };
  for (int i = 0; i <= 60; ++i) recorder.Observe(on_arc(0.05 * i), RouteParams{});
  Route route = recorder.route();
  const RouteFollowResult result =
      FollowRouteBackwards(&route, on_arc(3.0), VehicleParams{}, RouteParams{});
  // Every chord of the circle through the vehicle and tangent to its heading has 2y/L^2 = 1/R.
  CHECK(result.command.curvature_inv_m == Approx(0.5).epsilon(1e-9));
  CHECK(result.target_base.x_m < 0.0);
  CHECK(result.target_base.y_m > 0.0);
  CHECK(result.command.speed_mps == Approx(-0.3 / 1.5));
}

TEST_CASE("Closed loop: reversing along a bent route reaches the start and stops") {
  RouteRecorder recorder;
  for (int i = 0; i <= 80; ++i) recorder.Observe(Pose2{0.125 * i, 0.0, 0.0}, RouteParams{});
  for (int i = 1; i <= 40; ++i) {  // then a quarter turn left of radius 2.5 m
    const double a = 1.5707963267948966 * i / 40.0;
    recorder.Observe(Pose2{10.0 + 2.5 * std::sin(a), 2.5 * (1.0 - std::cos(a)), a},
                     RouteParams{});
  }
  Route route = recorder.route();
  Pose2 pose{12.5, 2.5, 1.5707963267948966};
  const VehicleParams vehicle;
  RouteFollowResult result;
  int steps = 0;
  for (; steps < 2000; ++steps) {  // 0.1 s steps: ~17 m at >= 0.2 m/s takes < 900 steps
    result = FollowRouteBackwards(&route, pose, vehicle, RouteParams{});
    if (result.start_reached) break;
    const double ds_m = result.command.speed_mps * 0.1;
    pose.x_m += ds_m * std::cos(pose.yaw_rad);
    pose.y_m += ds_m * std::sin(pose.yaw_rad);
    pose.yaw_rad += ds_m * result.command.curvature_inv_m;
  }
  CHECK(result.start_reached);
  CHECK(steps < 2000);
  CHECK(result.command.stop);
  CHECK(result.command.speed_mps == 0.0);
  CHECK(route.breadcrumbs.size() == 1);
  CHECK(std::hypot(pose.x_m, pose.y_m) <= 0.5);
  CHECK(std::abs(pose.y_m) < 0.2);  // it came back along the straight, not across the bend
}

TEST_CASE("A breadcrumb ahead of the vehicle is passed, even beyond the lookahead") {
  Route route;
  route.breadcrumbs = {{-6.0, 0.0}, {-3.0, 0.0}, {2.0, 0.0}};  // (2, 0) lies behind the reversal
  const RouteFollowResult result =
      FollowRouteBackwards(&route, Pose2{}, VehicleParams{}, RouteParams{});
  CHECK(result.breadcrumbs_left == 2);
  CHECK(result.target_base.x_m == -3.0);
}

TEST_CASE("The start counts as reached once passed; no route means stop") {
  Route passed;
  passed.breadcrumbs = {{0.0, 0.0}};
  const RouteFollowResult result =
      FollowRouteBackwards(&passed, Pose2{-1.0, 0.0, 0.0}, VehicleParams{}, RouteParams{});
  CHECK(result.start_reached);
  CHECK(result.reason == "start reached: 1.00 m away");
  Route empty;
  const RouteFollowResult none = FollowRouteBackwards(&empty, Pose2{}, VehicleParams{}, RouteParams{});
  CHECK_FALSE(none.start_reached);
  CHECK(none.command.stop);
  CHECK(none.reason == "no route recorded");
}

TEST_CASE("RouteParams::IsValid") {
  RouteParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.breadcrumbs_max = 3;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "route.breadcrumbs_max must be in [4, 1e7]");
}

}  // namespace
}  // namespace adit

namespace adit {
namespace {

TEST_CASE("Each breadcrumb keeps its wall offset, through thinning, and the retract is told it") {
  RouteParams params;
  params.breadcrumbs_max = 8;
  RouteRecorder recorder;
  // The offset is x / 10 at every pose: crumb x keeps x / 10 (NaN at 2.5, "not measured").
  for (double x = 0.0; x <= 10.0; x += 0.125) {
    recorder.Observe(Pose2{x, 0.0, 0.0}, params, x == 2.5 ? std::nan("") : x / 10.0);
  }
  const Route& route = recorder.route();
  REQUIRE(Xs(route) == std::vector<double>{0.0, 2.0, 4.0, 6.0, 8.0, 10.0});
  REQUIRE(route.wall_offset_m.size() == route.breadcrumbs.size());
  for (std::size_t i = 0; i < route.breadcrumbs.size(); ++i) {
    CHECK(route.wall_offset_m[i] == route.breadcrumbs[i].x_m / 10.0);
  }
  CHECK(recorder.WouldRecord(Pose2{12.0, 0.0, 0.0}));
  CHECK_FALSE(recorder.WouldRecord(Pose2{11.0, 0.0, 0.0}));
  // Reversing from x = 10: the crumbs within the lookahead go; the one steered to is 8.
  Route copy = route;
  const RouteFollowResult follow = FollowRouteBackwards(&copy, Pose2{10.0, 0.0, 0.0}, VehicleParams{}, params);
  CHECK(follow.target_base.x_m == Approx(-2.0));
  CHECK(follow.target_wall_offset_m == Approx(0.8));
  CHECK(copy.wall_offset_m.size() == copy.breadcrumbs.size());
}

TEST_CASE("A route without offsets (built by hand) retraces none") {
  Route route;
  route.breadcrumbs = {{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}, {3.0, 0.0}};
  route.spacing_m = 1.0;
  const RouteFollowResult follow = FollowRouteBackwards(&route, Pose2{3.0, 0.0, 0.0}, VehicleParams{}, RouteParams{});
  CHECK(std::isnan(follow.target_wall_offset_m));
  CHECK(route.wall_offset_m.size() == route.breadcrumbs.size());
}

}  // namespace
}  // namespace adit
