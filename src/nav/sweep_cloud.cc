#include "nav/sweep_cloud.h"

#include <Eigen/Geometry>
#include <cmath>

#include "control/scan_points.h"

namespace adit::nav {
namespace {

Eigen::Isometry3d MountTransform(const MountPose& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(m.x_m, m.y_m, m.z_m));
  T.rotate(Eigen::AngleAxisd(m.yaw_rad, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(m.pitch_rad, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(m.roll_rad, Eigen::Vector3d::UnitX()));
  return T;
}

}  // namespace

void SweepCloud::Clear() {
  points_.clear();
  lines_ = 0;
  beams_dropped_ = 0;
}

void SweepCloud::Add(const TiltScan& line, const MountPose& T_base_sensor, const Pose2& T_odom_base) {
  const Eigen::Isometry3d T_base_line =
      MountTransform(T_base_sensor) * Eigen::AngleAxisd(line.tilt_rad, Eigen::Vector3d::UnitY());
  const double c = std::cos(T_odom_base.yaw_rad), s = std::sin(T_odom_base.yaw_rad);
  const LaserScan& scan = line.scan;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float range_m = scan.ranges_m[i];
    if (!IsRealReturn(range_m, scan.range_max_m)) {
      ++beams_dropped_;
      continue;
    }
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Eigen::Vector3d p_line(range_m * std::cos(a), range_m * std::sin(a), 0.0);
    const Eigen::Vector3d p_base = T_base_line * p_line;
    points_.push_back(terrain::Point3{T_odom_base.x_m + c * p_base.x() - s * p_base.y(),
                                      T_odom_base.y_m + s * p_base.x() + c * p_base.y(), p_base.z()});
  }
  ++lines_;
}

}  // namespace adit::nav
