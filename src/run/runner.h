// The closed loop: the simulator senses the world, the core decides, the simulator moves
// the vehicle -- the only place where sim/ and core/ meet (sim never sees the estimate).
//
// One run (RunScenario), a bounded tick loop over integer simulated time:
//   1. the next time anything is due: a sensor at its rate, a tilt line of a sweep the
//      core asked for, a clock tick, an operator event, a truth sample;
//   2. the vehicle moves up to then (commands act after its latency) and is checked for
//      collision: a collision ends the run as a failure;
//   3. the frames due then, in (time, sensor id) order (ticks and operator commands have
//      no sensor and come first, operator before tick), pass the fault injector; frames
//      whose time jitter may still reorder are held back until no earlier frame can come;
//   4. each frame is appended to the frame log and stepped through the core, and the step
//      goes to the trace exactly as `adit replay` writes it, so replaying the log
//      reproduces the trace byte for byte;
//   5. the core's command goes to the vehicle (or, for a scripted driver, the driver's);
//   6. the run ends when the core reaches exited or aborted (core driver), the route is
//      done (scripted driver), the vehicle collides, or the time limit passes.
// All randomness comes from one sim::Rng seeded with the run's seed, split per source in a
// fixed order; no clock is read, so one seed gives the same bytes in every file.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "base/error.h"
#include "run/expectations.h"
#include "run/scenario.h"
#include "sim/world.h"

namespace adit::run {

struct RunProgress {
  TimeUs time_us = 0;
  TimeUs time_limit_us = 0;
  double driven_m = 0.0;
  MissionState state = MissionState::kIdle;
  std::int64_t frames = 0;
};

struct RunOptions {
  std::string out_dir;                // created if missing; the five files of the run go here
  std::uint64_t seed = 1;
  TimeUs progress_period_us = 60 * kUsPerSecond;  // simulated time between progress calls
  std::function<void(const RunProgress&)> progress;  // may be empty
  // The frame log (frames.adit): off in `adit certify` unless asked for -- a 100-seed catalogue
  // wrote ~50 GB of logs that the reproduction line remakes exactly (same scenario and seed).
  bool write_frames = true;
};

struct RunResult {
  RunFacts facts;
  std::vector<ExpectationResult> expectations;
  std::int64_t frames = 0;  // frames written to the log and stepped
  std::uint64_t seed = 1;
};

// The files of a run, in out_dir.
constexpr const char* kFramesFile = "frames.adit";
constexpr const char* kTraceFile = "trace.jsonl";
constexpr const char* kTruthFile = "truth.tum";
constexpr const char* kSummaryFile = "summary.json";
constexpr const char* kParamsFile = "params.yaml";

// Runs `scenario` in `world` (BuildScenarioWorld) and writes into options.out_dir:
// frames.adit, trace.jsonl, truth.tum (TUM: "t_s x y z qx qy qz qw", the body on the floor),
// params.yaml (the core's resolved parameters, for `adit replay --params`) and summary.json.
Outcome<RunResult> RunScenario(const Scenario& scenario, const sim::World& world, const RunOptions& options);

// summary.json's one line: outcome, distance, time, collisions, state changes and every
// expectation with pass/fail and the measured value; fields in a fixed order.
std::string SummaryJson(const Scenario& scenario, const RunResult& result);

}  // namespace adit::run
