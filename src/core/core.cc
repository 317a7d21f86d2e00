#include "core/core.h"

#include <variant>

#include "base/check.h"
#include "base/reason_text.h"
#include "control/gap_follower.h"
#include "control/safety_reflex.h"
#include "control/scan_points.h"
#include "io/frame_validate.h"

namespace adit {

Core::Core(const CoreParams& params, const SensorTable& sensors) : params_(params), sensors_(sensors) {
  std::string why;
  ADIT_CHECK(params_.IsValid(&why));
  for (const SensorInfo& sensor : sensors_.sensors) {
    if (sensor.kind == SensorKind::kLaserHorizontal) {
      horizontal_laser_id_ = sensor.id;
      T_base_horizontal_ = sensor.T_base_sensor;
      break;
    }
  }
  if (params_.slam_enabled) slam_ = std::make_unique<slam::Slam2d>(params_.slam);
}

StepOutput Core::Step(const Frame& frame) {
  StepOutput out;
  out.frame_index = frames_++;
  if (frame.time_us > now_us_) now_us_ = frame.time_us;
  out.time_us = now_us_;

  // 1. Validate: the reader checks frames from logs; this guards every other caller.
  Observation obs;
  obs.time_us = now_us_;
  if (auto why = CheckFrame(frame, sensors_)) {
    out.events.push_back(Event{"frame_rejected", *why});
  } else {
    Route(frame, &obs, &out);  // 2.
  }
  obs.odometer_m = odometry_.odometer_m();
  obs.pose = odometry_.T_odom_base();

  // 3. The supervisor decides the mission state.
  const SupervisorOutput decision = StepSupervisor(supervisor_, obs, params_.supervisor);
  out.changes = decision.changes;
  out.events.insert(out.events.end(), decision.events.begin(), decision.events.end());
  out.state = supervisor_.state;

  // 4-5. The state's behaviour, then the limits and the reflex.
  Command command = Limit(Behave(out.state), &out);
  command.tilt_scan_request = decision.tilt_scan_request;
  out.command = command;

  // 6. Heartbeat.
  if (decision.heartbeat_due) {
    out.heartbeat = Telemetry{out.state, odometry_.odometer_m(), supervisor_.ch4_pct.value_or(0.0), frames_};
  }
  return out;
}

void Core::Route(const Frame& frame, Observation* obs, StepOutput* out) {
  if (const auto* odom = std::get_if<Odometry>(&frame.data)) {
    odometry_.Add(*odom);
    if (slam_) slam_->AddOdometry(now_us_, *odom);
  } else if (const auto* scan = std::get_if<LaserScan>(&frame.data)) {
    if (horizontal_laser_id_ && scan->sensor_id == *horizontal_laser_id_) {
      last_horizontal_scan_ = *scan;
      obs->horizontal_laser_frame = true;
      if (slam_) Localise(*scan, out);
    }
  } else if (const auto* tilt = std::get_if<TiltScan>(&frame.data)) {
    obs->tilt_frame = true;
    obs->tilt_rad = tilt->tilt_rad;
  } else if (const auto* gas = std::get_if<GasReading>(&frame.data)) {
    obs->gas = *gas;
  } else if (const auto* op = std::get_if<OperatorCommand>(&frame.data)) {
    obs->operator_action = op->action;
  }
}

void Core::Localise(const LaserScan& scan, StepOutput* out) {
  const std::size_t events_before = slam_->loop_closure_events().size();
  const slam::Slam2dUpdate update = slam_->AddScan(now_us_, scan, T_base_horizontal_);
  out->pose = update.T_map_base;
  if (update.odometry_fallback) out->events.push_back(Event{"slam_fallback", "scan matching failed; pose from the motion guess"});
  const auto& events = slam_->loop_closure_events();
  for (std::size_t i = events_before; i < events.size(); ++i) {
    if (!events[i].accepted) continue;
    out->events.push_back(Event{"loop_closure", "local map " + std::to_string(events[i].new_map) + " to " +
                                                    std::to_string(events[i].old_map) + ", inliers " +
                                                    Fixed2(events[i].inlier_fraction)});
  }
}

Command Core::Behave(MissionState state) {
  const std::optional<Pose2> pose = odometry_.T_odom_base();
  if (state == MissionState::kExplore) {
    if (pose) route_.Observe(*pose, params_.route);
    if (!last_horizontal_scan_) return Command{};
    return FollowWidestGap(*last_horizontal_scan_, T_base_horizontal_, params_.vehicle, params_.gap_follower).command;
  }
  if (state == MissionState::kRetract) {
    if (!pose) return Command{};
    const RouteFollowResult follow =
        FollowRouteBackwards(&route_.mutable_route(), *pose, params_.vehicle, params_.route);
    return follow.command;
  }
  return Command{};  // idle, scan, blocked, exited, aborted: stand still
}

Command Core::Limit(const Command& desired, StepOutput* out) {
  Command command = ClampToVehicle(desired, params_.vehicle);
  if (last_horizontal_scan_ && !command.stop && command.speed_mps != 0.0) {
    const ReflexResult reflex = ApplySafetyReflex(
        command, ScanPointsInBase(*last_horizontal_scan_, T_base_horizontal_), params_.vehicle, params_.reflex);
    if (reflex.fired && !reflex_active_) out->events.push_back(Event{"reflex_stop", reflex.reason});
    reflex_active_ = reflex.fired;
    command = reflex.command;
  } else {
    reflex_active_ = false;
  }
  return ramp_.Apply(command, now_us_, params_.limits);
}

}  // namespace adit
