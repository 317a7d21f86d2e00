// Analytic tunnels for the mapping tests: a box tunnel (|y| <= w/2, 0 <= z <= h) and a
// cylinder tunnel (y^2 + (z - zc)^2 <= R^2), both along the x axis, with exact ray casts, and
// the upward laser's scans in them as the vehicle drives along x. The beam geometry is
// derived here independently of mapping/: the upward mount (pitch -pi/2) turns the sensor x
// axis to base up, so beam a points along (0, sin a, cos a) in the base frame.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "base/frame.h"

namespace adit::mapping::test {

constexpr double kPi = 3.14159265358979323846;

struct BoxTunnel {
  double width_m = 4.0;
  double height_m = 2.2;
  double Range(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const;
  double Distance(const Eigen::Vector3d& p) const;  // to the nearest wall, floor or roof
};

struct CylinderTunnel {
  double radius_m = 2.0;
  double axis_z_m = 1.0;
  double Range(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const;
  double Distance(const Eigen::Vector3d& p) const;
};

// The upward laser of the simulator's default mount, with a 270-degree field of view.
SensorInfo UpwardLaser(double z_m = 1.0);

// One scan of `laser` from the vehicle at T_map_base, by the exact ray cast `range`.
LaserScan Scan(const SensorInfo& laser, std::int64_t beams, double fov_rad, const Eigen::Isometry3d& T_map_base,
               const std::function<double(const Eigen::Vector3d&, const Eigen::Vector3d&)>& range);

Eigen::Isometry3d PoseAtX(double x_m, double yaw_rad = 0.0);

}  // namespace adit::mapping::test
