#include "control/wall_centring.h"

#include <cmath>
#include <vector>

#include "control/scan_points.h"

namespace adit {
namespace {

struct Line {
  double a = 0.0;  // y at x = 0
  double b = 0.0;  // dy/dx
};

// Step 2 for one side's points.
std::optional<Line> FitLine(const std::vector<Point2>& points, const WallCentringParams& params) {
  if (static_cast<int>(points.size()) < params.points_min) return std::nullopt;
  const double n = static_cast<double>(points.size());
  double mx = 0.0, my = 0.0;
  for (const Point2& p : points) {
    mx += p.x_m;
    my += p.y_m;
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (const Point2& p : points) {
    sxx += (p.x_m - mx) * (p.x_m - mx);
    sxy += (p.x_m - mx) * (p.y_m - my);
  }
  if (!(sxx > 1e-6)) return std::nullopt;  // all at one x: no direction
  Line line;
  line.b = sxy / sxx;
  line.a = my - line.b * mx;
  double residual2 = 0.0;
  for (const Point2& p : points) {
    const double r = p.y_m - (line.a + line.b * p.x_m);
    residual2 += r * r;
  }
  if (std::sqrt(residual2 / n) > params.residual_m_max || std::abs(line.b) > params.slope_max) return std::nullopt;
  return line;
}

}  // namespace

bool WallCentringParams::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(along_m_max > along_m_min)) return fail("along_m_max must be > along_m_min");
  if (!(side_m_min >= 0.0 && side_m_max > side_m_min)) return fail("need 0 <= side_m_min < side_m_max");
  if (!(points_min >= 3)) return fail("points_min must be >= 3");
  if (!(residual_m_max > 0.0 && slope_max > 0.0)) return fail("residual_m_max and slope_max must be > 0");
  if (!(kp_per_m2 > 0.0 && kd_per_m > 0.0)) return fail("kp_per_m2 and kd_per_m must be > 0");
  if (!(narrow_width_m_max >= 0.0 && narrow_width_m_max <= 20.0)) return fail("narrow_width_m_max must be in [0, 20]");
  return true;
}

std::optional<WallCentring> MeasureWallCentring(const LaserScan& scan, const MountPose& T_base_sensor,
                                                const WallCentringParams& params,
                                                std::optional<double> width_hint_m) {
  std::vector<Point2> left, right;
  for (const Point2& p : ScanPointsInBase(scan, T_base_sensor)) {
    if (p.x_m < params.along_m_min || p.x_m > params.along_m_max) continue;
    const double side_m = std::abs(p.y_m);
    if (side_m < params.side_m_min || side_m > params.side_m_max) continue;
    (p.y_m > 0.0 ? left : right).push_back(p);
  }
  const std::optional<Line> l = FitLine(left, params);
  const std::optional<Line> r = FitLine(right, params);
  WallCentring centring;
  if ((!l || !r) && width_hint_m && (l || r)) {
    const Line& wall = l ? *l : *r;
    const double centre_a = l ? wall.a - 0.5 * *width_hint_m : wall.a + 0.5 * *width_hint_m;
    centring.offset_m = -centre_a;
    centring.corridor_yaw_rad = std::atan(wall.b);
    centring.width_m = *width_hint_m;
    centring.one_sided = true;
    return centring;
  }
  if (!l || !r) return std::nullopt;
  centring.offset_m = -0.5 * (l->a + r->a);
  centring.corridor_yaw_rad = std::atan(0.5 * (l->b + r->b));
  centring.width_m = l->a - r->a;
  return centring;
}

double ReverseCentringCurvature(const WallCentring& centring, const WallCentringParams& params,
                                double target_offset_m) {
  return -params.kp_per_m2 * (centring.offset_m - target_offset_m) - params.kd_per_m * centring.corridor_yaw_rad;
}

double ForwardCentringCurvature(const WallCentring& centring, const WallCentringParams& params) {
  // The vehicle's heading from the centre line is -corridor_yaw (path_follower's law forwards).
  return -params.kp_per_m2 * centring.offset_m + params.kd_per_m * centring.corridor_yaw_rad;
}

}  // namespace adit
