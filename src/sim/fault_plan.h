// The faults a scenario injects, and their application to the frames the sensors make.
// Every window is half-open in integer time, [begin_us, end_us). A fault names the sensor
// it hits by id (the log's sensor table); kAllSensors hits every sensor of the kind.
//
// FaultInjector::Apply, per frame, in this order:
//   1. loss    -- laser dropout, odometry loss, gas loss: the frame is not delivered;
//   2. stuck   -- the sensor repeats its last frame from before the window (new time);
//   3. dust    -- each beam of a laser frame independently reads range_max with the
//                 window's probability (dust clouds saturate to "no echo within range");
//   4. jitter  -- the time stamp moves by a Gaussian draw, rounded to a microsecond and
//                 clamped to +-max_us (the caller keeps frames in time order);
// Odometry bias and operator commands are not frame edits: the runner asks BiasAt(t) for
// the odometry model and OperatorFrames(from, to) for the commands to deliver.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/frame.h"
#include "base/time.h"
#include "sim/random.h"
#include "sim/sensors.h"

namespace adit::sim {

constexpr std::uint16_t kAllSensors = 0xFFFF;

struct TimeWindow {
  TimeUs begin_us = 0;
  TimeUs end_us = 0;
  bool Contains(TimeUs t) const { return t >= begin_us && t < end_us; }
};

struct SensorWindow {  // dropout, stuck, odometry loss, gas loss
  std::uint16_t sensor_id = kAllSensors;
  TimeWindow window;
};

struct DustWindow {
  std::uint16_t sensor_id = kAllSensors;
  TimeWindow window;
  double beam_fraction = 0.3;  // probability that a beam reads range_max
};

struct OdometryBiasWindow {
  TimeWindow window;
  OdometryBias bias;
};

struct TimeJitter {
  std::uint16_t sensor_id = kAllSensors;
  TimeWindow window;
  double sigma_us = 2000.0;  // USB/serial timestamping jitter of a few ms
  TimeUs max_us = 10000;
};

struct OperatorEvent {
  TimeUs time_us = 0;
  OperatorAction action = OperatorAction::kStart;
};

struct FaultPlan {
  std::vector<SensorWindow> laser_dropouts;
  std::vector<DustWindow> dust;
  std::vector<SensorWindow> stuck;
  std::vector<SensorWindow> odometry_losses;
  std::vector<OdometryBiasWindow> odometry_biases;
  std::vector<SensorWindow> gas_losses;
  std::vector<TimeJitter> jitter;
  std::vector<OperatorEvent> operator_events;  // sorted by time

  // Windows non-empty and finite, fractions in [0, 1], sigmas >= 0, events sorted.
  // The message names the list and the index: "dust[2]: beam_fraction 1.5 not in [0, 1]".
  bool IsValid(std::string* why) const;
};

class FaultInjector {
 public:
  explicit FaultInjector(FaultPlan plan) : plan_(std::move(plan)) {}

  // Steps 1-4 on one frame; nullopt if the frame is lost.
  std::optional<Frame> Apply(Frame frame, Rng& rng);

  // The odometry bias in force at t (the sum of the windows containing t).
  OdometryBias BiasAt(TimeUs t) const;

  // Operator commands with from_us <= time < to_us, in time order.
  std::vector<Frame> OperatorFrames(TimeUs from_us, TimeUs to_us) const;

  const FaultPlan& plan() const { return plan_; }

 private:
  FaultPlan plan_;
  std::map<std::uint16_t, FrameData> last_good_;  // per sensor: the frame a stuck sensor repeats
};

}  // namespace adit::sim
