// The mission supervisor: a pure function of (state, observation, params) that decides
// the mission state -- idle, explore, scan, blocked, retract, exited, aborted -- from the
// operator's commands, the gas readings, the sensor watchdogs, the mission budget and the
// distance driven. The chart it implements, with every transition id, guard, reason text
// and parameter source, is docs/state-chart.md; state_chart.h holds the same table as code.
//
// One step (StepSupervisor), in this fixed order -- earlier rules win:
//   1. heartbeat: due every heartbeat_period_us of frame time, on a fixed grid.
//   2. sensor latches: gas (methane_warning/normal, gas_timeout/restored events),
//      horizontal laser (last frame time, frames in a row), tilt progress (in scan), the
//      start pose (first pose known after start).
//   3. the operator action, if any: T1 start, T2 abort, T8 return, T11 resume.
//   4. methane: T3 abort at ch4_abort_pct, T4 retract at ch4_retract_pct.
//   5. T5 gas watchdog, T6 time budget, T7 distance budget.
//   6. T9 laser watchdog, T10 laser back.
//   7. scans: T12 scan due (distance, or the explore behaviour has no path), T13 sweep
//      complete, T14 scan timeout.
//   8. T15 exit.
//   9. T17 drive out: blocked by the terrain ahead (T16) and the laser working -> retract.
// T16 (explore -> blocked, no path ahead) is not a rule of the step: the core plans after a
// sweep ends (T13, T14) and reports a failed plan with BlockOnTerrain, in the same step.
// A step may make several changes (blocked -T10-> retract -T15-> exited); they are listed
// in order, each is allowed by IsAllowedTransition, and each starts where the last ended.
// Rules that would move the vehicle while it is blocked (T4-T8) change the resume state to
// retract instead: a blocked vehicle has no working laser, so it must not drive.
//
// No clock, no randomness, no printing: time is Observation::time_us. Figures in reasons
// have two decimals (base/reason_text.h), so traces are byte-identical everywhere.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/frame.h"
#include "base/pose2.h"
#include "base/step_output.h"
#include "base/time.h"
#include "mission/mission_params.h"
#include "mission/state_chart.h"

namespace adit {

// What the core saw in one step. Fill every field on every step (ticks included), not
// only on the step of the matching frame: the watchdogs and the budget run on each step.
struct Observation {
  TimeUs time_us = 0;  // the frame's time; must not decrease from step to step
  std::optional<GasReading> gas;                  // set on the step of a gas frame
  std::optional<OperatorAction> operator_action;  // set on the step of an operator frame
  bool horizontal_laser_frame = false;  // a scan of the horizontal laser arrived this step
  bool tilt_frame = false;              // a scan of the tilting laser arrived this step,
  double tilt_rad = 0.0;                // ...at this tilt (TiltScan::tilt_rad)
  // Set by the core while exploring with the planner and no path to follow (none yet, done,
  // lost): why. Non-empty makes T12 ask for a sweep now, whatever the distance.
  std::string path_wanted;
  // Set by the core in retract once the route follower has passed the route's first
  // breadcrumb: T15 fires even if the pose (odometry, drifted) says the start is farther.
  bool route_start_reached = false;
  // Set by the core in retract when the safety reflex has stopped the vehicle without a break
  // for its limit (something behind: a rockfall): why. Non-empty makes T18 block the retract.
  std::string retract_blocked;
  double odometer_m = 0.0;        // path length driven, summed from odometry; never decreases
  std::optional<Pose2> pose;      // latest T_x_base, x one fixed frame (odom or map); nullopt
                                  // until the core has one. Only distances from it are used.
};

// Everything the supervisor remembers between steps, as plain values.
struct SupervisorState {
  MissionState state = MissionState::kIdle;
  MissionState resume_state = MissionState::kExplore;  // where blocked returns to (T10, T11)
  bool blocked_by_terrain = false;   // blocked by T16: only T17 (drive out), T11 or T2/T3 leave it
  bool blocked_behind = false;       // blocked by T18: only T11 (operator resume) or T2/T3 leave it

  TimeUs start_us = 0;               // time of T1
  double start_odometer_m = 0.0;     // odometer at T1: the distance budget counts from here
  std::optional<Pose2> start_pose;   // first pose known at or after T1 (for T15)

  std::optional<double> ch4_pct;     // latest methane reading
  std::optional<TimeUs> gas_us;      // time of the latest gas reading
  bool ch4_warning_active = false;   // between methane_warning and methane_normal
  bool gas_fault_active = false;     // between gas_timeout and gas_restored

  std::optional<TimeUs> laser_us;      // time of the latest horizontal laser frame
  std::int64_t laser_frames_in_row = 0;  // laser frames in blocked, each within laser_timeout_us

  double scan_odometer_m = 0.0;      // odometer at T1 or at the end of the latest scan
  TimeUs scan_start_us = 0;          // time the current scan began
  std::int64_t tilt_frames = 0;      // tilt frames seen in the current scan
  double tilt_rad_seen_min = 0.0;    // tilt range covered in the current scan
  double tilt_rad_seen_max = 0.0;    // (valid when tilt_frames > 0)
  double tilt_rad_last = 0.0;        // the latest tilt frame's tilt in this stroke
  int tilt_direction = 0;            // +1 rising, -1 falling, 0 not yet known

  std::optional<TimeUs> next_heartbeat_us;  // nullopt: the first step is due
};

struct SupervisorOutput {
  std::vector<StateChange> changes;          // in the order made this step
  std::vector<TransitionId> transition_ids;  // parallel to changes: which row of the chart
  std::vector<Event> events;                 // in the order raised this step
  bool tilt_scan_request = false;  // true on every step that ends in scan: sweep the tilt laser
  bool heartbeat_due = false;      // emit a Telemetry heartbeat this step
};

// Advances `state` by one observation. `params` must be valid (ADIT_CHECK).
SupervisorOutput StepSupervisor(SupervisorState& state, const Observation& obs,
                                const SupervisorParams& params);

// T16: the plan after a sweep failed; explore -> blocked with `why`, and the block resumes
// into retract (T17 drives out once the laser works). Appends to `out` (the output of this
// step's StepSupervisor). Outside explore it does nothing and returns false.
bool BlockOnTerrain(SupervisorState& state, const Observation& obs, const std::string& why,
                    SupervisorOutput* out);

}  // namespace adit
