#include "tunnel_scans.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adit::mapping::test {

double BoxTunnel::Range(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  double t = std::numeric_limits<double>::infinity();
  if (d.y() > 0) t = std::min(t, (0.5 * width_m - o.y()) / d.y());
  if (d.y() < 0) t = std::min(t, (-0.5 * width_m - o.y()) / d.y());
  if (d.z() > 0) t = std::min(t, (height_m - o.z()) / d.z());
  if (d.z() < 0) t = std::min(t, (0.0 - o.z()) / d.z());
  return t;
}

double BoxTunnel::Distance(const Eigen::Vector3d& p) const {
  return std::min({std::abs(std::abs(p.y()) - 0.5 * width_m), std::abs(p.z()), std::abs(p.z() - height_m)});
}

double CylinderTunnel::Range(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  // |q + t e|^2 = R^2 in the y-z plane; the far root leaves the inside.
  const Eigen::Vector2d q(o.y(), o.z() - axis_z_m), e(d.y(), d.z());
  const double a = e.squaredNorm(), b = 2 * q.dot(e), c = q.squaredNorm() - radius_m * radius_m;
  if (a == 0) return std::numeric_limits<double>::infinity();
  return (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
}

double CylinderTunnel::Distance(const Eigen::Vector3d& p) const {
  return std::abs(std::hypot(p.y(), p.z() - axis_z_m) - radius_m);
}

SensorInfo UpwardLaser(double z_m) {
  SensorInfo s;
  s.id = 2;
  s.kind = SensorKind::kLaserUpward;
  s.name = "upward";
  s.T_base_sensor.z_m = z_m;
  s.T_base_sensor.pitch_rad = -kPi / 2;
  return s;
}

LaserScan Scan(const SensorInfo& laser, std::int64_t beams, double fov_rad, const Eigen::Isometry3d& T_map_base,
               const std::function<double(const Eigen::Vector3d&, const Eigen::Vector3d&)>& range) {
  LaserScan scan;
  scan.sensor_id = laser.id;
  scan.angle_min_rad = -0.5 * fov_rad;
  scan.angle_increment_rad = fov_rad / static_cast<double>(beams - 1);
  scan.range_max_m = 80.0f;
  const Eigen::Vector3d origin = T_map_base * Eigen::Vector3d(laser.T_base_sensor.x_m, laser.T_base_sensor.y_m, laser.T_base_sensor.z_m);
  for (std::int64_t i = 0; i < beams; ++i) {
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Eigen::Vector3d dir = T_map_base.linear() * Eigen::Vector3d(0.0, std::sin(a), std::cos(a));
    const double r = range(origin, dir);
    scan.ranges_m.push_back(std::isfinite(r) && r < 80.0 ? static_cast<float>(r) : 80.0f);
  }
  return scan;
}

Eigen::Isometry3d PoseAtX(double x_m, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x_m, 0.0, 0.0);
  return T;
}

}  // namespace adit::mapping::test
