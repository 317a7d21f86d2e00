// Parameters of the mission supervisor (supervisor.h): gas thresholds, watchdogs, the
// mission budget, the scan cadence, the exit rule and the heartbeat. Every figure names
// its source; docs/state-chart.md lists which transition uses which field.
//
// Sources for the methane figures (30 CFR, read 2024 via eCFR / GPO):
//   57.22306(b)   methane monitors (I-A mines): warn at 1.0 %; de-energise at 1.5 %;
//                 de-energise when power to a sensor is interrupted.
//   27.22(b)(2-3) approved methane detectors: warning between 1.0 and 1.5 %; power
//                 shut-off at 2.0 % and above.
//   27.21(a),(f)  equipment must not run unless the monitor works; the system fails safe.
// The defaults warn at 1.0 %, drive out at 1.5 % and de-energise (abort) at 2.0 %, after
// Part 27. A robot in a category I-A metal/nonmetal mine must follow 57.22306 strictly:
// set ch4_abort_pct = 1.5 (abort wins over retract at equal levels).
#pragma once

#include <string>

#include "base/time.h"

namespace adit {

struct SupervisorParams {
  // Methane (percent by volume).
  double ch4_warning_pct = 1.0;             // 30 CFR 57.22306(b)(1), 27.22(b)(2)
  double ch4_warning_hysteresis_pct = 0.1;  // 10 % of the warning level: no event chatter
  double ch4_retract_pct = 1.5;             // 30 CFR 57.22306(b)(2) level; we drive out
  double ch4_abort_pct = 2.0;               // 30 CFR 27.22(b)(3): power shut-off at 2.0 %

  // Watchdogs.
  bool gas_watchdog_enabled = true;             // 30 CFR 27.21(a): fail safe by default
  TimeUs gas_timeout_us = 5 * kUsPerSecond;     // several missed readings of a ~1 Hz sensor
  TimeUs laser_timeout_us = 1 * kUsPerSecond;   // >= 10 missed scans of a 10-75 Hz SICK LMS
  std::int64_t laser_resume_frames = 3;         // one stray scan of a failing laser is no cure

  // Mission budget, counted from the operator start (T1).
  TimeUs mission_time_us_max = 2 * 3600 * kUsPerSecond;  // assumed battery endurance
  double mission_distance_m_max = 3000.0;                // assumed: out-and-back on one charge

  // Stationary 3-D scans.
  double scan_interval_m = 5.0;                   // the ~5 m local-map spacing (ARCHITECTURE §2)
  double tilt_rad_min = -0.7853981633974483;      // -45 deg: assumed tilt range, set per rig
  double tilt_rad_max = 0.7853981633974483;       // +45 deg: assumed tilt range, set per rig
  double tilt_tolerance_rad = 0.0174532925199433; // 1 deg: the tilt encoder may stop short
  std::int64_t tilt_frames_min = 45;              // >= 1 scan per 2 deg over the 90 deg sweep
  TimeUs scan_timeout_us = 120 * kUsPerSecond;    // a generous bound; a sweep that long is broken

  // Exit and heartbeat.
  double exit_radius_m = 3.0;                 // about one vehicle length past the portal line
  TimeUs heartbeat_period_us = 1 * kUsPerSecond;  // operator display refresh

  template <class V>
  void VisitFields(V& v) {
    v.Field("ch4_warning_pct", ch4_warning_pct, "%", "methane_warning event at this CH4 level (30 CFR 57.22306(b)(1))");
    v.Field("ch4_warning_hysteresis_pct", ch4_warning_hysteresis_pct, "%", "methane_normal below warning minus this: no chatter");
    v.Field("ch4_retract_pct", ch4_retract_pct, "%", "retract at this CH4 level (30 CFR 57.22306(b)(2))");
    v.Field("ch4_abort_pct", ch4_abort_pct, "%", "abort (de-energise) at this CH4 level (30 CFR 27.22(b)(3))");
    v.Field("gas_watchdog_enabled", gas_watchdog_enabled, "", "retract when gas readings stop; off only for logs without a gas sensor");
    v.Field("gas_timeout_us", gas_timeout_us, "us", "gas readings older than this are a gas fault (30 CFR 27.21)");
    v.Field("laser_timeout_us", laser_timeout_us, "us", "horizontal laser silent longer than this blocks motion");
    v.Field("laser_resume_frames", laser_resume_frames, "", "laser frames in a row that lift a laser block");
    v.Field("mission_time_us_max", mission_time_us_max, "us", "retract once this much time has passed since start");
    v.Field("mission_distance_m_max", mission_distance_m_max, "m", "retract once this far has been driven since start");
    v.Field("scan_interval_m", scan_interval_m, "m", "distance driven between stationary 3-D scans");
    v.Field("tilt_rad_min", tilt_rad_min, "rad", "tilt sweep lower end (set per rig)");
    v.Field("tilt_rad_max", tilt_rad_max, "rad", "tilt sweep upper end (set per rig)");
    v.Field("tilt_tolerance_rad", tilt_tolerance_rad, "rad", "a sweep end counts as reached within this");
    v.Field("tilt_frames_min", tilt_frames_min, "", "tilt frames a complete sweep has at least");
    v.Field("scan_timeout_us", scan_timeout_us, "us", "give up a sweep after this long in scan");
    v.Field("exit_radius_m", exit_radius_m, "m", "retract ends (exited) within this distance of the start");
    v.Field("heartbeat_period_us", heartbeat_period_us, "us", "telemetry heartbeat period of frame time");
  }
  bool IsValid(std::string* why) const;
};

}  // namespace adit
