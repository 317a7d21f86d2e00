#include "control/command_limits.h"

#include <algorithm>
#include <cmath>

namespace adit {

bool CommandLimitsParams::IsValid(std::string* why) const {
  if (!(accel_mps2_max > 0 && accel_mps2_max <= 20)) {
    if (why != nullptr) *why = "command_limits.accel_mps2_max must be in (0, 20]";
    return false;
  }
  return true;
}

Command ClampToVehicle(const Command& desired, const VehicleParams& vehicle) {
  Command out = desired;
  if (!std::isfinite(desired.speed_mps) || !std::isfinite(desired.curvature_inv_m)) {
    out.speed_mps = 0.0;
    out.curvature_inv_m = 0.0;
    out.stop = true;
    return out;
  }
  out.speed_mps = std::clamp(desired.speed_mps, -vehicle.speed_mps_max, vehicle.speed_mps_max);
  out.curvature_inv_m =
      std::clamp(desired.curvature_inv_m, -vehicle.curvature_inv_m_max, vehicle.curvature_inv_m_max);
  if (out.stop) out.speed_mps = 0.0;
  if (out.speed_mps == 0.0) out.speed_mps = 0.0;  // folds -0 into 0: one spelling, one value
  return out;
}

double RampSpeed(double desired_mps, double previous_mps, TimeUs dt_us, double accel_mps2_max) {
  if (!std::isfinite(desired_mps)) return 0.0;  // defensive: ClampToVehicle runs first
  const bool same_sign = (desired_mps > 0.0 && previous_mps > 0.0) ||
                         (desired_mps < 0.0 && previous_mps < 0.0);
  const double base_mps = same_sign && std::isfinite(previous_mps) ? std::abs(previous_mps) : 0.0;
  const double dt_s = UsToSeconds(std::max<TimeUs>(dt_us, 0));
  const double allowed_mps = base_mps + accel_mps2_max * dt_s;
  const double magnitude_mps = std::min(std::abs(desired_mps), allowed_mps);
  return desired_mps < 0.0 ? -magnitude_mps : magnitude_mps;
}

Command SpeedRamp::Apply(const Command& desired, TimeUs time_us, const CommandLimitsParams& params) {
  Command out = desired;
  if (params.ramp_enabled) {
    const TimeUs dt_us = last_time_us_ ? time_us - *last_time_us_ : 0;
    out.speed_mps = RampSpeed(desired.speed_mps, last_speed_mps_, dt_us, params.accel_mps2_max);
  }
  last_speed_mps_ = out.speed_mps;
  last_time_us_ = time_us;
  return out;
}

}  // namespace adit
