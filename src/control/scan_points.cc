#include "control/scan_points.h"

#include <cmath>

#include <Eigen/Geometry>

#include "base/beam_table.h"

namespace adit {
namespace {

Eigen::Matrix3d Rotation(const MountPose& mount) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(mount.yaw_rad, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(mount.pitch_rad, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(mount.roll_rad, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return R;
}

double BeamAngle(const LaserScan& scan, int index) {
  return scan.angle_min_rad + static_cast<double>(index) * scan.angle_increment_rad;
}

}  // namespace

bool IsRealReturn(float range_m, float range_max_m) {
  return range_m > 0.0f && range_m < range_max_m && std::isfinite(range_m);
}

double BeamDirectionInBase(const LaserScan& scan, int index, const MountPose& T_base_sensor) {
  const double angle_rad = BeamAngle(scan, index);
  const Eigen::Vector3d d_sensor(std::cos(angle_rad), std::sin(angle_rad), 0.0);
  const Eigen::Vector3d d_base = Rotation(T_base_sensor) * d_sensor;
  return std::atan2(d_base.y(), d_base.x());
}

std::vector<Point2> ScanPointsInBase(const LaserScan& scan, const MountPose& T_base_sensor) {
  const Eigen::Matrix3d R_base_sensor = Rotation(T_base_sensor);
  const Eigen::Vector3d t_base_sensor(T_base_sensor.x_m, T_base_sensor.y_m, T_base_sensor.z_m);
  std::vector<Point2> points;
  points.reserve(scan.ranges_m.size());
  const BeamTable& beams = BeamCosSin(scan.angle_min_rad, scan.angle_increment_rad, scan.ranges_m.size());
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float range_m = scan.ranges_m[i];
    if (!IsRealReturn(range_m, scan.range_max_m)) continue;
    const Eigen::Vector3d p_sensor(range_m * beams.cos_a[i], range_m * beams.sin_a[i], 0.0);
    const Eigen::Vector3d p_base = R_base_sensor * p_sensor + t_base_sensor;
    points.push_back(Point2{p_base.x(), p_base.y()});
  }
  return points;
}

}  // namespace adit
