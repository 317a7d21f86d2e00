// Tests of the mission supervisor, part 1: the operator, methane, gas-watchdog and budget
// transitions T1-T8 of docs/state-chart.md (each TEST_CASE named by its id), the methane
// events, and the guards that must not fire. Each test drives the supervisor through the
// Harness with hand-chosen figures just either side of a threshold and compares states,
// transition ids and reason sentences exactly.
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

}  // namespace
}  // namespace adit
