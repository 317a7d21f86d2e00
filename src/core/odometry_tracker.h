// Tracks the vehicle from wheel odometry until SLAM supplies a pose: the latest T_odom_base
// and the odometer (path length driven, summed over consecutive readings). The odometer
// drives the supervisor's scan cadence and distance budget; the pose drives the exit rule
// and the retract route.
#pragma once

#include <optional>

#include "base/frame.h"
#include "base/pose2.h"

namespace adit {

class OdometryTracker {
 public:
  void Add(const Odometry& odom);

  std::optional<Pose2> T_odom_base() const { return T_odom_base_; }
  double odometer_m() const { return odometer_m_; }

 private:
  std::optional<Pose2> T_odom_base_;
  double odometer_m_ = 0.0;
};

}  // namespace adit
