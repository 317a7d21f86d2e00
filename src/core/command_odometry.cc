#include "core/command_odometry.h"

#include <algorithm>
#include <cmath>

namespace adit {

namespace {

// Step 3: the pose after s metres along an arc of curvature k from `pose`.
Pose2 AlongArc(const Pose2& pose, double s_m, double k_inv_m) {
  const double th = pose.yaw_rad, dth = s_m * k_inv_m;
  double fx, fy;  // in the frame of the start heading
  if (std::abs(dth) < 1e-6) {
    fx = s_m * (1.0 - dth * dth / 6.0);
    fy = s_m * (dth / 2.0 - dth * dth * dth / 24.0);
  } else {
    const double half = std::sin(0.5 * dth);
    fx = std::sin(dth) / k_inv_m;
    fy = 2.0 * half * half / k_inv_m;
  }
  return Pose2{pose.x_m + std::cos(th) * fx - std::sin(th) * fy, pose.y_m + std::sin(th) * fx + std::cos(th) * fy,
               WrapAngle(th + dth)};
}

}  // namespace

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
  T_odom_base_ = AlongArc(T_odom_base_, 0.5 * (speed_mps_ + next_mps) * dt_s, curvature);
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
