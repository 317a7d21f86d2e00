// A small driver for supervisor tests: keeps the frame time, the odometer and the pose,
// and builds the observations the core would, so that each test reads as a script
// ("start, drive 5 m, lose the laser for 1.2 s").
#pragma once

#include <catch2/catch.hpp>

#include <optional>
#include <string>
#include <vector>

#include "mission/supervisor.h"

namespace adit::testing {

// One step as seen from outside: the state before, the output, the state after.
struct StepRecord {
  MissionState before = MissionState::kIdle;
  SupervisorOutput out;
  MissionState after = MissionState::kIdle;
};

class Harness {
 public:
  explicit Harness(SupervisorParams params = {}) : params_(params) {}

  // One step after `dt_us`, with whatever `fill` adds to the observation.
  template <class Fill>
  SupervisorOutput Step(TimeUs dt_us, Fill fill) {
    now_us_ += dt_us;
    Observation obs;
    obs.time_us = now_us_;
    obs.odometer_m = odometer_m_;
    obs.pose = pose_;
    fill(obs);
    const MissionState before = state_.state;
    SupervisorOutput out = StepSupervisor(state_, obs, params_);
    if (record_) records_.push_back(StepRecord{before, out, state_.state});
    return out;
  }
  SupervisorOutput Tick(TimeUs dt_us) { return Step(dt_us, [](Observation&) {}); }
  SupervisorOutput Laser(TimeUs dt_us) {
    return Step(dt_us, [](Observation& o) { o.horizontal_laser_frame = true; });
  }
  SupervisorOutput Gas(double ch4_pct, TimeUs dt_us = 1000) {
    return Step(dt_us, [ch4_pct](Observation& o) { o.gas = GasReading{0, ch4_pct, 20.9, 0}; });
  }
  SupervisorOutput Operator(OperatorAction action, TimeUs dt_us = 1000) {
    return Step(dt_us, [action](Observation& o) { o.operator_action = action; });
  }
  SupervisorOutput Tilt(double tilt_rad, TimeUs dt_us = 1000) {
    return Step(dt_us, [tilt_rad](Observation& o) {
      o.tilt_frame = true;
      o.tilt_rad = tilt_rad;
      o.horizontal_laser_frame = true;
    });
  }
  // An alive step in which the core's plan after a sweep fails (BlockOnTerrain, T16), as
  // the core calls it: after the step's StepSupervisor, on the same observation.
  SupervisorOutput PlanFails(const std::string& why, TimeUs dt_us = 1000) {
    now_us_ += dt_us;
    Observation obs;
    obs.time_us = now_us_;
    obs.odometer_m = odometer_m_;
    obs.pose = pose_;
    obs.horizontal_laser_frame = true;
    obs.gas = GasReading{0, 0.1, 20.9, 0};
    const MissionState before = state_.state;
    SupervisorOutput out = StepSupervisor(state_, obs, params_);
    BlockOnTerrain(state_, obs, why, &out);
    if (record_) records_.push_back(StepRecord{before, out, state_.state});
    return out;
  }
  // An alive step in which the explore behaviour has no path (Observation::path_wanted).
  SupervisorOutput WantPath(const std::string& why, TimeUs dt_us = 1000) {
    return Step(dt_us, [why](Observation& o) {
      o.horizontal_laser_frame = true;
      o.gas = GasReading{0, 0.1, 20.9, 0};
      o.path_wanted = why;
    });
  }
  // An alive step in which the core reports the retract held by the reflex (T18).
  SupervisorOutput RetractBlocked(const std::string& why, TimeUs dt_us = 1000) {
    return Step(dt_us, [why](Observation& o) {
      o.horizontal_laser_frame = true;
      o.gas = GasReading{0, 0.1, 20.9, 0};
      o.retract_blocked = why;
    });
  }
  // Laser and a clean gas reading together: time passes, no watchdog fires.
  SupervisorOutput Alive(TimeUs dt_us) {
    return Step(dt_us, [](Observation& o) {
      o.horizontal_laser_frame = true;
      o.gas = GasReading{0, 0.1, 20.9, 0};
    });
  }
  // Alive steps of 100 ms until `duration_us` has passed; returns every change on the way.
  std::vector<StateChange> KeepAlive(TimeUs duration_us) {
    std::vector<StateChange> changes;
    for (TimeUs t = 0; t < duration_us; t += 100'000) {
      const SupervisorOutput out = Alive(100'000);
      changes.insert(changes.end(), out.changes.begin(), out.changes.end());
    }
    return changes;
  }
  // Drives straight along x by `distance_m` in one alive step of 100 ms.
  SupervisorOutput Drive(double distance_m) {
    odometer_m_ += distance_m;
    pose_.x_m += distance_m;
    return Alive(100'000);
  }
  // A clean gas reading, a laser frame, then the operator's start: the usual opening.
  SupervisorOutput Start() {
    Alive(100'000);
    return Operator(OperatorAction::kStart);
  }

  SupervisorState& state() { return state_; }
  MissionState mission_state() const { return state_.state; }
  SupervisorParams& params() { return params_; }
  TimeUs now_us() const { return now_us_; }
  Pose2& pose() { return pose_; }
  double& odometer_m() { return odometer_m_; }
  // With recording on, every step is appended to records() until the caller clears it.
  void set_record(bool record) { record_ = record; }
  std::vector<StepRecord>& records() { return records_; }

 private:
  SupervisorParams params_;
  SupervisorState state_;
  TimeUs now_us_ = 1'000'000'000;  // an arbitrary origin: nothing may assume time 0
  double odometer_m_ = 100.0;      // an arbitrary origin: the odometer is not reset at start
  Pose2 pose_{10.0, -4.0, 0.0};
  bool record_ = false;
  std::vector<StepRecord> records_;
};

inline bool HasEvent(const SupervisorOutput& out, const std::string& name) {
  for (const Event& event : out.events) {
    if (event.name == name) return true;
  }
  return false;
}

inline std::string EventDetail(const SupervisorOutput& out, const std::string& name) {
  for (const Event& event : out.events) {
    if (event.name == name) return event.detail;
  }
  return "<no " + name + " event>";
}

// Exactly one change this step, with this id and reason.
inline void ExpectChange(const SupervisorOutput& out, MissionState from, MissionState to,
                         TransitionId id, const std::string& reason) {
  REQUIRE(out.changes.size() == 1);
  REQUIRE(out.transition_ids.size() == 1);
  CHECK(out.changes[0].from == from);
  CHECK(out.changes[0].to == to);
  CHECK(out.transition_ids[0] == id);
  CHECK(out.changes[0].reason == reason);
}

// Explore -> scan by driving scan_interval_m (T12).
inline void EnterScan(Harness& h) {
  h.Start();
  h.Drive(h.params().scan_interval_m);
  REQUIRE(h.mission_state() == MissionState::kScan);
}

// Explore -> blocked by 1.1 s of laser silence with the gas still talking (T9).
inline void EnterBlocked(Harness& h) {
  h.Gas(0.1, 600'000);
  const SupervisorOutput out = h.Gas(0.1, 600'000);
  REQUIRE(h.mission_state() == MissionState::kBlocked);
  REQUIRE(out.transition_ids.back() == TransitionId::kT9LaserTimeout);
}

}  // namespace adit::testing
