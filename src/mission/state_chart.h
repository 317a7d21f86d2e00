// The mission state chart of docs/state-chart.md as data: the transition ids, which
// (from, to) pairs the chart allows, and what each state lets the vehicle do. The
// supervisor emits only allowed changes; the core's fuzzer checks every change it sees
// against IsAllowedTransition, so the chart, the code and the doc cannot drift apart.
#pragma once

#include <cstdint>

#include "base/step_output.h"

namespace adit {

// One id per row of the transition table in docs/state-chart.md. Values are stable.
enum class TransitionId : std::uint8_t {
  kT1Start = 1,             // idle -> explore: operator start
  kT2OperatorAbort = 2,     // any non-terminal -> aborted: operator abort
  kT3MethaneAbort = 3,      // any non-terminal -> aborted: CH4 >= ch4_abort_pct
  kT4MethaneRetract = 4,    // explore, scan -> retract: CH4 >= ch4_retract_pct
  kT5GasTimeout = 5,        // explore, scan -> retract: gas watchdog
  kT6TimeBudget = 6,        // explore, scan -> retract: mission time spent
  kT7DistanceBudget = 7,    // explore, scan -> retract: mission distance spent
  kT8OperatorReturn = 8,    // explore, scan -> retract: operator return
  kT9LaserTimeout = 9,      // explore, scan, retract -> blocked: laser watchdog
  kT10LaserBack = 10,       // blocked -> resume state: laser frames back
  kT11OperatorResume = 11,  // blocked -> resume state: operator resume, cause cleared
  kT12ScanDue = 12,         // explore -> scan: scan_interval_m driven
  kT13ScanComplete = 13,    // scan -> explore: tilt sweep complete
  kT14ScanTimeout = 14,     // scan -> explore: scan_timeout_us spent
  kT15Exit = 15,            // retract -> exited: back within exit_radius_m of the start
  kT16NoPathAhead = 16,     // explore -> blocked: the plan after a sweep failed (core's navigator)
  kT17DriveOut = 17,        // blocked -> retract: blocked by the terrain ahead, laser working
  kT18RetractBlocked = 18,  // retract -> blocked: the reflex has held the retract (a fall behind)
};

constexpr int kTransitionCount = 18;

// "T1" ... "T17", as used in the doc and the test names.
const char* TransitionIdName(TransitionId id);

// True when the chart has a transition from `from` to `to` (from != to).
bool IsAllowedTransition(MissionState from, MissionState to);

// exited and aborted: no transition leaves them.
bool IsTerminal(MissionState state);

// True in explore and retract, the only states whose command may have non-zero speed;
// idle, scan, blocked, exited and aborted command speed 0 with the brakes on.
bool StateAllowsMotion(MissionState state);

}  // namespace adit
