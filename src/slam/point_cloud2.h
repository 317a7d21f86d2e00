// A planar point cloud for scan matching, and the conversion of a laser scan into one.
// Points are in metres in whatever frame the name says (a scan in the base frame, a
// reference of recent scans in the frame of the newest). Fixed-size Eigen vectors, so
// matching code can use them without conversion.
//
// The conversion keeps real returns only: 0 < range < range_max and finite (frame.h: 0 is
// "no valid return", >= range_max is "nothing within range"). Each point goes through the
// full 3-D mount T_base_sensor (R = Rz(yaw) Ry(pitch) Rx(roll), as control/scan_points.h)
// and is projected onto the base x-y plane, so an upside-down laser mirrors correctly.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "base/frame.h"
#include "base/pose2.h"

namespace adit {

struct PointCloud2 {
  // Points in metres. C++17 aligned new makes std::vector of Vector2d safe.
  std::vector<Eigen::Vector2d> points_m;

  int size() const { return static_cast<int>(points_m.size()); }
  bool empty() const { return points_m.empty(); }
};

// The real returns of `scan`, in beam order, in the base frame.
PointCloud2 ScanToPointCloud(const LaserScan& scan, const MountPose& T_base_sensor);

// Appends T_a_b * p for every p of `cloud_b` to `cloud_a`: how a caller stacks recent scans
// into one reference cloud in the frame of the newest.
void AppendTransformed(const PointCloud2& cloud_b, const Pose2& T_a_b, PointCloud2* cloud_a);

// The finite points of `cloud`, in order (matching never sees NaN or infinity).
PointCloud2 FinitePoints(const PointCloud2& cloud);

}  // namespace adit
