#include "run/route_driver.h"

#include <algorithm>
#include <cmath>

namespace adit::run {
namespace {

// Parameter of the projection of p onto a -> b (unclamped), and the segment's length.
double Project(const Point2& a, const Point2& b, const Point2& p, double* length_m) {
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double l2 = dx * dx + dy * dy;
  *length_m = std::sqrt(l2);
  return l2 > 0.0 ? ((p.x_m - a.x_m) * dx + (p.y_m - a.y_m) * dy) / l2 : 1.0;
}

}  // namespace

Command RouteDriver::Drive(const Pose2& T_world_base) {
  const std::vector<Point2>& route = spec_.route;
  if (done_ || route.size() < 2) {
    done_ = true;
    return Command{};
  }
  const Point2 p{T_world_base.x_m, T_world_base.y_m};
  // 1. Advance past finished segments.
  double length_m = 0.0;
  double s = Project(route[segment_], route[segment_ + 1], p, &length_m);
  while (s >= 1.0 && segment_ + 2 < route.size()) {
    ++segment_;
    s = Project(route[segment_], route[segment_ + 1], p, &length_m);
  }
  // 4. Done near the last waypoint.
  const Point2& last = route.back();
  if (segment_ + 2 == route.size() && std::hypot(last.x_m - p.x_m, last.y_m - p.y_m) <= spec_.goal_tolerance_m) {
    done_ = true;
    return Command{};
  }
  // 2. Walk lookahead_m along the route from the projection.
  double remaining_m = spec_.lookahead_m;
  std::size_t k = segment_;
  double along_m = std::clamp(s, 0.0, 1.0) * length_m;
  Point2 goal = last;
  while (k + 1 < route.size()) {
    const Point2& a = route[k];
    const Point2& b = route[k + 1];
    const double seg_m = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    if (along_m + remaining_m <= seg_m && seg_m > 0.0) {
      const double f = (along_m + remaining_m) / seg_m;
      goal = Point2{a.x_m + f * (b.x_m - a.x_m), a.y_m + f * (b.y_m - a.y_m)};
      break;
    }
    remaining_m -= std::max(0.0, seg_m - along_m);
    along_m = 0.0;
    ++k;
  }
  // 3. Pure pursuit.
  const Point2 local = T_world_base.Inverse() * goal;
  const double alpha = std::atan2(local.y_m, local.x_m);
  Command command;
  command.stop = false;
  command.speed_mps = spec_.speed_mps;
  command.curvature_inv_m = 2.0 * std::sin(alpha) / spec_.lookahead_m;
  return command;
}

}  // namespace adit::run
