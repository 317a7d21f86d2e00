// What Core::Step returns: the actuator command, the mission state, and what happened.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/pose2.h"
#include "base/time.h"

namespace adit {

// The vehicle is symmetric and drives either way: speed is signed (negative = backwards).
struct Command {
  double speed_mps = 0.0;
  double curvature_inv_m = 0.0;  // positive turns left (counter-clockwise) when driving forwards
  bool tilt_scan_request = false;
  bool stop = true;  // true: brakes on, speed_mps is 0

  bool operator==(const Command& other) const;
  bool operator!=(const Command& other) const { return !(*this == other); }
};

enum class MissionState : std::uint8_t {
  kIdle = 0,
  kExplore = 1,
  kScan = 2,
  kBlocked = 3,
  kRetract = 4,
  kExited = 5,
  kAborted = 6,
};

const char* MissionStateName(MissionState state);

struct StateChange {
  MissionState from = MissionState::kIdle;
  MissionState to = MissionState::kIdle;
  std::string reason;  // a sentence with the figures, e.g. "methane 1.62 % >= 1.5 %"
};

// Something worth recording that is not a state change (a warning, a reflex stop).
struct Event {
  std::string name;    // snake_case, stable: "methane_warning", "reflex_stop", ...
  std::string detail;  // a sentence with the figures
};

// Periodic heartbeat for the operator's display.
struct Telemetry {
  MissionState state = MissionState::kIdle;
  double distance_m = 0.0;  // driven since start, from odometry
  double ch4_pct = 0.0;     // last methane reading (0 if none yet)
  std::int64_t frames = 0;  // frames stepped so far
};

struct StepOutput {
  TimeUs time_us = 0;
  std::int64_t frame_index = 0;  // 0-based count of frames stepped before this one
  Command command;
  MissionState state = MissionState::kIdle;
  std::vector<StateChange> changes;
  std::vector<Event> events;
  std::optional<Telemetry> heartbeat;
  std::optional<Pose2> pose;  // T_map_base, once a pose estimate exists
};

}  // namespace adit
