#include "control/wall_centring.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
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

// Steps 1 and 6: the returns along_min_m..along_max_m ahead and side_min_m..side_max_m to
// the side, left and right.
void SidePoints(const LaserScan& scan, const MountPose& T_base_sensor, double along_min_m, double along_max_m,
                double side_min_m, double side_max_m, std::vector<Point2>* left, std::vector<Point2>* right) {
  for (const Point2& p : ScanPointsInBase(scan, T_base_sensor)) {
    if (p.x_m < along_min_m || p.x_m > along_max_m) continue;
    const double side_m = std::abs(p.y_m);
    if (side_m < side_min_m || side_m > side_max_m) continue;
    (p.y_m > 0.0 ? left : right)->push_back(p);
  }
}

// Step 6 for one side: the innermost point of each bin_m slice along x, a first fit, then
// again without the points farther than trim_m from it, judged by step 2's rules with
// narrow_points_min points.
std::optional<Line> FitInnerWall(const std::vector<Point2>& points, const WallCentringParams& params,
                                 double* from_m, double* to_m) {
  std::map<std::int64_t, Point2> inner;  // slice -> innermost point; ordered, so the fit's sums are too
  for (const Point2& p : points) {
    const auto slice = static_cast<std::int64_t>(std::floor(p.x_m / params.narrow_bin_m));
    auto [it, inserted] = inner.emplace(slice, p);
    if (!inserted && std::abs(p.y_m) < std::abs(it->second.y_m)) it->second = p;
  }
  std::vector<Point2> wall;
  for (const auto& [slice, p] : inner) wall.push_back(p);
  WallCentringParams loose = params;
  loose.points_min = params.narrow_points_min;
  loose.residual_m_max = std::numeric_limits<double>::infinity();
  loose.slope_max = std::numeric_limits<double>::infinity();
  const std::optional<Line> first = FitLine(wall, loose);
  if (!first) return std::nullopt;
  std::vector<Point2> kept;
  for (const Point2& p : wall) {
    if (std::abs(p.y_m - (first->a + first->b * p.x_m)) <= params.narrow_trim_m) kept.push_back(p);
  }
  WallCentringParams strict = params;
  strict.points_min = params.narrow_points_min;
  const std::optional<Line> line = FitLine(kept, strict);
  if (line) {  // kept is ordered by slice, so by x
    *from_m = kept.front().x_m;
    *to_m = kept.back().x_m;
  }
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
  if (!(narrow_m_min >= 0.0 && narrow_m_max > narrow_m_min)) return fail("need 0 <= narrow_m_min < narrow_m_max");
  if (!(narrow_side_m_max > side_m_min)) return fail("narrow_side_m_max must be > side_m_min");
  if (!(narrow_trim_m > 0.0 && narrow_parallel_max > 0.0 && narrow_bin_m > 0.0)) {
    return fail("narrow_bin_m, narrow_trim_m and narrow_parallel_max must be > 0");
  }
  if (!(narrow_points_min >= 3)) return fail("narrow_points_min must be >= 3");
  return true;
}

std::optional<WallCentring> MeasureWallCentring(const LaserScan& scan, const MountPose& T_base_sensor,
                                                const WallCentringParams& params,
                                                std::optional<double> width_hint_m) {
  std::vector<Point2> left, right;
  SidePoints(scan, T_base_sensor, params.along_m_min, params.along_m_max, params.side_m_min, params.side_m_max, &left,
             &right);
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

std::optional<WallCentring> MeasureNarrowPassage(const LaserScan& scan, const MountPose& T_base_sensor,
                                               const WallCentringParams& params, double vehicle_width_m) {
  std::vector<Point2> left, right;
  SidePoints(scan, T_base_sensor, params.narrow_m_min, params.narrow_m_max, params.side_m_min, params.narrow_side_m_max,
             &left, &right);
  double l_from = 0.0, l_to = 0.0, r_from = 0.0, r_to = 0.0;
  const std::optional<Line> l = FitInnerWall(left, params, &l_from, &l_to);
  const std::optional<Line> r = FitInnerWall(right, params, &r_from, &r_to);
  if (!l || !r || std::abs(l->b - r->b) > params.narrow_parallel_max) return std::nullopt;
  WallCentring centring;
  centring.along_from_m = std::max(l_from, r_from);
  centring.along_to_m = std::min(l_to, r_to);
  if (!(centring.along_to_m > centring.along_from_m)) return std::nullopt;  // the walls do not face each other
  centring.offset_m = -0.5 * (l->a + r->a);
  centring.corridor_yaw_rad = std::atan(0.5 * (l->b + r->b));
  // Across the passage, not along the vehicle's y axis.
  centring.width_m = (l->a - r->a) * std::cos(centring.corridor_yaw_rad);
  if (centring.width_m < vehicle_width_m || centring.width_m > params.narrow_width_m_max) return std::nullopt;
  return centring;
}

bool PathEntersPassage(const std::vector<Point2>& path_odom, const Pose2& T_odom_base, const WallCentring& passage) {
  const Pose2 T_base_odom = T_odom_base.Inverse();
  const double c = std::cos(passage.corridor_yaw_rad), s = std::sin(passage.corridor_yaw_rad);
  int inside = 0;
  for (const Point2& p_odom : path_odom) {
    const Point2 p = T_base_odom * p_odom;
    if (p.x_m < passage.along_from_m || p.x_m > passage.along_to_m) continue;
    // Left of the centre line, which passes through (0, -offset_m) at corridor_yaw_rad.
    const double across_m = -s * p.x_m + c * (p.y_m + passage.offset_m);
    if (std::abs(across_m) > 0.5 * passage.width_m) return false;
    ++inside;
  }
  return inside > 0;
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

