#include "slam/point_cloud2.h"

#include <cmath>

#include <Eigen/Geometry>

namespace adit {
namespace {

bool IsRealReturn(float range_m, float range_max_m) {
  return std::isfinite(range_m) && range_m > 0.0f && range_m < range_max_m;
}

}  // namespace

PointCloud2 ScanToPointCloud(const LaserScan& scan, const MountPose& T_base_sensor) {
  const Eigen::Matrix3d R_base_sensor =
      (Eigen::AngleAxisd(T_base_sensor.yaw_rad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(T_base_sensor.pitch_rad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(T_base_sensor.roll_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d t_base_sensor(T_base_sensor.x_m, T_base_sensor.y_m, T_base_sensor.z_m);
  PointCloud2 cloud;
  cloud.points_m.reserve(scan.ranges_m.size());
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float range_m = scan.ranges_m[i];
    if (!IsRealReturn(range_m, scan.range_max_m)) continue;
    const double angle_rad =
        scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Eigen::Vector3d p_sensor(range_m * std::cos(angle_rad), range_m * std::sin(angle_rad),
                                   0.0);
    const Eigen::Vector3d p_base = R_base_sensor * p_sensor + t_base_sensor;
    if (!p_base.allFinite()) continue;  // a non-finite mount or angle: drop, never crash
    cloud.points_m.emplace_back(p_base.x(), p_base.y());
  }
  return cloud;
}

void AppendTransformed(const PointCloud2& cloud_b, const Pose2& T_a_b, PointCloud2* cloud_a) {
  const double c = std::cos(T_a_b.yaw_rad);
  const double s = std::sin(T_a_b.yaw_rad);
  cloud_a->points_m.reserve(cloud_a->points_m.size() + cloud_b.points_m.size());
  for (const Eigen::Vector2d& p : cloud_b.points_m) {
    cloud_a->points_m.emplace_back(T_a_b.x_m + c * p.x() - s * p.y(),
                                   T_a_b.y_m + s * p.x() + c * p.y());
  }
}

PointCloud2 FinitePoints(const PointCloud2& cloud) {
  PointCloud2 finite;
  finite.points_m.reserve(cloud.points_m.size());
  for (const Eigen::Vector2d& p : cloud.points_m) {
    if (p.allFinite()) finite.points_m.push_back(p);
  }
  return finite;
}

}  // namespace adit
