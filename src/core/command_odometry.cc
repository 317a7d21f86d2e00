#include "core/command_odometry.h"

#include <algorithm>
#include <cmath>

namespace adit {

void CommandOdometry::Command(TimeUs time_us, const adit::Command& command) {
  const TimeUs latency_us = static_cast<TimeUs>(std::llround(vehicle_.latency_s * kUsPerSecond));
  // In time order: the core's clock never goes back.
  pending_.push_back(Pending{time_us + latency_us, command});
}

void CommandOdometry::Integrate(TimeUs until_us) {
  if (until_us <= now_us_) return;
  const double dt_s = UsToSeconds(until_us - now_us_);
  const double target_mps = active_.stop ? 0.0 : std::clamp(active_.speed_mps, -vehicle_.speed_mps_max, vehicle_.speed_mps_max);
  const double curvature = std::clamp(active_.curvature_inv_m, -vehicle_.curvature_inv_m_max, vehicle_.curvature_inv_m_max);
  // Step 2 over the interval: move at the mean of the start and end speeds.
  const double dv_max = vehicle_.decel_mps2 * dt_s;
  const double next_mps = speed_mps_ + std::clamp(target_mps - speed_mps_, -dv_max, dv_max);
  T_odom_base_ = MoveAlongArc(T_odom_base_, 0.5 * (speed_mps_ + next_mps) * dt_s, curvature);
  speed_mps_ = next_mps;
  now_us_ = until_us;
}

Odometry CommandOdometry::Advance(TimeUs now_us) {
  if (!started_) {
    now_us_ = now_us;
    started_ = true;
  }
  // Commands that took effect before now_us drive the part of the interval after them.
  while (!pending_.empty() && pending_.front().apply_us <= now_us) {
    Integrate(pending_.front().apply_us);
    active_ = pending_.front().command;
    pending_.pop_front();
  }
  Integrate(now_us);
  Odometry odom;
  odom.x_m = T_odom_base_.x_m;
  odom.y_m = T_odom_base_.y_m;
  odom.yaw_rad = T_odom_base_.yaw_rad;
  return odom;
}

}  // namespace adit
