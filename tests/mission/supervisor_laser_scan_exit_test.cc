// Tests of the mission supervisor, part 2: the laser watchdog, scans and exit, T9-T15 of
// docs/state-chart.md (each TEST_CASE named by its id), chained changes and the heartbeat.
// Figures sit just either side of each threshold; states, transition ids and reason
// sentences are compared exactly.
#include <catch2/catch.hpp>

#include "mission/supervisor.h"
#include "supervisor_harness.h"

namespace adit {
namespace {

using testing::EnterBlocked;
using testing::EnterScan;
using testing::EventDetail;
using testing::ExpectChange;
using testing::HasEvent;
using testing::Harness;
using S = MissionState;
using T = TransitionId;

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

namespace adit {
namespace {

using S = MissionState;
using T = TransitionId;

TEST_CASE("T12 without the distance: explore with no path asks for a sweep at once") {
  Harness h;
  h.Start();
  const SupervisorOutput out = h.WantPath("path end reached, 0.30 m from it");
  REQUIRE(out.changes.size() == 1);
  CHECK(out.changes[0].to == S::kScan);
  CHECK(out.transition_ids[0] == T::kT12ScanDue);
  CHECK(out.changes[0].reason == "no path ahead: path end reached, 0.30 m from it");
  CHECK(out.tilt_scan_request);
  // In scan the wish changes nothing.
  CHECK(h.WantPath("still none").changes.empty());
}

TEST_CASE("T16 no path ahead, then T17 drive out: explore -> blocked -> retract") {
  Harness h;
  h.Start();
  h.Drive(4.0);  // beyond exit_radius_m, or the retract would exit at once (T15)
  const SupervisorOutput blocked = h.PlanFails("no_goal_reachable: the corridor is unnavigable");
  REQUIRE(blocked.changes.size() == 1);
  CHECK(blocked.transition_ids[0] == T::kT16NoPathAhead);
  CHECK(blocked.changes[0].from == S::kExplore);
  CHECK(blocked.changes[0].to == S::kBlocked);
  CHECK(blocked.changes[0].reason == "no path ahead: no_goal_reachable: the corridor is unnavigable");
  CHECK_FALSE(blocked.tilt_scan_request);
  CHECK(h.state().blocked_by_terrain);
  // The next step with the laser working drives out -- not T10 back to explore.
  const SupervisorOutput out = h.Alive(100'000);
  REQUIRE(out.changes.size() == 1);
  CHECK(out.transition_ids[0] == T::kT17DriveOut);
  CHECK(out.changes[0].to == S::kRetract);
  CHECK_FALSE(h.state().blocked_by_terrain);
}

TEST_CASE("T18 retract blocked: the vehicle waits, brakes on, for the operator; T10 and T17 do not leave it") {
  Harness h;
  h.Start();
  h.Drive(4.0);
  h.PlanFails("no path");
  REQUIRE(h.Alive(100'000).transition_ids.at(0) == T::kT17DriveOut);
  // Outside retract the core's report means nothing.
  Harness exploring;
  exploring.Start();
  CHECK(exploring.RetractBlocked("reflex").changes.empty());
  const SupervisorOutput out = h.RetractBlocked("the reflex has held the retract for 10.00 s: return 0.30 m from the body");
  REQUIRE(out.changes.size() == 1);
  CHECK(out.transition_ids[0] == T::kT18RetractBlocked);
  CHECK(out.changes[0].from == S::kRetract);
  CHECK(out.changes[0].to == S::kBlocked);
  CHECK(out.changes[0].reason == "retract blocked: the reflex has held the retract for 10.00 s: return 0.30 m from the body");
  CHECK(h.state().blocked_behind);
  CHECK(h.state().resume_state == S::kRetract);
  // Laser frames in a row (T10) and a working laser (T17) leave it blocked.
  for (int i = 0; i < 5; ++i) CHECK(h.Alive(100'000).changes.empty());
  CHECK(h.mission_state() == S::kBlocked);
  // The operator may try again (T11): back to retract.
  const SupervisorOutput resumed = h.Operator(OperatorAction::kResume);
  REQUIRE(resumed.changes.size() == 1);
  CHECK(resumed.transition_ids[0] == T::kT11OperatorResume);
  CHECK(resumed.changes[0].to == S::kRetract);
  CHECK_FALSE(h.state().blocked_behind);
}

TEST_CASE("T17 guard: a terrain block with a silent laser waits; BlockOnTerrain outside explore does nothing") {
  Harness h;
  h.Start();
  h.Drive(4.0);
  h.PlanFails("no path");
  // Laser silent past its timeout: no drive out (the reflex needs the laser).
  CHECK(h.Tick(h.params().laser_timeout_us + 1).changes.empty());
  CHECK(h.mission_state() == S::kBlocked);
  // Laser back: now it drives out, and T10 never takes it back to explore.
  const SupervisorOutput out = h.Alive(100'000);
  REQUIRE(out.changes.size() == 1);
  CHECK(out.transition_ids[0] == T::kT17DriveOut);
  // In retract a failed plan is not a T16.
  CHECK(h.PlanFails("no path").changes.empty());
  CHECK(h.mission_state() == S::kRetract);
}

}  // namespace
}  // namespace adit

namespace adit {
namespace {

TEST_CASE("T15 by the route: the route follower at the first breadcrumb exits though the pose is far") {
  Harness h;
  h.Start();
  h.Drive(50.0);
  h.Operator(OperatorAction::kReturn);
  REQUIRE(h.mission_state() == MissionState::kRetract);
  CHECK(h.Alive(100'000).changes.empty());  // 50 m from the start by the pose
  const SupervisorOutput out = h.Step(100'000, [](Observation& o) {
    o.horizontal_laser_frame = true;
    o.gas = GasReading{0, 0.1, 20.9, 0};
    o.route_start_reached = true;
  });
  REQUIRE(out.changes.size() == 1);
  CHECK(out.transition_ids[0] == TransitionId::kT15Exit);
  CHECK(out.changes[0].reason == "the route back reached its first breadcrumb");
}


TEST_CASE("T13 counts one stroke: the previous sweep's last lines and a jump start it again") {
  Harness h;
  EnterScan(h);
  // The last two lines of the sweep before, still arriving, then a new sweep from the other
  // end: 45 frames in all would reach both ends, but they are two strokes.
  h.Tilt(0.7792, 50'000);
  h.Tilt(0.7854, 50'000);
  CHECK(Sweep(h, 43, -0.7854, -0.5).changes.empty());
  CHECK(h.mission_state() == S::kScan);
  CHECK(h.state().tilt_frames == 43);  // counted from the jump
  // A whole stroke on from there completes it.
  const SupervisorOutput out = Sweep(h, 45, -0.49, 0.7854);
  ExpectChange(out, S::kScan, S::kExplore, T::kT13ScanComplete,
               "tilt sweep complete: 88 of 45 tilt frames, tilt -0.79 .. 0.79 rad");
}

TEST_CASE("T13 stroke: turning back by more than the tolerance starts a new stroke") {
  Harness h;
  EnterScan(h);
  Sweep(h, 30, -0.7854, 0.0);
  Sweep(h, 30, -0.02, -0.7854);  // back down: a new stroke from -0.02
  CHECK(h.state().tilt_frames == 30);
  CHECK(h.mission_state() == S::kScan);
}

}  // namespace
}  // namespace adit
