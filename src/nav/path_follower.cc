#include "nav/path_follower.h"

#include <algorithm>
#include <cmath>

#include "base/reason_text.h"

namespace adit::nav {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool Positive(double value) { return value > 0.0 && std::isfinite(value); }

// Where the point p projects onto segment a-b: the parameter t (unclamped) and the length.
struct Projection {
  double t = 0.0;
  double length_m = 0.0;
};
Projection Project(const Point2& a, const Point2& b, const Point2& p) {
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double length2 = dx * dx + dy * dy;
  Projection projection;
  projection.length_m = std::sqrt(length2);
  projection.t = length2 > 0.0 ? ((p.x_m - a.x_m) * dx + (p.y_m - a.y_m) * dy) / length2 : 1.0;
  return projection;
}

double DistanceToSegment(const Point2& a, const Point2& b, const Point2& p) {
  const double t = std::clamp(Project(a, b, p).t, 0.0, 1.0);
  return std::hypot(a.x_m + t * (b.x_m - a.x_m) - p.x_m, a.y_m + t * (b.y_m - a.y_m) - p.y_m);
}

Command Stop() { return Command{}; }

}  // namespace

bool PathFollowerParams::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!Positive(kp_per_m2) || !Positive(kd_per_m)) return fail("kp_per_m2 and kd_per_m must be > 0");
  if (!Positive(cruise_speed_mps)) return fail("cruise_speed_mps must be > 0");
  if (!(turn_slowdown_m >= 0.0)) return fail("turn_slowdown_m must be >= 0");
  if (!Positive(end_gain_per_s)) return fail("end_gain_per_s must be > 0");
  if (!(crawl_speed_mps > 0.0 && crawl_speed_mps <= cruise_speed_mps)) return fail("crawl_speed_mps must be in (0, cruise_speed_mps]");
  if (!Positive(end_tolerance_m)) return fail("end_tolerance_m must be > 0");
  if (!(lateral_error_m_max > end_tolerance_m)) return fail("lateral_error_m_max must be > end_tolerance_m");
  return true;
}

PathFollowResult FollowPath(FollowedPath* path, const Pose2& T_frame_base, const VehicleParams& vehicle,
                            const PathFollowerParams& params) {
  PathFollowResult result;
  const std::vector<Point2>& points = path->points;
  if (points.size() < 2) {
    result.done = true;
    result.reason = "no path to follow";
    return result;
  }
  const Point2 position{T_frame_base.x_m, T_frame_base.y_m};
  const std::size_t last = points.size() - 2;  // index of the last segment
  // 1. The nearest segment at or after the current one; ties keep the earlier.
  std::size_t best = std::min(path->segment, last);
  double best_distance_m = DistanceToSegment(points[best], points[best + 1], position);
  for (std::size_t i = best + 1; i <= last; ++i) {
    const double distance_m = DistanceToSegment(points[i], points[i + 1], position);
    if (distance_m < best_distance_m) {
      best = i;
      best_distance_m = distance_m;
    }
  }
  path->segment = best;
  const Point2& a = points[best];
  const Point2& b = points[best + 1];
  const Projection projection = Project(a, b, position);

  // Remaining length: the rest of this segment, then the segments after it.
  double remaining_m = (1.0 - std::clamp(projection.t, 0.0, 1.0)) * projection.length_m;
  for (std::size_t i = best + 1; i <= last; ++i) {
    remaining_m += std::hypot(points[i + 1].x_m - points[i].x_m, points[i + 1].y_m - points[i].y_m);
  }
  result.remaining_m = remaining_m;

  // 2. Errors in the travel direction.
  const double segment_yaw = std::atan2(b.y_m - a.y_m, b.x_m - a.x_m);
  const double travel_yaw = T_frame_base.yaw_rad + (path->backwards ? kPi : 0.0);
  const double ux = std::cos(segment_yaw), uy = std::sin(segment_yaw);
  result.lateral_error_m = -uy * (position.x_m - a.x_m) + ux * (position.y_m - a.y_m);
  result.heading_error_rad = WrapAngle(travel_yaw - segment_yaw);

  // 5. Done or lost.
  const double to_end_m = std::hypot(points.back().x_m - position.x_m, points.back().y_m - position.y_m);
  if (to_end_m <= params.end_tolerance_m || (best == last && projection.t >= 1.0)) {
    result.done = true;
    result.reason = "path end reached, " + Fixed2(to_end_m) + " m from it";
    result.command = Stop();
    return result;
  }
  if (std::abs(result.lateral_error_m) > params.lateral_error_m_max) {
    result.lost = true;
    result.reason = "off the path by " + Fixed2(std::abs(result.lateral_error_m)) + " m > " +
                    Fixed2(params.lateral_error_m_max) + " m";
    result.command = Stop();
    return result;
  }

  // 3. PD in the travel direction, then into a geometric curvature.
  double kappa = -(params.kp_per_m2 * result.lateral_error_m + params.kd_per_m * result.heading_error_rad);
  kappa = std::clamp(kappa, -vehicle.curvature_inv_m_max, vehicle.curvature_inv_m_max);
  // 4. Speed.
  double speed = params.cruise_speed_mps / (1.0 + params.turn_slowdown_m * std::abs(kappa));
  speed = std::min(speed, params.end_gain_per_s * remaining_m + params.crawl_speed_mps);
  speed = std::min(speed, vehicle.speed_mps_max);
  result.command.stop = false;
  result.command.speed_mps = path->backwards ? -speed : speed;
  result.command.curvature_inv_m = path->backwards ? -kappa : kappa;
  return result;
}

}  // namespace adit::nav
