#include "slam/vertical_slam_filters.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace adit::slam {
namespace {

// A mount within this angle of the nominal plane still counts (a laser bracket is bent
// by a degree or two; more and the projection would mix heights into the profile).
constexpr double kPlaneToleranceRad = 0.05;

Eigen::Matrix3d Rotation(const MountPose& m) {
  return (Eigen::AngleAxisd(m.yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(m.pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(m.roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

bool IsRealReturn(float range_m, float range_max_m) {
  return std::isfinite(range_m) && range_m > 0.0f && range_m < range_max_m;
}

// Step 2 of the wall filter: the unit direction of the returns within radius of `at`.
Eigen::Vector2d WallDirection(const PointCloud2& cloud, const Eigen::Vector2d& at, double radius_m,
                              const Eigen::Vector2d& fallback) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  int count = 0;
  for (const Eigen::Vector2d& p : cloud.points_m) {
    if ((p - at).squaredNorm() <= radius_m * radius_m) mean += p, ++count;
  }
  if (count < 3) return fallback;
  mean /= count;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : cloud.points_m) {
    if ((p - at).squaredNorm() <= radius_m * radius_m) scatter += (p - mean) * (p - mean).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen;
  eigen.computeDirect(scatter);
  return eigen.eigenvectors().col(1).normalized();  // the major axis
}

}  // namespace

bool VerticalFilterParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(wall_incidence_rad_min >= 0.0 && wall_incidence_rad_min <= 1.5707963267948966))
    return fail("wall_incidence_rad_min must be in [0, pi/2]");
  if (!(wall_margin_m >= 0.0 && wall_margin_m <= 10.0)) return fail("wall_margin_m must be in [0, 10]");
  if (!(crossing_gap_m_max > 0.0)) return fail("crossing_gap_m_max must be > 0");
  if (!(crossing_gap_ratio >= 0.0)) return fail("crossing_gap_ratio must be >= 0");
  if (!(across_gap_ratio >= 0.0)) return fail("across_gap_ratio must be >= 0");
  if (!(extrapolate_wall_ratio >= 1.0)) return fail("extrapolate_wall_ratio must be >= 1");
  if (!(wall_fit_radius_m > 0.0)) return fail("wall_fit_radius_m must be > 0");
  if (!(surface_slope_max > 0.0)) return fail("surface_slope_max must be > 0");
  if (!(surface_gap_m_max > 0.0)) return fail("surface_gap_m_max must be > 0");
  if (!(extrapolate_m_max >= 0.0)) return fail("extrapolate_m_max must be >= 0");
  if (!(extrapolate_chord_m_min > 0.0)) return fail("extrapolate_chord_m_min must be > 0");
  if (!(floor_margin_m >= 0.0 && floor_margin_m <= 10.0)) return fail("floor_margin_m must be in [0, 10]");
  return true;
}

bool VerticalScanToPlane(const LaserScan& scan, const MountPose& T_base_sensor, PointCloud2* plane_points,
                         std::string* why) {
  plane_points->points_m.clear();
  const Eigen::Matrix3d R = Rotation(T_base_sensor);
  if (!R.allFinite() || std::abs(R.col(2).y()) < std::cos(kPlaneToleranceRad)) {
    if (why != nullptr) *why = "vertical laser mount: its scan plane is not the base x-z plane (roll it 90 degrees)";
    return false;
  }
  const Eigen::Vector3d t(T_base_sensor.x_m, T_base_sensor.y_m, T_base_sensor.z_m);
  plane_points->points_m.reserve(scan.ranges_m.size());
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float range_m = scan.ranges_m[i];
    if (!IsRealReturn(range_m, scan.range_max_m)) continue;
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Eigen::Vector3d p = R * Eigen::Vector3d(range_m * std::cos(a), range_m * std::sin(a), 0.0) + t;
    if (!p.allFinite()) continue;  // a non-finite angle: drop, never crash
    plane_points->points_m.emplace_back(p.x(), p.z());
  }
  return true;
}

bool IsLevelMount(const MountPose& T_base_sensor, std::string* why) {
  const Eigen::Matrix3d R = Rotation(T_base_sensor);
  if (R.allFinite() && std::abs(R.col(2).z()) >= std::cos(kPlaneToleranceRad)) return true;
  if (why != nullptr) *why = "horizontal laser mount: its scan plane is not level in the base frame";
  return false;
}

// No return pair straddles the plane's trace: the side walls ahead were out of range or their
// returns cut (the floor-hit filter drops everything beyond the line where the horizontal
// plane meets floor or roof, ~20 m ahead on a grade). The vertical laser still sees the wall
// its plane runs into. Each side's wall is extended from its two farthest returns (beam
// neighbours, the same side of the trace); the nearest extension that meets the trace ahead,
// within extrapolate_wall_ratio x the farther return's x, is the crossing.
namespace {
WallCrossing ExtrapolatedCrossing(const PointCloud2& horizontal_base, double plane_y_m,
                                  const VerticalFilterParams& params) {
  WallCrossing crossing;
  const auto& p = horizontal_base.points_m;
  for (const int side : {-1, 1}) {
    std::size_t far = p.size();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool on_side = side > 0 ? p[i].y() > plane_y_m : p[i].y() < plane_y_m;
      if (on_side && p[i].x() > 0.0 && (far == p.size() || p[i].x() > p[far].x())) far = i;
    }
    if (far == p.size()) continue;
    // Its beam neighbour towards this side (nearer along the wall), on the same side.
    for (const std::size_t near : {far - 1, far + 1}) {
      if (far == 0 && near == far - 1) continue;
      if (near >= p.size()) continue;
      const bool on_side = side > 0 ? p[near].y() > plane_y_m : p[near].y() < plane_y_m;
      const Eigen::Vector2d step = p[far] - p[near];
      if (!on_side || !(step.x() > 0.0) ||
          step.norm() > std::max(params.crossing_gap_m_max, params.crossing_gap_ratio * p[far].norm())) {
        continue;
      }
      const double da = p[far].y() - plane_y_m;
      if ((da > 0.0) == (step.y() > 0.0) || step.y() == 0.0) continue;  // runs away from the trace
      const double u_m = p[far].x() - da * step.x() / step.y();
      if (u_m > params.extrapolate_wall_ratio * p[far].x() || u_m >= crossing.forward_m) continue;
      crossing.found = true;
      crossing.forward_m = u_m;
      crossing.incidence_rad = std::atan2(std::abs(step.y()), std::abs(step.x()));
      crossing.grazed = crossing.incidence_rad < params.wall_incidence_rad_min;
    }
  }
  return crossing;
}
}  // namespace

WallCrossing FindWallCrossing(const PointCloud2& horizontal_base, double plane_y_m,
                              const VerticalFilterParams& params) {
  WallCrossing crossing;
  const auto& p = horizontal_base.points_m;
  Eigen::Vector2d at = Eigen::Vector2d::Zero(), chord = Eigen::Vector2d::UnitX();
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {  // step 1
    const double da = p[i].y() - plane_y_m, db = p[i + 1].y() - plane_y_m;
    if ((da > 0.0) == (db > 0.0) || da == db) continue;
    // At grazing incidence neighbouring returns on one wall are far apart (1 degree beams
    // at 20 m and 5 degrees: 4 m), so the gap allowed grows with the range.
    const double gap_m = std::max(params.crossing_gap_m_max, params.crossing_gap_ratio * p[i].norm());
    const Eigen::Vector2d step = p[i + 1] - p[i];
    if (step.norm() > gap_m) continue;
    // A chord across the plane's trace that is much longer than a beam step on a face there
    // spans a gap between two surfaces (the last return on one side wall and the first on the
    // other, or floor hits the floor-hit filter removed): no wall lies on it. Taken as a face
    // square on, it hid the grazed side wall behind it from the filter, and the side wall's
    // returns biased the pitch nose up while weaving (docs/notes-volumetric.md, session h22).
    if (std::abs(step.y()) > std::tan(params.wall_incidence_rad_min) * std::abs(step.x()) &&
        step.norm() > std::max(params.crossing_gap_m_max, params.across_gap_ratio * p[i].norm())) {
      continue;
    }
    const double f = da / (da - db);
    const Eigen::Vector2d x = p[i] + f * (p[i + 1] - p[i]);
    if (x.x() <= 0.0 || x.x() >= crossing.forward_m) continue;
    crossing.found = true;
    crossing.forward_m = x.x();
    at = x;
    chord = (p[i + 1] - p[i]).normalized();
  }
  if (!crossing.found) return ExtrapolatedCrossing(horizontal_base, plane_y_m, params);
  const Eigen::Vector2d d = WallDirection(horizontal_base, at, params.wall_fit_radius_m, chord);  // step 2
  crossing.incidence_rad = std::atan2(std::abs(d.y()), std::abs(d.x()));
  crossing.grazed = crossing.incidence_rad < params.wall_incidence_rad_min;  // step 3
  return crossing;
}

int DropBeyond(double cut_m, PointCloud2* plane_points) {
  auto& points = plane_points->points_m;
  const std::size_t before = points.size();
  points.erase(std::remove_if(points.begin(), points.end(),
                              [cut_m](const Eigen::Vector2d& q) { return q.x() >= cut_m; }),
               points.end());
  return static_cast<int>(before - points.size());
}

double FindPlaneCut(const PointCloud2& plane_points, double plane_height_m, const VerticalFilterParams& params) {
  double cut_m = kNoCut_m;
  const auto& p = plane_points.points_m;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Eigen::Vector2d step = p[i + 1] - p[i];
    if (step.norm() > params.surface_gap_m_max || step.x() == 0.0) continue;
    if (std::abs(step.y()) > params.surface_slope_max * std::abs(step.x())) continue;  // a face
    const double da = p[i].y() - plane_height_m, db = p[i + 1].y() - plane_height_m;
    if ((da > 0.0) != (db > 0.0) && da != db) {  // step 1: the chord crosses the plane
      const double u = p[i].x() + da / (da - db) * step.x();
      if (u > 0.0) cut_m = std::min(cut_m, u);
      continue;
    }
    // Step 1b: the last chord of a surface (the next return is not its continuation) that
    // heads for the plane -- floor rising, roof falling -- crosses it beyond the last beam
    // on it: the next beam already passed over (or under) the crossing.
    const bool last = i + 2 >= p.size() || (p[i + 2] - p[i + 1]).norm() > params.surface_gap_m_max ||
                      std::abs(p[i + 2].y() - p[i + 1].y()) > params.surface_slope_max * std::abs(p[i + 2].x() - p[i + 1].x());
    const Eigen::Vector2d& far = step.x() > 0.0 ? p[i + 1] : p[i];
    const double slope = step.y() / step.x();
    const double d_far = far.y() - plane_height_m;
    // Only a long chord: the slope of short near chords is mostly range noise.
    if (!last || std::abs(step.x()) < params.extrapolate_chord_m_min || slope == 0.0 ||
        (d_far < 0.0) != (slope > 0.0)) {
      continue;
    }
    const double beyond_m = -d_far / slope;
    if (beyond_m > 0.0 && beyond_m <= params.extrapolate_m_max && far.x() + beyond_m > 0.0) {
      cut_m = std::min(cut_m, far.x() + beyond_m);
    }
  }
  return cut_m;
}

HorizontalFilterResult FilterHorizontalScan(const LaserScan& scan, const MountPose& T_base_sensor, double cut_m,
                                            const VerticalFilterParams& params) {
  HorizontalFilterResult result;
  result.scan = scan;
  result.cut_m = cut_m;
  if (!std::isfinite(cut_m)) return result;
  const Eigen::Matrix3d R = Rotation(T_base_sensor);
  const double limit_m = cut_m - params.floor_margin_m;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float range_m = scan.ranges_m[i];
    if (!IsRealReturn(range_m, scan.range_max_m)) continue;
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const double x_m = (R * Eigen::Vector3d(range_m * std::cos(a), range_m * std::sin(a), 0.0)).x() +
                       T_base_sensor.x_m;
    if (std::isfinite(x_m) && x_m >= limit_m) {
      result.scan.ranges_m[i] = 0.0f;
      ++result.dropped;
    }
  }
  return result;
}

}  // namespace adit::slam
