#include "base/frame.h"

#include "base/check.h"

namespace adit {

const char* SensorKindName(SensorKind kind) {
  switch (kind) {
    case SensorKind::kLaserHorizontal: return "laser_horizontal";
    case SensorKind::kLaserVertical: return "laser_vertical";
    case SensorKind::kLaserUpward: return "laser_upward";
    case SensorKind::kLaserTilt: return "laser_tilt";
    case SensorKind::kOdometry: return "odometry";
    case SensorKind::kGas: return "gas";
  }
  return "unknown";
}

const char* OperatorActionName(OperatorAction action) {
  switch (action) {
    case OperatorAction::kStart: return "start";
    case OperatorAction::kAbort: return "abort";
    case OperatorAction::kResume: return "resume";
    case OperatorAction::kReturn: return "return";
  }
  return "unknown";
}

const SensorInfo* SensorTable::Find(std::uint16_t id) const {
  for (const SensorInfo& sensor : sensors) {
    if (sensor.id == id) return &sensor;
  }
  return nullptr;
}

FrameType TypeOf(const Frame& frame) {
  // FrameData's alternatives are declared in FrameType order.
  return static_cast<FrameType>(frame.data.index() + 1);
}

const char* FrameTypeName(FrameType type) {
  switch (type) {
    case FrameType::kTick: return "tick";
    case FrameType::kLaserScan: return "laser_scan";
    case FrameType::kTiltScan: return "tilt_scan";
    case FrameType::kOdometry: return "odometry";
    case FrameType::kGasReading: return "gas";
    case FrameType::kOperatorCommand: return "operator";
  }
  return "unknown";
}

int SensorIdOf(const Frame& frame) {
  if (const auto* scan = std::get_if<LaserScan>(&frame.data)) return scan->sensor_id;
  if (const auto* tilt = std::get_if<TiltScan>(&frame.data)) return tilt->scan.sensor_id;
  if (const auto* odom = std::get_if<Odometry>(&frame.data)) return odom->sensor_id;
  if (const auto* gas = std::get_if<GasReading>(&frame.data)) return gas->sensor_id;
  return -1;
}

}  // namespace adit
