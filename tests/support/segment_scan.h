// Test and benchmark support: a 2-D world of wall segments and an exact laser scan of it,
// for tests that need the returns of a known geometry at the simulator's beam spacing
// (181 beams over 180 deg) without the simulator's noise. Header-only.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/frame.h"
#include "base/pose2.h"

namespace adit::testing {

struct Segment {
  double x0, y0, x1, y1;
};

// A scan of `world` by a laser mounted at T_base_laser on a vehicle at T_world_base: 181
// beams over 180 deg; a beam that meets nothing reads range_max_m.
inline LaserScan ScanOfSegments(const std::vector<Segment>& world, const Pose2& T_world_base,
                                const MountPose& T_base_laser, float range_max_m = 80.0f) {
  constexpr double kPi = 3.14159265358979323846;
  const Pose2 T_world_laser = T_world_base * Pose2{T_base_laser.x_m, T_base_laser.y_m, T_base_laser.yaw_rad};
  LaserScan scan;
  scan.angle_min_rad = -kPi / 2;
  scan.angle_increment_rad = kPi / 180;
  scan.range_max_m = range_max_m;
  for (int i = 0; i <= 180; ++i) {
    const double a = T_world_laser.yaw_rad + scan.angle_min_rad + i * scan.angle_increment_rad;
    const double dx = std::cos(a), dy = std::sin(a);
    double best = range_max_m;
    for (const Segment& w : world) {
      // Solve laser + t d = w0 + u (w1 - w0).
      const double ex = w.x1 - w.x0, ey = w.y1 - w.y0;
      const double den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double qx = w.x0 - T_world_laser.x_m, qy = w.y0 - T_world_laser.y_m;
      const double t = (qx * ey - qy * ex) / den, u = (qx * dy - qy * dx) / den;
      if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
    }
    scan.ranges_m.push_back(static_cast<float>(best));
  }
  return scan;
}

}  // namespace adit::testing
