#include "io/frame_validate.h"

#include <cmath>
#include <set>
#include <variant>

namespace adit {
namespace {

bool Finite(double v) { return std::isfinite(v); }

std::optional<std::string> CheckSensor(std::uint16_t sensor_id, const SensorTable& sensors,
                                       FrameType type) {
  const SensorInfo* sensor = sensors.Find(sensor_id);
  if (sensor == nullptr) return "sensor id " + std::to_string(sensor_id) + " is not in the sensor table";
  bool kind_ok = false;
  switch (type) {
    case FrameType::kLaserScan:
      kind_ok = sensor->kind == SensorKind::kLaserHorizontal || sensor->kind == SensorKind::kLaserVertical ||
                sensor->kind == SensorKind::kLaserUpward;
      break;
    case FrameType::kTiltScan: kind_ok = sensor->kind == SensorKind::kLaserTilt; break;
    case FrameType::kOdometry: kind_ok = sensor->kind == SensorKind::kOdometry; break;
    case FrameType::kGasReading: kind_ok = sensor->kind == SensorKind::kGas; break;
    default: break;
  }
  if (!kind_ok) {
    return std::string("a ") + FrameTypeName(type) + " frame from sensor '" + sensor->name + "' of kind " +
           SensorKindName(sensor->kind);
  }
  return std::nullopt;
}

std::optional<std::string> CheckScan(const LaserScan& scan) {
  if (!Finite(scan.angle_min_rad) || !Finite(scan.angle_increment_rad)) return "scan angles are not finite";
  if (std::fabs(scan.angle_min_rad) > 8.0 || std::fabs(scan.angle_increment_rad) > 1.0) {
    return "scan angles out of range (|angle_min| <= 8 rad, |increment| <= 1 rad)";
  }
  if (!(scan.range_max_m > 0.0f) || !std::isfinite(scan.range_max_m)) return "range_max_m must be finite and > 0";
  if (scan.ranges_m.empty() || scan.ranges_m.size() > kMaxBeamsPerScan) {
    return "beam count " + std::to_string(scan.ranges_m.size()) + " outside 1.." + std::to_string(kMaxBeamsPerScan);
  }
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    if (!std::isfinite(r) || r < 0.0f) return "beam " + std::to_string(i) + " has a range that is negative or not finite";
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> CheckFrame(const Frame& frame, const SensorTable& sensors) {
  if (frame.time_us < 0) return "negative time";
  const FrameType type = TypeOf(frame);
  if (const auto* scan = std::get_if<LaserScan>(&frame.data)) {
    if (auto why = CheckSensor(scan->sensor_id, sensors, type)) return why;
    return CheckScan(*scan);
  }
  if (const auto* tilt = std::get_if<TiltScan>(&frame.data)) {
    if (auto why = CheckSensor(tilt->scan.sensor_id, sensors, type)) return why;
    if (!Finite(tilt->tilt_rad) || std::fabs(tilt->tilt_rad) > 3.2) return "tilt angle not finite or beyond pi";
    return CheckScan(tilt->scan);
  }
  if (const auto* odom = std::get_if<Odometry>(&frame.data)) {
    if (auto why = CheckSensor(odom->sensor_id, sensors, type)) return why;
    if (!Finite(odom->x_m) || !Finite(odom->y_m) || !Finite(odom->yaw_rad)) return "odometry pose is not finite";
    return std::nullopt;
  }
  if (const auto* gas = std::get_if<GasReading>(&frame.data)) {
    if (auto why = CheckSensor(gas->sensor_id, sensors, type)) return why;
    if (!Finite(gas->ch4_pct) || !Finite(gas->o2_pct) || !Finite(gas->co_ppm)) return "gas reading is not finite";
    if (gas->ch4_pct < 0 || gas->ch4_pct > 100 || gas->o2_pct < 0 || gas->o2_pct > 100 || gas->co_ppm < 0) {
      return "gas reading outside its physical range (0..100 %, CO >= 0 ppm)";
    }
    return std::nullopt;
  }
  if (const auto* op = std::get_if<OperatorCommand>(&frame.data)) {
    const auto action = static_cast<int>(op->action);
    if (action < 1 || action > 4) return "unknown operator action " + std::to_string(action);
  }
  return std::nullopt;
}

std::optional<std::string> CheckSensorTable(const SensorTable& sensors) {
  if (sensors.sensors.size() > kMaxSensors) return "more than 256 sensors";
  std::set<std::uint16_t> ids;
  for (const SensorInfo& s : sensors.sensors) {
    if (!ids.insert(s.id).second) return "sensor id " + std::to_string(s.id) + " appears twice";
    if (s.name.empty() || s.name.size() > kMaxSensorNameBytes) return "sensor name must have 1..64 bytes";
    const int kind = static_cast<int>(s.kind);
    if (kind < 1 || kind > 6) return "sensor '" + s.name + "' has unknown kind " + std::to_string(kind);
    const MountPose& m = s.T_base_sensor;
    for (double v : {m.x_m, m.y_m, m.z_m, m.roll_rad, m.pitch_rad, m.yaw_rad}) {
      if (!Finite(v)) return "sensor '" + s.name + "' has a mount pose that is not finite";
    }
  }
  return std::nullopt;
}

std::optional<std::string> TimeOrderCheck::Accept(const Frame& frame) {
  int stream = SensorIdOf(frame);
  if (stream < 0) stream = -1 - static_cast<int>(TypeOf(frame));
  auto it = last_time_us_.find(stream);
  if (it != last_time_us_.end() && frame.time_us < it->second) {
    return "time goes backwards on its stream: " + std::to_string(frame.time_us) + " us after " +
           std::to_string(it->second) + " us";
  }
  last_time_us_[stream] = frame.time_us;
  return std::nullopt;
}

}  // namespace adit
