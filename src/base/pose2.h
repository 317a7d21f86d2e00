// Planar rigid transforms. T_a_b maps points from frame b into frame a; composing
// T_a_b * T_b_c gives T_a_c.
#pragma once

#include <cmath>

namespace adit {

// Wraps an angle to [-pi, pi).
double WrapAngle(double angle_rad);

struct Point2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;

  // this * other
  Pose2 operator*(const Pose2& other) const;
  Point2 operator*(const Point2& point) const;
  Pose2 Inverse() const;
};

// The relative pose of b seen from a: a.Inverse() * b, with the angle wrapped.
Pose2 Between(const Pose2& a, const Pose2& b);

// Exact arc motion: the pose after distance_m along curvature_inv_m from `pose` (negative
// distance: reversing along the same arc). Shared by the simulator's vehicle and the core's
// command odometry, so both integrate a command the same way.
Pose2 MoveAlongArc(const Pose2& pose, double distance_m, double curvature_inv_m);

}  // namespace adit
