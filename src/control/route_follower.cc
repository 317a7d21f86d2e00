#include "control/route_follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/check.h"
#include "control/command_limits.h"
#include "base/reason_text.h"

namespace adit {

bool RouteParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(breadcrumb_spacing_m > 0 && breadcrumb_spacing_m <= 100)) return fail("route.breadcrumb_spacing_m must be in (0, 100]");
  if (!(breadcrumbs_max >= 4 && breadcrumbs_max <= 10'000'000)) return fail("route.breadcrumbs_max must be in [4, 1e7]");
  if (!(lookahead_m > 0 && lookahead_m <= 50)) return fail("route.lookahead_m must be in (0, 50]");
  if (!(retract_speed_mps > 0 && retract_speed_mps <= 5)) return fail("route.retract_speed_mps must be in (0, 5]");
  if (!(turn_slowdown_m >= 0 && turn_slowdown_m <= 100)) return fail("route.turn_slowdown_m must be in [0, 100]");
  if (!(goal_tolerance_m > 0 && goal_tolerance_m <= 50)) return fail("route.goal_tolerance_m must be in (0, 50]");
  return true;
}

namespace {

double Distance(const Point2& a, const Point2& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

// Step 3: keep breadcrumbs 0, 2, 4, ...; the start (index 0) always survives.
void Thin(Route* route) {
  route->wall_offset_m.resize(route->breadcrumbs.size(), std::numeric_limits<double>::quiet_NaN());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < route->breadcrumbs.size(); i += 2) {
    route->breadcrumbs[kept] = route->breadcrumbs[i];
    route->wall_offset_m[kept] = route->wall_offset_m[i];
    ++kept;
  }
  route->breadcrumbs.resize(kept);
  route->wall_offset_m.resize(kept);
  route->spacing_m *= 2.0;
}

}  // namespace

bool RouteRecorder::WouldRecord(const Pose2& T_odom_base) const {
  return route_.breadcrumbs.empty() ||
         Distance(Point2{T_odom_base.x_m, T_odom_base.y_m}, route_.breadcrumbs.back()) >= route_.spacing_m;
}

void RouteRecorder::Observe(const Pose2& T_odom_base, const RouteParams& params, double wall_offset_m) {
  const Point2 here{T_odom_base.x_m, T_odom_base.y_m};
  if (route_.breadcrumbs.empty()) {  // step 1
    route_.spacing_m = params.breadcrumb_spacing_m;
    route_.breadcrumbs.push_back(here);
    route_.wall_offset_m.assign(1, wall_offset_m);
    return;
  }
  if (Distance(here, route_.breadcrumbs.back()) < route_.spacing_m) return;  // step 2
  if (static_cast<std::int64_t>(route_.breadcrumbs.size()) >= params.breadcrumbs_max) {
    Thin(&route_);
    if (Distance(here, route_.breadcrumbs.back()) < route_.spacing_m) return;
  }
  route_.wall_offset_m.resize(route_.breadcrumbs.size(), std::numeric_limits<double>::quiet_NaN());
  route_.breadcrumbs.push_back(here);
  route_.wall_offset_m.push_back(wall_offset_m);
  ADIT_CHECK(static_cast<std::int64_t>(route_.breadcrumbs.size()) <= params.breadcrumbs_max);
}

RouteFollowResult FollowRouteBackwards(Route* route, const Pose2& T_odom_base,
                                       const VehicleParams& vehicle, const RouteParams& params) {
  RouteFollowResult result;  // command: speed 0, stop
  std::vector<Point2>& crumbs = route->breadcrumbs;
  // A route built without offsets (tests, older callers) has none to retrace.
  route->wall_offset_m.resize(crumbs.size(), std::numeric_limits<double>::quiet_NaN());
  if (crumbs.empty()) {
    result.reason = "no route recorded";
    return result;
  }
  const Pose2 T_base_odom = T_odom_base.Inverse();
  Point2 p = T_base_odom * crumbs.back();
  while (crumbs.size() > 1 && (std::hypot(p.x_m, p.y_m) < params.lookahead_m || p.x_m > 0.0)) {
    crumbs.pop_back();  // step 4
    route->wall_offset_m.pop_back();
    p = T_base_odom * crumbs.back();
  }
  result.target_wall_offset_m = route->wall_offset_m.back();
  result.breadcrumbs_left = crumbs.size();
  result.target_base = p;
  const double range_m = std::hypot(p.x_m, p.y_m);
  if (crumbs.size() == 1 && (range_m <= params.goal_tolerance_m || p.x_m >= 0.0)) {  // step 7
    result.start_reached = true;
    result.reason = "start reached: " + Fixed2(range_m) + " m away";
    return result;
  }
  const double curvature_inv_m = 2.0 * p.y_m / (range_m * range_m);  // step 5; range_m > 0
  const double clamped_k = std::min(std::abs(curvature_inv_m), vehicle.curvature_inv_m_max);
  result.command.curvature_inv_m = curvature_inv_m;
  result.command.speed_mps = -params.retract_speed_mps / (1.0 + params.turn_slowdown_m * clamped_k);
  result.command.stop = false;
  result.command = ClampToVehicle(result.command, vehicle);  // step 6
  return result;
}

}  // namespace adit
