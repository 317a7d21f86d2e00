// Tests of the mission supervisor, one TEST_CASE per transition of docs/state-chart.md
// (named by its id), plus the events and the guards that must not fire. Each test drives
// the supervisor through the Harness with hand-chosen figures just either side of a
// threshold and compares states, transition ids and reason sentences exactly.
#include <catch2/catch.hpp>

#include "mission/supervisor.h"
#include "supervisor_harness.h"

namespace adit {
namespace {

using testing::EventDetail;
using testing::HasEvent;
using testing::Harness;
using S = MissionState;
using T = TransitionId;

void ExpectChange(const SupervisorOutput& out, S from, S to, T id, const std::string& reason) {
  REQUIRE(out.changes.size() == 1);
  REQUIRE(out.transition_ids.size() == 1);
  CHECK(out.changes[0].from == from);
  CHECK(out.changes[0].to == to);
  CHECK(out.transition_ids[0] == id);
  CHECK(out.changes[0].reason == reason);
}

// Explore -> scan by driving scan_interval_m (T12).
void EnterScan(Harness& h) {
  h.Start();
  h.Drive(h.params().scan_interval_m);
  REQUIRE(h.mission_state() == S::kScan);
}

// Explore -> blocked by 1.1 s of laser silence with the gas still talking (T9).
void EnterBlocked(Harness& h) {
  h.Gas(0.1, 600'000);
  const SupervisorOutput out = h.Gas(0.1, 600'000);
  REQUIRE(h.mission_state() == S::kBlocked);
  REQUIRE(out.transition_ids.back() == T::kT9LaserTimeout);
}

TEST_CASE("T1 operator start: idle -> explore, budget counted from start") {
  Harness h;
  h.KeepAlive(3'600'000'000);  // an hour idle must not count against the time budget
  REQUIRE(h.mission_state() == S::kIdle);
  ExpectChange(h.Operator(OperatorAction::kStart), S::kIdle, S::kExplore, T::kT1Start,
               "operator start");
  CHECK(h.state().start_us == h.now_us());
  CHECK(h.state().start_odometer_m == 100.0);
  REQUIRE(h.state().start_pose.has_value());
  CHECK(h.state().start_pose->x_m == 10.0);
}

TEST_CASE("T1 guard: no start at or above the retract level of methane") {
  Harness h;
  h.Gas(1.50);
  const SupervisorOutput refused = h.Operator(OperatorAction::kStart);
  CHECK(refused.changes.empty());
  CHECK(EventDetail(refused, "start_refused") == "methane 1.50 % >= 1.50 %");
  CHECK(h.mission_state() == S::kIdle);
  h.Gas(1.49);
  CHECK(h.Operator(OperatorAction::kStart).transition_ids == std::vector<T>{T::kT1Start});
}

TEST_CASE("T1 guard: start outside idle is ignored") {
  Harness h;
  h.Start();
  const SupervisorOutput out = h.Operator(OperatorAction::kStart);
  CHECK(out.changes.empty());
  CHECK(EventDetail(out, "operator_ignored") == "start in explore has no effect");
}

TEST_CASE("T2 operator abort from every non-terminal state") {
  SECTION("idle") {
    Harness h;
    ExpectChange(h.Operator(OperatorAction::kAbort), S::kIdle, S::kAborted,
                 T::kT2OperatorAbort, "operator abort");
  }
  SECTION("explore") {
    Harness h;
    h.Start();
    ExpectChange(h.Operator(OperatorAction::kAbort), S::kExplore, S::kAborted,
                 T::kT2OperatorAbort, "operator abort");
  }
  SECTION("scan") {
    Harness h;
    EnterScan(h);
    ExpectChange(h.Operator(OperatorAction::kAbort), S::kScan, S::kAborted,
                 T::kT2OperatorAbort, "operator abort");
  }
  SECTION("blocked") {
    Harness h;
    h.Start();
    EnterBlocked(h);
    ExpectChange(h.Operator(OperatorAction::kAbort), S::kBlocked, S::kAborted,
                 T::kT2OperatorAbort, "operator abort");
  }
  SECTION("retract") {
    Harness h;
    h.Start();
    h.Drive(4.0);  // beyond the exit radius, or the return would end in exited (T15)
    h.Operator(OperatorAction::kReturn);
    ExpectChange(h.Operator(OperatorAction::kAbort), S::kRetract, S::kAborted,
                 T::kT2OperatorAbort, "operator abort");
  }
}

TEST_CASE("T2 guard: abort in exited or aborted does nothing") {
  Harness h;
  h.Start();
  h.Operator(OperatorAction::kReturn);  // retract at the start: exits at once (T15)
  REQUIRE(h.mission_state() == S::kExited);
  const SupervisorOutput out = h.Operator(OperatorAction::kAbort);
  CHECK(out.changes.empty());
  CHECK(h.mission_state() == S::kExited);
  CHECK(EventDetail(out, "operator_ignored") == "abort in exited has no effect");

  Harness a;
  a.Operator(OperatorAction::kAbort);
  CHECK(a.Operator(OperatorAction::kAbort).changes.empty());
  CHECK(a.Gas(5.0).changes.empty());  // not even methane leaves a terminal state
  CHECK(a.Operator(OperatorAction::kStart).changes.empty());
  CHECK(a.mission_state() == S::kAborted);
}

TEST_CASE("T3 methane at the abort level: de-energise from any non-terminal state") {
  SECTION("explore, exactly 2.00 %") {
    Harness h;
    h.Start();
    ExpectChange(h.Gas(2.0), S::kExplore, S::kAborted, T::kT3MethaneAbort,
                 "methane 2.00 % >= 2.00 %: de-energise");
  }
  SECTION("idle") {
    Harness h;
    ExpectChange(h.Gas(2.37), S::kIdle, S::kAborted, T::kT3MethaneAbort,
                 "methane 2.37 % >= 2.00 %: de-energise");
  }
  SECTION("blocked") {
    Harness h;
    h.Start();
    EnterBlocked(h);
    CHECK(h.Gas(2.01).transition_ids == std::vector<T>{T::kT3MethaneAbort});
  }
  SECTION("1.99 % retracts, does not abort") {
    Harness h;
    h.Start();
    h.pose().x_m += 10.0;  // away from the start, or T15 would follow at once
    CHECK(h.Gas(1.99).transition_ids == std::vector<T>{T::kT4MethaneRetract});
  }
}

TEST_CASE("T4 methane at the retract level: explore and scan retract") {
  SECTION("explore, exactly 1.50 %") {
    Harness h;
    h.Start();
    h.Drive(1.0);  // away from the start, or T15 would follow at once
    h.pose().x_m += 5.0;
    ExpectChange(h.Gas(1.5), S::kExplore, S::kRetract, T::kT4MethaneRetract,
                 "methane 1.50 % >= 1.50 %");
  }
  SECTION("scan") {
    Harness h;
    EnterScan(h);
    ExpectChange(h.Gas(1.62), S::kScan, S::kRetract, T::kT4MethaneRetract,
                 "methane 1.62 % >= 1.50 %");
  }
}

TEST_CASE("T4 guard: 1.49 % methane does not retract") {
  Harness h;
  h.Start();
  CHECK(h.Gas(1.49).changes.empty());
  CHECK(h.KeepAlive(1'000'000).empty());
  CHECK(h.mission_state() == S::kExplore);
}

TEST_CASE("T4 in blocked: the resume state becomes retract, the vehicle stays put") {
  Harness h;
  h.Start();
  h.Drive(4.0);
  EnterBlocked(h);
  REQUIRE(h.state().resume_state == S::kExplore);
  const SupervisorOutput out = h.Gas(1.6);
  CHECK(out.changes.empty());
  CHECK(EventDetail(out, "resume_target_changed") ==
        "resume explore -> retract (T4): methane 1.60 % >= 1.50 %");
  CHECK(h.state().resume_state == S::kRetract);
  CHECK_FALSE(HasEvent(h.Gas(1.7), "resume_target_changed"));  // said once
  h.Laser(100'000);
  h.Laser(100'000);
  ExpectChange(h.Laser(100'000), S::kBlocked, S::kRetract, T::kT10LaserBack,
               "horizontal laser back: 3 frames in a row >= 3");
}

TEST_CASE("Events: methane_warning once on crossing 1.00 %, methane_normal below 0.90 %") {
  Harness h;
  CHECK_FALSE(HasEvent(h.Gas(0.99), "methane_warning"));
  CHECK(EventDetail(h.Gas(1.0), "methane_warning") == "methane 1.00 % >= 1.00 %");
  CHECK(h.Gas(1.2).events.empty());               // still above: no second warning
  CHECK(h.Gas(0.95).events.empty());              // inside the hysteresis band
  CHECK(h.Gas(0.90).events.empty());              // 0.90 is not below 0.90
  CHECK(EventDetail(h.Gas(0.89), "methane_normal") == "methane 0.89 % < 0.90 %");
  CHECK(h.Gas(0.5).events.empty());
  CHECK(HasEvent(h.Gas(1.1), "methane_warning"));  // a new crossing warns again
  CHECK(h.mission_state() == S::kIdle);            // events only: no state change
}

TEST_CASE("T5 gas watchdog: silence longer than gas_timeout_us retracts") {
  Harness h;
  h.Start();  // the last gas reading came 1 ms before the start step
  h.pose().x_m += 10.0;
  // Laser only from here: the gas stays silent.
  for (int i = 0; i < 49; ++i) h.Laser(100'000);
  CHECK(h.Laser(99'000).changes.empty());  // 1 ms + 4.9 s + 99 ms = 5.000 s: not longer
  const SupervisorOutput out = h.Laser(1);
  ExpectChange(out, S::kExplore, S::kRetract, T::kT5GasTimeout,
               "no gas reading for 5.00 s > 5.00 s");
  CHECK(EventDetail(out, "gas_timeout") == "no gas reading for 5.00 s > 5.00 s");
  CHECK(h.Laser(100'000).events.empty());  // the fault is raised once
  CHECK(EventDetail(h.Gas(0.1), "gas_restored") == "gas reading after a gas timeout: methane 0.10 %");
  CHECK(h.mission_state() == S::kRetract);  // a retract is never undone
}

TEST_CASE("T5 guard: the gas watchdog can be disabled, and does not run in idle") {
  Harness idle;
  for (int i = 0; i < 100; ++i) idle.Laser(100'000);
  CHECK(idle.mission_state() == S::kIdle);

  SupervisorParams params;
  params.gas_watchdog_enabled = false;
  Harness h(params);
  h.Start();
  std::vector<StateChange> changes;
  for (int i = 0; i < 100; ++i) {
    const SupervisorOutput out = h.Laser(100'000);
    changes.insert(changes.end(), out.changes.begin(), out.changes.end());
  }
  CHECK(changes.empty());
  CHECK(h.mission_state() == S::kExplore);
}

TEST_CASE("T5 in blocked: the gas fault changes the resume state") {
  Harness h;
  h.Start();
  h.Tick(1'100'000);  // laser silent: blocked
  REQUIRE(h.mission_state() == S::kBlocked);
  const SupervisorOutput out = h.Tick(4'000'000);  // gas silent for 5.1 s
  CHECK(out.changes.empty());
  CHECK(HasEvent(out, "gas_timeout"));
  CHECK(h.state().resume_state == S::kRetract);
}

TEST_CASE("T6 time budget: retract once mission_time_us_max has passed since start") {
  SupervisorParams params;
  params.mission_time_us_max = 10 * kUsPerSecond;
  Harness h(params);
  h.Start();
  h.pose().x_m += 20.0;
  CHECK(h.KeepAlive(9'900'000).empty());
  CHECK(h.Alive(99'000).changes.empty());  // 9.999 s since the start step
  ExpectChange(h.Alive(1'000), S::kExplore, S::kRetract, T::kT6TimeBudget,
               "mission time 10.00 s >= 10.00 s");
}

TEST_CASE("T7 distance budget: retract once mission_distance_m_max has been driven") {
  SupervisorParams params;
  params.mission_distance_m_max = 12.0;
  params.scan_interval_m = 100.0;  // no scans in the way
  Harness h(params);
  h.Start();
  CHECK(h.Drive(11.75).changes.empty());  // binary-exact figures: the odometer sums exactly
  ExpectChange(h.Drive(0.25), S::kExplore, S::kRetract, T::kT7DistanceBudget,
               "driven 12.00 m >= 12.00 m");
}

TEST_CASE("T8 operator return: explore and scan retract, blocked changes its resume state") {
  SECTION("explore") {
    Harness h;
    h.Start();
    h.Drive(4.0);
    ExpectChange(h.Operator(OperatorAction::kReturn), S::kExplore, S::kRetract,
                 T::kT8OperatorReturn, "operator return");
  }
  SECTION("scan") {
    Harness h;
    EnterScan(h);
    ExpectChange(h.Operator(OperatorAction::kReturn), S::kScan, S::kRetract,
                 T::kT8OperatorReturn, "operator return");
  }
  SECTION("blocked") {
    Harness h;
    h.Start();
    h.Drive(4.0);
    EnterBlocked(h);
    const SupervisorOutput out = h.Operator(OperatorAction::kReturn);
    CHECK(out.changes.empty());
    CHECK(EventDetail(out, "resume_target_changed") ==
          "resume explore -> retract (T8): operator return");
  }
  SECTION("idle: ignored") {
    Harness h;
    const SupervisorOutput out = h.Operator(OperatorAction::kReturn);
    CHECK(out.changes.empty());
    CHECK(EventDetail(out, "operator_ignored") == "return in idle has no effect");
  }
}

TEST_CASE("T9 laser watchdog: explore, scan and retract block after laser_timeout_us") {
  SECTION("explore: 1.00 s is not longer than 1.00 s, 1.01 s is") {
    Harness h;
    h.Start();  // the laser frame came 1 ms before the start step
    CHECK(h.Gas(0.1, 999'000).changes.empty());
    ExpectChange(h.Gas(0.1, 10'000), S::kExplore, S::kBlocked, T::kT9LaserTimeout,
                 "no horizontal laser frame for 1.01 s > 1.00 s");
    CHECK(h.state().resume_state == S::kExplore);
  }
  SECTION("scan") {
    Harness h;
    EnterScan(h);
    CHECK(h.Gas(0.1, 1'100'000).transition_ids == std::vector<T>{T::kT9LaserTimeout});
    CHECK(h.state().resume_state == S::kScan);
  }
  SECTION("retract") {
    Harness h;
    h.Start();
    h.Drive(4.0);
    h.Operator(OperatorAction::kReturn);
    CHECK(h.Gas(0.1, 1'100'000).transition_ids == std::vector<T>{T::kT9LaserTimeout});
    CHECK(h.state().resume_state == S::kRetract);
  }
  SECTION("idle: no watchdog before start") {
    Harness h;
    CHECK(h.Tick(60'000'000).changes.empty());
  }
}

TEST_CASE("T10 laser back: laser_resume_frames frames in a row lift the block") {
  Harness h;
  h.Start();
  h.Drive(4.0);
  EnterBlocked(h);
  CHECK(h.Laser(100'000).changes.empty());
  CHECK(h.state().laser_frames_in_row == 1);
  CHECK(h.Laser(1'100'000).changes.empty());  // too far apart: the count starts again
  CHECK(h.state().laser_frames_in_row == 1);
  CHECK(h.Laser(100'000).changes.empty());
  ExpectChange(h.Laser(100'000), S::kBlocked, S::kExplore, T::kT10LaserBack,
               "horizontal laser back: 3 frames in a row >= 3");
}

TEST_CASE("T11 operator resume: only once the cause has cleared") {
  Harness h;
  h.Start();
  h.Drive(4.0);
  EnterBlocked(h);
  const SupervisorOutput refused = h.Operator(OperatorAction::kResume);
  CHECK(refused.changes.empty());
  CHECK(EventDetail(refused, "resume_refused") == "no horizontal laser frame for 1.20 s > 1.00 s");
  h.Laser(100'000);  // one frame: not enough for T10, enough for the operator
  REQUIRE(h.mission_state() == S::kBlocked);
  ExpectChange(h.Operator(OperatorAction::kResume, 50'000), S::kBlocked, S::kExplore,
               T::kT11OperatorResume, "operator resume: horizontal laser frame 0.05 s ago");
}

TEST_CASE("T11 guard: resume outside blocked is ignored") {
  Harness h;
  h.Start();
  const SupervisorOutput out = h.Operator(OperatorAction::kResume);
  CHECK(out.changes.empty());
  CHECK(EventDetail(out, "operator_ignored") == "resume in explore has no effect");
}

TEST_CASE("T12 scan due: explore -> scan every scan_interval_m, with a tilt-scan request") {
  Harness h;
  h.Start();
  const SupervisorOutput short_of = h.Drive(4.984375);  // 5 m - 1/64 m, binary-exact
  CHECK(short_of.changes.empty());
  CHECK_FALSE(short_of.tilt_scan_request);
  const SupervisorOutput due = h.Drive(0.015625);
  ExpectChange(due, S::kExplore, S::kScan, T::kT12ScanDue,
               "driven 5.00 m since the last scan >= 5.00 m");
  CHECK(due.tilt_scan_request);
  CHECK(h.Alive(100'000).tilt_scan_request);  // a level: every step in scan
}

// Sends `count` tilt frames evenly from `from_rad` to `to_rad`; returns the last output.
SupervisorOutput Sweep(Harness& h, int count, double from_rad, double to_rad) {
  SupervisorOutput out;
  for (int i = 0; i < count; ++i) {
    out = h.Tilt(from_rad + (to_rad - from_rad) * i / (count - 1), 50'000);
  }
  return out;
}

TEST_CASE("T13 scan complete: tilt_frames_min frames covering the sweep range") {
  Harness h;
  EnterScan(h);
  // 45 frames from -0.7854 to +0.7854 rad: the last one completes the sweep.
  const SupervisorOutput out = Sweep(h, 45, -0.7854, 0.7854);
  ExpectChange(out, S::kScan, S::kExplore, T::kT13ScanComplete,
               "tilt sweep complete: 45 of 45 tilt frames, tilt -0.79 .. 0.79 rad");
  CHECK_FALSE(out.tilt_scan_request);
  CHECK(h.state().scan_odometer_m == h.odometer_m());  // the next scan is 5 m from here
}

TEST_CASE("T13 guard: too few frames, or a sweep short of an end, does not complete") {
  SECTION("44 frames over the full range") {
    Harness h;
    EnterScan(h);
    CHECK(Sweep(h, 44, -0.7854, 0.7854).changes.empty());
    CHECK(h.mission_state() == S::kScan);
  }
  SECTION("80 frames stopping 2 deg short of the upper end (tolerance 1 deg)") {
    Harness h;
    EnterScan(h);
    CHECK(Sweep(h, 80, -0.7854, 0.7854 - 0.0349).changes.empty());
    CHECK(h.mission_state() == S::kScan);
  }
  SECTION("tilt frames outside scan count for nothing") {
    Harness h;
    h.Start();
    Sweep(h, 45, -0.7854, 0.7854);
    h.Drive(5.0);
    REQUIRE(h.mission_state() == S::kScan);
    CHECK(h.state().tilt_frames == 0);
  }
}

TEST_CASE("T14 scan timeout: scan -> explore after scan_timeout_us, with an event") {
  Harness h;
  EnterScan(h);
  Sweep(h, 10, 0.0, 0.3);  // 0.5 s of a stuck sweep
  CHECK(h.KeepAlive(119'400'000).empty());
  const SupervisorOutput out = h.Alive(100'000);  // 0.5 + 119.4 + 0.1 = 120.0 s in scan
  const std::string why =
      "scan timeout 120.00 s >= 120.00 s: 10 of 45 tilt frames, tilt 0.00 .. 0.30 rad";
  ExpectChange(out, S::kScan, S::kExplore, T::kT14ScanTimeout, why);
  CHECK(EventDetail(out, "scan_timeout") == why);
}

TEST_CASE("T9 then T10 back into scan restarts the sweep") {
  Harness h;
  EnterScan(h);
  Sweep(h, 30, -0.7854, 0.2);
  h.Gas(0.1, 1'100'000);
  REQUIRE(h.mission_state() == S::kBlocked);
  for (int i = 0; i < 3; ++i) h.Laser(100'000);
  REQUIRE(h.mission_state() == S::kScan);
  CHECK(h.state().tilt_frames == 0);
  CHECK(Sweep(h, 20, 0.2, 0.7854).changes.empty());  // the old 30 frames do not count
}

TEST_CASE("T15 exit: retract -> exited within exit_radius_m of the start pose") {
  Harness h;
  h.Start();
  h.Drive(4.0);  // 4 m from the start
  h.Operator(OperatorAction::kReturn);
  REQUIRE(h.mission_state() == S::kRetract);
  h.pose().x_m -= 0.99;  // 3.01 m
  CHECK(h.Alive(100'000).changes.empty());
  h.pose().x_m -= 0.01;  // 3.00 m
  ExpectChange(h.Alive(100'000), S::kRetract, S::kExited, T::kT15Exit,
               "3.00 m from the start <= 3.00 m");
}

TEST_CASE("T15 guard: without a pose there is no exit; the start pose may come late") {
  Harness h;
  h.Alive(100'000);
  h.Step(1000, [](Observation& o) {
    o.operator_action = OperatorAction::kStart;
    o.pose.reset();
  });
  REQUIRE(h.mission_state() == S::kExplore);
  CHECK_FALSE(h.state().start_pose.has_value());
  h.Step(1000, [](Observation& o) {
    o.operator_action = OperatorAction::kReturn;
    o.pose.reset();
  });
  REQUIRE(h.mission_state() == S::kRetract);
  CHECK(h.Step(1000, [](Observation& o) { o.horizontal_laser_frame = true; o.pose.reset(); })
            .changes.empty());
  // The first pose after start becomes the start pose: the vehicle is there, so it exits.
  CHECK(h.Alive(1000).transition_ids == std::vector<T>{T::kT15Exit});
}

TEST_CASE("Several changes in one step are chained and listed in order") {
  Harness h;
  h.Start();
  h.Drive(4.0);
  EnterBlocked(h);
  h.Operator(OperatorAction::kReturn);  // resume state: retract
  h.pose().x_m -= 4.0;                  // pushed back to the start while blocked
  h.Laser(100'000);
  h.Laser(100'000);
  const SupervisorOutput out = h.Laser(100'000);
  CHECK(out.transition_ids == std::vector<T>{T::kT10LaserBack, T::kT15Exit});
  REQUIRE(out.changes.size() == 2);
  CHECK(out.changes[0].to == out.changes[1].from);
  CHECK(h.mission_state() == S::kExited);
}

TEST_CASE("Heartbeat: due on the first step, then on a fixed grid of frame time") {
  Harness h;
  CHECK(h.Tick(0).heartbeat_due);
  CHECK_FALSE(h.Tick(999'999).heartbeat_due);
  CHECK(h.Tick(1).heartbeat_due);            // exactly 1 s after the first
  CHECK_FALSE(h.Tick(500'000).heartbeat_due);
  CHECK(h.Tick(2'000'000).heartbeat_due);    // 3.5 s: one heartbeat for the gap, not three
  CHECK_FALSE(h.Tick(400'000).heartbeat_due);  // 3.9 s: the grid is 4 s, not 4.5 s
  CHECK(h.Tick(100'000).heartbeat_due);        // 4.0 s
}

TEST_CASE("Same observations, same output: the supervisor has no hidden state") {
  auto run = [] {
    Harness h;
    h.Start();
    std::vector<StateChange> changes = h.KeepAlive(500'000);
    for (int i = 0; i < 12; ++i) {
      const SupervisorOutput out = h.Drive(0.5);
      changes.insert(changes.end(), out.changes.begin(), out.changes.end());
    }
    h.Gas(1.55);
    return std::make_pair(changes.size(), h.state().state);
  };
  CHECK(run() == run());
}

}  // namespace
}  // namespace adit
