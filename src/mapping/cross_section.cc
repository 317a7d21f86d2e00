#include "mapping/cross_section.h"

#include <algorithm>
#include <cmath>

namespace adit::mapping {

Eigen::Vector3d BeamDirection(double angle_rad, double tilt_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  // R_y(tilt) * (cos a, sin a, 0): positive tilt turns the plane downwards.
  return Eigen::Vector3d(c * std::cos(tilt_rad), s, -c * std::sin(tilt_rad));
}

Eigen::Isometry3d MountIsometry(const MountPose& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(m.yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(m.pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(m.roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(m.x_m, m.y_m, m.z_m);
  return T;
}

bool IsCrossPlane(const Eigen::Isometry3d& T_base_sensor, double angle_max_rad) {
  // The scan plane's normal is the sensor z axis; across the drift means along base x.
  const Eigen::Vector3d normal_base = T_base_sensor.linear().col(2);
  return std::abs(normal_base.x()) >= std::cos(angle_max_rad);
}

CrossSection MakeCrossSection(TimeUs time_us, const LaserScan& scan, const Eigen::Isometry3d& T_base_sensor,
                              const Eigen::Isometry3d& T_map_base, double route_m) {
  CrossSection c;
  c.time_us = time_us;
  c.sensor_id = scan.sensor_id;
  c.route_m = route_m;
  c.T_map_base = T_map_base;
  const Eigen::Isometry3d T_map_sensor = T_map_base * T_base_sensor;
  c.origin_map_m = T_map_sensor.translation();
  const std::size_t n = scan.ranges_m.size();
  c.ring_map_m.assign(n, Eigen::Vector3d::Zero());
  c.valid.assign(n, false);
  std::vector<Eigen::Vector2d> uv;  // step 2: the ring in the base y-z plane
  uv.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = scan.ranges_m[i];
    if (!(r > 0.0) || r >= scan.range_max_m) continue;  // step 1: a gap
    const Eigen::Vector3d p_sensor = r * BeamDirection(scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad, 0.0);
    const Eigen::Vector3d p_base = T_base_sensor * p_sensor;
    c.ring_map_m[i] = T_map_base * p_base;
    c.valid[i] = true;
    uv.emplace_back(p_base.y(), p_base.z());
  }
  c.valid_beams = static_cast<std::int64_t>(uv.size());
  if (uv.size() < 3) return c;
  // Step 4: shoelace over the ring closed by its chord (step 3).
  double twice_area = 0.0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  Eigen::Vector2d lo = uv[0], hi = uv[0];
  for (std::size_t i = 0; i < uv.size(); ++i) {
    const Eigen::Vector2d& a = uv[i];
    const Eigen::Vector2d& b = uv[(i + 1) % uv.size()];
    const double cross = a.x() * b.y() - b.x() * a.y();
    twice_area += cross;
    moment += cross * (a + b);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(a);
  }
  c.width_m = hi.x() - lo.x();
  c.height_m = hi.y() - lo.y();
  if (std::abs(twice_area) < 1e-12) return c;
  c.area_m2 = 0.5 * std::abs(twice_area);
  const Eigen::Vector2d centroid_uv = moment / (3.0 * twice_area);
  c.centroid_map_m = T_map_base * Eigen::Vector3d(T_base_sensor.translation().x(), centroid_uv.x(), centroid_uv.y());
  return c;
}

}  // namespace adit::mapping
