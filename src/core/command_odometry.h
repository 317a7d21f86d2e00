// Odometry from the core's own commands, for a vehicle with no odometry sensor (the sensor
// table lists none): the motion the commands would cause, integrated into T_odom_base.
//   1. A command takes effect latency_s after the step that sent it (VehicleParams).
//   2. The speed slews to the commanded one at decel_mps2 (the only rate the core is told;
//      used both ways), zero while `stop`; the curvature follows the command at once.
//   3. Between two steps the vehicle moves along the arc of the speed and curvature at the
//      earlier step, exactly (no Euler error for a constant arc).
// Why: without odometry the core had no pose at all, so the planner, the route and the
// retract could not run (`no_odometry` explored with the gap follower, then stood still in
// retract until the time limit). Commanded motion is open loop -- slip, ramps and the
// curvature rate make it drift -- but it orders the breadcrumbs, drives the scan cadence
// and the retract, and the wall centring corrects the lateral drift as it does odometry's.
#pragma once

#include <deque>

#include "base/frame.h"
#include "base/pose2.h"
#include "base/step_output.h"
#include "base/time.h"
#include "base/vehicle.h"

namespace adit {

class CommandOdometry {
 public:
  explicit CommandOdometry(const VehicleParams& vehicle) : vehicle_(vehicle) {}

  // Step 1: the command sent at time_us.
  void Command(TimeUs time_us, const adit::Command& command);
  // Steps 2-3 up to now_us (never backwards); the integrated pose as an odometry reading.
  Odometry Advance(TimeUs now_us);

  double speed_mps() const { return speed_mps_; }

 private:
  struct Pending {
    TimeUs apply_us = 0;
    adit::Command command;
  };
  void Integrate(TimeUs until_us);

  VehicleParams vehicle_;
  std::deque<Pending> pending_;
  adit::Command active_;  // stopped until the first command applies
  TimeUs now_us_ = 0;
  bool started_ = false;
  double speed_mps_ = 0.0;
  Pose2 T_odom_base_;
};

}  // namespace adit
