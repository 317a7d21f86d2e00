// Command limits: the last arithmetic on every command before the wheels. ClampToVehicle
// keeps speed and curvature within VehicleParams and turns any non-finite figure into a
// stop (a NaN must never reach a motor controller); SpeedRamp limits how fast |speed| may
// grow. Braking is never limited: a ramp that delayed a stop would undo the safety reflex,
// so the core can run the ramp after the reflex (plan -> clamp -> reflex -> ramp).
#pragma once

#include <optional>
#include <string>

#include "base/step_output.h"
#include "base/time.h"
#include "base/vehicle.h"

namespace adit {

struct CommandLimitsParams {
  bool ramp_enabled = true;     // gentle starts on loose mine floors; off for bench tests
  double accel_mps2_max = 0.25; // 0.5 m/s in 2 s: half the braking deceleration (assumed)

  template <class V>
  void VisitFields(V& v) {
    v.Field("ramp_enabled", ramp_enabled, "", "limit how fast |speed| may grow");
    v.Field("accel_mps2_max", accel_mps2_max, "m/s^2", "largest growth of |speed| (braking is never limited)");
  }
  bool IsValid(std::string* why) const;
};

// |speed| <= speed_mps_max, |curvature| <= curvature_inv_m_max, stop => speed 0. A NaN or an
// infinity in speed or curvature gives the full stop {0, 0, stop} (tilt request kept).
Command ClampToVehicle(const Command& desired, const VehicleParams& vehicle);

// The speed after at most `dt_us` of acceleration from `previous_mps`: |speed| may grow by
// accel_mps2_max * dt, may always shrink, and changes sign only through 0 (a reversal
// starts from standstill). dt_us < 0 counts as 0; a non-finite desired speed gives 0.
double RampSpeed(double desired_mps, double previous_mps, TimeUs dt_us, double accel_mps2_max);

// The ramp as a small value type: remembers the last speed it let through and when.
class SpeedRamp {
 public:
  // `desired` limited by the ramp; the first call after construction starts from rest.
  Command Apply(const Command& desired, TimeUs time_us, const CommandLimitsParams& params);

 private:
  double last_speed_mps_ = 0.0;
  std::optional<TimeUs> last_time_us_;
};

}  // namespace adit
