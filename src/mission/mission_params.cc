#include "mission/mission_params.h"

namespace adit {

bool SupervisorParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(ch4_warning_pct > 0 && ch4_warning_pct <= ch4_retract_pct))
    return fail("supervisor.ch4_warning_pct must be in (0, ch4_retract_pct]");
  if (!(ch4_retract_pct <= ch4_abort_pct && ch4_abort_pct <= 100))
    return fail("supervisor.ch4_retract_pct <= ch4_abort_pct <= 100 must hold");
  if (!(ch4_warning_hysteresis_pct >= 0 && ch4_warning_hysteresis_pct < ch4_warning_pct))
    return fail("supervisor.ch4_warning_hysteresis_pct must be in [0, ch4_warning_pct)");
  if (!(gas_timeout_us > 0)) return fail("supervisor.gas_timeout_us must be > 0");
  if (!(laser_timeout_us > 0)) return fail("supervisor.laser_timeout_us must be > 0");
  if (!(laser_resume_frames >= 1 && laser_resume_frames <= 1000))
    return fail("supervisor.laser_resume_frames must be in [1, 1000]");
  if (!(mission_time_us_max > 0)) return fail("supervisor.mission_time_us_max must be > 0");
  if (!(mission_distance_m_max > 0 && mission_distance_m_max <= 1e6))
    return fail("supervisor.mission_distance_m_max must be in (0, 1e6]");
  if (!(scan_interval_m > 0 && scan_interval_m <= 1e4))
    return fail("supervisor.scan_interval_m must be in (0, 1e4]");
  if (!(tilt_rad_min < tilt_rad_max && tilt_rad_min >= -3.2 && tilt_rad_max <= 3.2))
    return fail("supervisor.tilt_rad_min < tilt_rad_max, both within [-3.2, 3.2], must hold");
  if (!(tilt_tolerance_rad >= 0 && tilt_tolerance_rad < tilt_rad_max - tilt_rad_min))
    return fail("supervisor.tilt_tolerance_rad must be in [0, tilt_rad_max - tilt_rad_min)");
  if (!(tilt_frames_min >= 1 && tilt_frames_min <= 1000000))
    return fail("supervisor.tilt_frames_min must be in [1, 1e6]");
  if (!(scan_timeout_us > 0)) return fail("supervisor.scan_timeout_us must be > 0");
  if (!(exit_radius_m > 0 && exit_radius_m <= 1000))
    return fail("supervisor.exit_radius_m must be in (0, 1000]");
  if (!(heartbeat_period_us > 0)) return fail("supervisor.heartbeat_period_us must be > 0");
  return true;
}

}  // namespace adit
