// The rules every frame obeys, checked by the frame-log writer before it writes and by the
// reader after it reads (docs/formats.md, "Validity"). The core can then trust its input.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "base/frame.h"

namespace adit {

constexpr std::uint32_t kMaxBeamsPerScan = 8192;
constexpr std::size_t kMaxSensors = 256;
constexpr std::size_t kMaxSensorNameBytes = 64;

// Checks one frame against the sensor table alone: known sensor of the right kind, finite
// numbers, beam count within limits, values in their physical range. Returns why not.
std::optional<std::string> CheckFrame(const Frame& frame, const SensorTable& sensors);

// Checks the sensor table itself: unique ids, names 1..64 bytes, finite mount poses.
std::optional<std::string> CheckSensorTable(const SensorTable& sensors);

// Per-stream time order: each sensor's frames, and ticks and operator commands each as a
// stream of their own, must not go backwards in time.
class TimeOrderCheck {
 public:
  // Returns why the frame goes back in time, or nullopt and remembers its time.
  std::optional<std::string> Accept(const Frame& frame);

 private:
  std::map<int, TimeUs> last_time_us_;  // key: sensor id, or -1 - type for sensorless frames
};

}  // namespace adit
