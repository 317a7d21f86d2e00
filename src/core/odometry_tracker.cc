#include "core/odometry_tracker.h"

#include <cmath>

namespace adit {

void OdometryTracker::Add(const Odometry& odom) {
  const Pose2 pose{odom.x_m, odom.y_m, odom.yaw_rad};
  if (T_odom_base_) odometer_m_ += std::hypot(pose.x_m - T_odom_base_->x_m, pose.y_m - T_odom_base_->y_m);
  T_odom_base_ = pose;
}

}  // namespace adit
