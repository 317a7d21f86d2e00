// The points of one stationary tilt sweep in the odometry frame: each TiltScan line is
// placed with the tilting laser's mount and the vehicle's planar pose when it arrived.
//   1. Beam i of a line points along R_y(tilt) * (cos a_i, sin a_i, 0) in the sensor frame
//      (base/frame.h TiltScan; positive tilt turns the plane down), a_i = angle_min +
//      i * increment; the sensor frame is T_base_sensor (mount, R = Rz Ry Rx).
//   2. Only real returns count (control/scan_points.h IsRealReturn): 0 and >= range_max are
//      "no return" and "nothing within range", not points; NaN never is one.
//   3. The point is lifted into the odometry frame by the planar pose T_odom_base (x, y,
//      yaw) with z kept in the base frame: the vehicle stands still on its own floor during
//      a sweep, so heights are heights above the floor under it. Pitch and roll are not
//      known to the core (vertical SLAM, issue 6, will give them).
#pragma once

#include <cstdint>
#include <vector>

#include "base/frame.h"
#include "base/pose2.h"
#include "terrain/terrain_map.h"

namespace adit::nav {

class SweepCloud {
 public:
  // Starts a new sweep: drops the points of the last one.
  void Clear();
  // Steps 1-3 for one line.
  void Add(const TiltScan& line, const MountPose& T_base_sensor, const Pose2& T_odom_base);

  const std::vector<terrain::Point3>& points() const { return points_; }
  std::int64_t lines() const { return lines_; }
  std::int64_t beams_dropped() const { return beams_dropped_; }  // not real returns (step 2)

 private:
  std::vector<terrain::Point3> points_;
  std::int64_t lines_ = 0;
  std::int64_t beams_dropped_ = 0;
};

}  // namespace adit::nav
