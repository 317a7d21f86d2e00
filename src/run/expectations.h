// Expectations judged on the facts of a finished run: each gives pass or fail with the
// measured value, as a sentence with the figures. Pure functions of (expectation, facts),
// so the tests judge hand-made facts and a report can be checked line by line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/pose2.h"
#include "base/step_output.h"
#include "base/time.h"
#include "run/scenario.h"

namespace adit::run {

// One state change of the core, where and when it happened in the world.
struct StateEntry {
  TimeUs time_us = 0;
  MissionState from = MissionState::kIdle;
  MissionState to = MissionState::kIdle;
  double driven_m = 0.0;  // truth distance driven when it happened
  Pose2 T_world_base;     // truth pose then
  std::string reason;
};

// What the runner measured (ground truth, not the core's estimate).
struct RunFacts {
  std::string outcome;  // exited, aborted, collision, time_limit, route_complete
  MissionState final_state = MissionState::kIdle;
  TimeUs end_us = 0;
  double driven_m = 0.0;
  bool collided = false;
  TimeUs collision_us = 0;
  std::string collision_what;
  Pose2 T_world_start;
  Pose2 T_world_end;
  double rails_distance_m = 0.0;  // driven with at least one wheel on a rail
  std::int64_t rail_contacts = 0;
  std::vector<StateEntry> changes;
};

struct ExpectationResult {
  std::string id;
  std::string requirement;
  std::string kind;
  bool pass = false;
  std::string expected;  // the expectation as a sentence: "retract by 900.00 s, driven <= 305.00 m"
  std::string measured;  // what happened, with the figures
  std::optional<double> value;  // the measured figure, when there is one
};

ExpectationResult Evaluate(const Expectation& expectation, const RunFacts& facts);
std::vector<ExpectationResult> EvaluateAll(const std::vector<Expectation>& expectations, const RunFacts& facts);

}  // namespace adit::run
