// Expectations judged on hand-made run facts: each kind passes and fails where it should,
// at its boundary (<= is inclusive), and says what it measured.
#include <catch2/catch.hpp>

#include "run/expectations.h"

namespace adit::run {
namespace {

RunFacts Facts() {
  RunFacts f;
  f.outcome = "exited";
  f.final_state = MissionState::kExited;
  f.end_us = 900'000'000;
  f.driven_m = 620.0;
  f.T_world_start = {0, 0, 0};
  f.T_world_end = {2.0, 1.0, 3.1};
  f.rails_distance_m = 31.0;
  f.rail_contacts = 4;
  f.changes.push_back({0, MissionState::kIdle, MissionState::kExplore, 0.0, {0, 0, 0}, "operator start"});
  f.changes.push_back({400'000'000, MissionState::kExplore, MissionState::kRetract, 305.0, {300, -2, 0}, "methane 1.62 % >= 1.50 %"});
  f.changes.push_back({890'000'000, MissionState::kRetract, MissionState::kExited, 617.0, {2, 1, 3.1}, "2.24 m from the start <= 3.00 m"});
  return f;
}

Expectation Reached(MissionState state) {
  Expectation x;
  x.id = "r";
  x.kind = ExpectationKind::kStateReached;
  x.state = state;
  return x;
}

TEST_CASE("state_reached judges the first entry against time and distance") {
  Expectation x = Reached(MissionState::kRetract);
  x.by_us = 400'000'000;
  x.driven_m_max = 305.0;
  ExpectationResult r = Evaluate(x, Facts());
  CHECK(r.pass);
  CHECK(*r.value == 305.0);
  CHECK(r.expected == "reach retract by 400.00 s, having driven <= 305.00 m");
  CHECK(r.measured == "reached retract at 400.00 s, driven 305.00 m, at (300.00, -2.00): methane 1.62 % >= 1.50 %");
  x.by_us = 399'999'999;
  CHECK_FALSE(Evaluate(x, Facts()).pass);
  x.by_us.reset();
  x.driven_m_max = 304.99;
  CHECK_FALSE(Evaluate(x, Facts()).pass);
  const ExpectationResult never = Evaluate(Reached(MissionState::kAborted), Facts());
  CHECK_FALSE(never.pass);
  CHECK_FALSE(never.value);
  CHECK(never.measured == "never reached aborted; run ended exited at 900.00 s after 620.00 m in exited");
}

TEST_CASE("exited_near_start needs the exited state and the distance") {
  Expectation x;
  x.kind = ExpectationKind::kExitedNearStart;
  x.value = 3.0;
  RunFacts f = Facts();
  CHECK(Evaluate(x, f).pass);  // sqrt(5) = 2.24 m
  x.value = 2.0;
  CHECK_FALSE(Evaluate(x, f).pass);
  x.value = 3.0;
  f.final_state = MissionState::kRetract;
  f.outcome = "time_limit";
  const ExpectationResult r = Evaluate(x, f);
  CHECK_FALSE(r.pass);
  CHECK(r.measured == "ended retract (time_limit) 2.24 m from the start at (2.00, 1.00)");
}

TEST_CASE("collisions, rails, distance, final and forbidden states") {
  RunFacts f = Facts();
  Expectation x;
  x.kind = ExpectationKind::kNeverCollided;
  CHECK(Evaluate(x, f).pass);
  f.collided = true;
  f.collision_us = 12'340'000;
  f.collision_what = "wall 3";
  CHECK_FALSE(Evaluate(x, f).pass);
  CHECK(Evaluate(x, f).measured == "collided at 12.34 s: wall 3");

  x.kind = ExpectationKind::kRailsPctMax;
  x.value = 5.0;  // 31 of 620 m = 5.00 %: inclusive
  CHECK(Evaluate(x, f).pass);
  x.value = 4.99;
  CHECK_FALSE(Evaluate(x, f).pass);

  x.kind = ExpectationKind::kDrivenMin;
  x.value = 620.0;
  CHECK(Evaluate(x, f).pass);
  x.value = 620.5;
  CHECK_FALSE(Evaluate(x, f).pass);

  x.kind = ExpectationKind::kFinalState;
  x.state = MissionState::kExited;
  CHECK(Evaluate(x, f).pass);
  x.state = MissionState::kAborted;
  CHECK_FALSE(Evaluate(x, f).pass);

  x.kind = ExpectationKind::kStateNever;
  x.state = MissionState::kBlocked;
  CHECK(Evaluate(x, f).pass);
  x.state = MissionState::kRetract;
  CHECK_FALSE(Evaluate(x, f).pass);
}

}  // namespace
}  // namespace adit::run
