#include "mission/supervisor.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "base/check.h"
#include "base/reason_text.h"

namespace adit {
namespace {

using S = MissionState;

// The three things a step reads and writes, bundled so each rule is a short function.
struct Step {
  SupervisorState& s;
  const Observation& obs;
  const SupervisorParams& p;
  SupervisorOutput& out;
};

bool Started(S state) { return state != S::kIdle; }
bool Live(S state) { return Started(state) && !IsTerminal(state); }
bool Exploring(S state) { return state == S::kExplore || state == S::kScan; }

void RaiseEvent(Step& st, const char* name, std::string detail) {
  st.out.events.push_back(Event{name, std::move(detail)});
}

// Entry actions live here so that every way into a state sets it up the same way.
void ChangeTo(Step& st, S to, TransitionId id, std::string reason) {
  const S from = st.s.state;
  ADIT_CHECK(IsAllowedTransition(from, to));
  st.out.changes.push_back(StateChange{from, to, std::move(reason)});
  st.out.transition_ids.push_back(id);
  st.s.state = to;
  if (to == S::kBlocked) {
    st.s.resume_state = from;
    st.s.laser_frames_in_row = 0;
  }
  if (from == S::kBlocked) st.s.blocked_by_terrain = st.s.blocked_behind = false;
  if (to == S::kScan) {
    st.s.scan_start_us = st.obs.time_us;
    st.s.tilt_frames = 0;
    st.s.tilt_direction = 0;
  }
}

// T4-T8: explore and scan drive out now; blocked drives out once the block lifts.
void RequestRetract(Step& st, TransitionId id, const std::string& reason) {
  if (Exploring(st.s.state)) {
    ChangeTo(st, S::kRetract, id, reason);
  } else if (st.s.state == S::kBlocked && st.s.resume_state != S::kRetract) {
    RaiseEvent(st, "resume_target_changed",
               std::string("resume ") + MissionStateName(st.s.resume_state) + " -> retract (" +
                   TransitionIdName(id) + "): " + reason);
    st.s.resume_state = S::kRetract;
  }
}

void UpdateHeartbeat(Step& st) {
  const TimeUs now = st.obs.time_us;
  const TimeUs period = st.p.heartbeat_period_us;
  if (!st.s.next_heartbeat_us) {
    st.out.heartbeat_due = true;
    st.s.next_heartbeat_us = now + period;
  } else if (now >= *st.s.next_heartbeat_us) {
    // Stay on the grid start + k * period however sparse the frames are.
    st.out.heartbeat_due = true;
    *st.s.next_heartbeat_us += period * (1 + (now - *st.s.next_heartbeat_us) / period);
  }
}

void UpdateGas(Step& st) {
  if (st.obs.gas) {
    const double ch4 = st.obs.gas->ch4_pct;
    st.s.ch4_pct = ch4;
    st.s.gas_us = st.obs.time_us;
    const std::string level = "methane " + Fixed2(ch4) + " %";
    if (!st.s.ch4_warning_active && ch4 >= st.p.ch4_warning_pct) {
      st.s.ch4_warning_active = true;
      RaiseEvent(st, "methane_warning", level + " >= " + Fixed2(st.p.ch4_warning_pct) + " %");
    } else if (st.s.ch4_warning_active &&
               ch4 < st.p.ch4_warning_pct - st.p.ch4_warning_hysteresis_pct) {
      st.s.ch4_warning_active = false;
      RaiseEvent(st, "methane_normal",
                 level + " < " + Fixed2(st.p.ch4_warning_pct - st.p.ch4_warning_hysteresis_pct) +
                     " %");
    }
    if (st.s.gas_fault_active) {
      st.s.gas_fault_active = false;
      RaiseEvent(st, "gas_restored", "gas reading after a gas timeout: " + level);
    }
  }
}

// T13's count: one stroke of the tilt unit, monotonic within tilt_tolerance_rad and without
// a jump of more than 4 line spacings of a minimal sweep (4 (max - min) / tilt_frames_min:
// 8 deg at the defaults, 16 dropped lines of the simulator's). A frame that turns back or
// jumps starts a new stroke: the last lines of the sweep before (still arriving when a new
// scan begins) and the first of the next one would otherwise add up to "both ends reached"
// after a few lines (narrow_passage: 45 frames in 0.6 s, a map that was mostly unknown, a
// false block).
void CountTiltFrame(Step& st) {
  const double tilt = st.obs.tilt_rad;
  SupervisorState& s = st.s;
  const double jump_rad_max =
      4.0 * (st.p.tilt_rad_max - st.p.tilt_rad_min) / static_cast<double>(std::max<std::int64_t>(1, st.p.tilt_frames_min));
  if (s.tilt_frames > 0) {
    const double d = tilt - s.tilt_rad_last;
    if (s.tilt_direction == 0 && std::abs(d) > st.p.tilt_tolerance_rad) s.tilt_direction = d > 0.0 ? 1 : -1;
    if (std::abs(d) > jump_rad_max || (s.tilt_direction != 0 && d * s.tilt_direction < -st.p.tilt_tolerance_rad)) {
      s.tilt_frames = 0;  // turned back: a new stroke
      s.tilt_direction = 0;
    }
  }
  if (s.tilt_frames == 0) s.tilt_rad_seen_min = s.tilt_rad_seen_max = tilt;
  s.tilt_rad_seen_min = std::min(s.tilt_rad_seen_min, tilt);
  s.tilt_rad_seen_max = std::max(s.tilt_rad_seen_max, tilt);
  s.tilt_rad_last = tilt;
  ++s.tilt_frames;
}

void UpdateLaserAndTilt(Step& st) {
  const TimeUs now = st.obs.time_us;
  if (st.obs.horizontal_laser_frame) {
    const bool in_row = st.s.laser_us && now - *st.s.laser_us <= st.p.laser_timeout_us;
    st.s.laser_frames_in_row = in_row ? st.s.laser_frames_in_row + 1 : 1;
    st.s.laser_us = now;
  }
  if (st.obs.tilt_frame && st.s.state == S::kScan) CountTiltFrame(st);
  if (Started(st.s.state) && !st.s.start_pose && st.obs.pose) st.s.start_pose = st.obs.pose;
}

// Time since the latest reading of a sensor, or since start if it has never spoken. A
// reading from before the start counts: a sensor silent for an hour in idle is not healthy
// just because the operator pressed start.
TimeUs SilentFor(const Step& st, const std::optional<TimeUs>& last_us) {
  return st.obs.time_us - (last_us ? *last_us : st.s.start_us);
}

std::string LaserSilence(const Step& st) {
  return "no horizontal laser frame for " + Seconds2(SilentFor(st, st.s.laser_us)) + " s > " +
         Seconds2(st.p.laser_timeout_us) + " s";
}

// T1 with its guard: no start into air that would make it retract at once
// (30 CFR 57.22306(b)(2): prevent starting at the retract level).
void OnStart(Step& st) {
  if (st.s.ch4_pct && *st.s.ch4_pct >= st.p.ch4_retract_pct) {
    RaiseEvent(st, "start_refused", "methane " + Fixed2(*st.s.ch4_pct) + " % >= " +
                                        Fixed2(st.p.ch4_retract_pct) + " %");
    return;
  }
  st.s.start_us = st.obs.time_us;
  st.s.start_odometer_m = st.obs.odometer_m;
  st.s.scan_odometer_m = st.obs.odometer_m;
  st.s.start_pose = st.obs.pose;
  ChangeTo(st, S::kExplore, TransitionId::kT1Start, "operator start");
}

// T11: resume only once the cause of the block has gone (a fresh laser frame).
void OnResume(Step& st) {
  const TimeUs silent_us = SilentFor(st, st.s.laser_us);
  if (st.s.laser_us && silent_us <= st.p.laser_timeout_us) {
    ChangeTo(st, st.s.resume_state, TransitionId::kT11OperatorResume,
             "operator resume: horizontal laser frame " + Seconds2(silent_us) + " s ago");
  } else {
    RaiseEvent(st, "resume_refused", LaserSilence(st));
  }
}

void HandleOperator(Step& st) {
  if (!st.obs.operator_action) return;
  const OperatorAction action = *st.obs.operator_action;
  const S state = st.s.state;
  if (action == OperatorAction::kStart && state == S::kIdle) {
    OnStart(st);
  } else if (action == OperatorAction::kAbort && !IsTerminal(state)) {
    ChangeTo(st, S::kAborted, TransitionId::kT2OperatorAbort, "operator abort");
  } else if (action == OperatorAction::kReturn && (Exploring(state) || state == S::kBlocked)) {
    RequestRetract(st, TransitionId::kT8OperatorReturn, "operator return");
  } else if (action == OperatorAction::kResume && state == S::kBlocked) {
    OnResume(st);
  } else {
    RaiseEvent(st, "operator_ignored", std::string(OperatorActionName(action)) + " in " +
                                           MissionStateName(state) + " has no effect");
  }
}

void CheckMethane(Step& st) {
  if (!st.s.ch4_pct || IsTerminal(st.s.state)) return;
  const double ch4 = *st.s.ch4_pct;
  const std::string level = "methane " + Fixed2(ch4) + " % >= ";
  if (ch4 >= st.p.ch4_abort_pct) {  // T3, from idle too: de-energise whatever the state
    ChangeTo(st, S::kAborted, TransitionId::kT3MethaneAbort,
             level + Fixed2(st.p.ch4_abort_pct) + " %: de-energise");
  } else if (ch4 >= st.p.ch4_retract_pct) {
    RequestRetract(st, TransitionId::kT4MethaneRetract, level + Fixed2(st.p.ch4_retract_pct) + " %");
  }
}

void CheckGasWatchdogAndBudget(Step& st) {
  if (!Live(st.s.state)) return;
  const TimeUs gas_silent_us = SilentFor(st, st.s.gas_us);
  if (st.p.gas_watchdog_enabled && gas_silent_us > st.p.gas_timeout_us) {
    const std::string why = "no gas reading for " + Seconds2(gas_silent_us) + " s > " +
                            Seconds2(st.p.gas_timeout_us) + " s";
    if (!st.s.gas_fault_active) {
      st.s.gas_fault_active = true;
      RaiseEvent(st, "gas_timeout", why);
    }
    RequestRetract(st, TransitionId::kT5GasTimeout, why);
  }
  const TimeUs elapsed_us = st.obs.time_us - st.s.start_us;
  if (elapsed_us >= st.p.mission_time_us_max) {
    RequestRetract(st, TransitionId::kT6TimeBudget, "mission time " + Seconds2(elapsed_us) +
                                                        " s >= " + Seconds2(st.p.mission_time_us_max) + " s");
  }
  const double driven_m = st.obs.odometer_m - st.s.start_odometer_m;
  if (driven_m >= st.p.mission_distance_m_max) {
    RequestRetract(st, TransitionId::kT7DistanceBudget, "driven " + Fixed2(driven_m) + " m >= " +
                                                            Fixed2(st.p.mission_distance_m_max) + " m");
  }
}

void CheckLaser(Step& st) {
  const S state = st.s.state;
  if (state == S::kExplore || state == S::kScan || state == S::kRetract) {
    if (SilentFor(st, st.s.laser_us) > st.p.laser_timeout_us) {
      ChangeTo(st, S::kBlocked, TransitionId::kT9LaserTimeout, LaserSilence(st));
    }
  } else if (state == S::kBlocked && !st.s.blocked_by_terrain && !st.s.blocked_behind && st.obs.horizontal_laser_frame &&
             st.s.laser_frames_in_row >= st.p.laser_resume_frames) {
    ChangeTo(st, st.s.resume_state, TransitionId::kT10LaserBack,
             "horizontal laser back: " + std::to_string(st.s.laser_frames_in_row) +
                 " frames in a row >= " + std::to_string(st.p.laser_resume_frames));
  }
}

std::string TiltProgress(const Step& st) {
  std::string text = std::to_string(st.s.tilt_frames) + " of " +
                     std::to_string(st.p.tilt_frames_min) + " tilt frames";
  if (st.s.tilt_frames > 0) {
    text += ", tilt " + Fixed2(st.s.tilt_rad_seen_min) + " .. " + Fixed2(st.s.tilt_rad_seen_max) +
            " rad";
  }
  return text;
}

void CheckScan(Step& st) {
  if (st.s.state == S::kExplore) {
    const double since_scan_m = st.obs.odometer_m - st.s.scan_odometer_m;
    if (since_scan_m >= st.p.scan_interval_m) {
      ChangeTo(st, S::kScan, TransitionId::kT12ScanDue,
               "driven " + Fixed2(since_scan_m) + " m since the last scan >= " +
                   Fixed2(st.p.scan_interval_m) + " m");
    } else if (!st.obs.path_wanted.empty()) {
      ChangeTo(st, S::kScan, TransitionId::kT12ScanDue, "no path ahead: " + st.obs.path_wanted);
    }
    return;
  }
  if (st.s.state != S::kScan) return;
  const bool swept = st.s.tilt_frames >= st.p.tilt_frames_min &&
                     st.s.tilt_rad_seen_min <= st.p.tilt_rad_min + st.p.tilt_tolerance_rad &&
                     st.s.tilt_rad_seen_max >= st.p.tilt_rad_max - st.p.tilt_tolerance_rad;
  const TimeUs in_scan_us = st.obs.time_us - st.s.scan_start_us;
  if (swept) {
    st.s.scan_odometer_m = st.obs.odometer_m;
    ChangeTo(st, S::kExplore, TransitionId::kT13ScanComplete,
             "tilt sweep complete: " + TiltProgress(st));
  } else if (in_scan_us >= st.p.scan_timeout_us) {
    const std::string why = "scan timeout " + Seconds2(in_scan_us) + " s >= " +
                            Seconds2(st.p.scan_timeout_us) + " s: " + TiltProgress(st);
    RaiseEvent(st, "scan_timeout", why);
    st.s.scan_odometer_m = st.obs.odometer_m;
    ChangeTo(st, S::kExplore, TransitionId::kT14ScanTimeout, why);
  }
}

void CheckExit(Step& st) {
  if (st.s.state != S::kRetract) return;
  if (st.s.start_pose && st.obs.pose) {
    const double dx_m = st.obs.pose->x_m - st.s.start_pose->x_m;
    const double dy_m = st.obs.pose->y_m - st.s.start_pose->y_m;
    const double from_start_m = std::sqrt(dx_m * dx_m + dy_m * dy_m);
    if (from_start_m <= st.p.exit_radius_m) {
      ChangeTo(st, S::kExited, TransitionId::kT15Exit,
               Fixed2(from_start_m) + " m from the start <= " + Fixed2(st.p.exit_radius_m) + " m");
      return;
    }
  }
  if (st.obs.route_start_reached) {
    ChangeTo(st, S::kExited, TransitionId::kT15Exit, "the route back reached its first breadcrumb");
  }
}

// T18: the way back is blocked (the core's reflex has held the retract). Nothing the vehicle
// can do on its own undoes that: it waits, brakes on, for the operator (T11) or the end.
void CheckRetractBlocked(Step& st) {
  if (st.s.state != S::kRetract || st.obs.retract_blocked.empty()) return;
  ChangeTo(st, S::kBlocked, TransitionId::kT18RetractBlocked, "retract blocked: " + st.obs.retract_blocked);
  st.s.blocked_behind = true;
}

// T17: out of a terrain block once the horizontal laser speaks (the reflex needs it).
void CheckDriveOut(Step& st) {
  if (st.s.state != S::kBlocked || !st.s.blocked_by_terrain) return;
  const TimeUs silent_us = SilentFor(st, st.s.laser_us);
  if (st.s.laser_us && silent_us <= st.p.laser_timeout_us) {
    ChangeTo(st, S::kRetract, TransitionId::kT17DriveOut,
             "blocked by the terrain ahead: drive out (horizontal laser frame " + Seconds2(silent_us) + " s ago)");
  }
}

}  // namespace

bool BlockOnTerrain(SupervisorState& state, const Observation& obs, const std::string& why,
                    SupervisorOutput* out) {
  if (state.state != S::kExplore) return false;
  SupervisorParams unused;  // ChangeTo reads no params
  Step st{state, obs, unused, *out};
  ChangeTo(st, S::kBlocked, TransitionId::kT16NoPathAhead, "no path ahead: " + why);
  state.resume_state = S::kRetract;
  state.blocked_by_terrain = true;
  out->tilt_scan_request = false;
  return true;
}

SupervisorOutput StepSupervisor(SupervisorState& state, const Observation& obs,
                                const SupervisorParams& params) {
  ADIT_CHECK(params.IsValid(nullptr));
  SupervisorOutput out;
  Step st{state, obs, params, out};
  UpdateHeartbeat(st);            // 1.
  UpdateGas(st);                  // 2. sensor latches
  UpdateLaserAndTilt(st);
  HandleOperator(st);             // 3. T1, T2, T8, T11
  CheckMethane(st);               // 4. T3, T4
  CheckGasWatchdogAndBudget(st);  // 5. T5, T6, T7
  CheckLaser(st);                 // 6. T9, T10
  CheckScan(st);                  // 7. T12, T13, T14
  CheckExit(st);                  // 8. T15
  CheckRetractBlocked(st);        //    T18
  CheckDriveOut(st);              // 9. T17
  out.tilt_scan_request = state.state == S::kScan;
  ADIT_CHECK(out.changes.size() == out.transition_ids.size());
  return out;
}

}  // namespace adit
