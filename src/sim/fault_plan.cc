#include "sim/fault_plan.h"

#include <algorithm>
#include <cmath>

namespace adit::sim {
namespace {

bool Hits(std::uint16_t fault_sensor, int frame_sensor) {
  return fault_sensor == kAllSensors || static_cast<int>(fault_sensor) == frame_sensor;
}

bool InAny(const std::vector<SensorWindow>& windows, int sensor, TimeUs t) {
  for (const SensorWindow& w : windows) {
    if (Hits(w.sensor_id, sensor) && w.window.Contains(t)) return true;
  }
  return false;
}

bool WindowOk(const TimeWindow& w) { return w.begin_us >= 0 && w.end_us > w.begin_us; }

LaserScan* ScanOf(Frame& frame) {
  if (auto* scan = std::get_if<LaserScan>(&frame.data)) return scan;
  if (auto* tilt = std::get_if<TiltScan>(&frame.data)) return &tilt->scan;
  return nullptr;
}

}  // namespace

bool FaultPlan::IsValid(std::string* why) const {
  auto fail = [why](const std::string& text) {
    if (why != nullptr) *why = text;
    return false;
  };
  const std::pair<const char*, const std::vector<SensorWindow>*> lists[] = {
      {"laser_dropouts", &laser_dropouts}, {"stuck", &stuck}, {"odometry_losses", &odometry_losses}, {"gas_losses", &gas_losses}};
  for (const auto& [name, list] : lists) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      if (!WindowOk((*list)[i].window)) return fail(std::string(name) + "[" + std::to_string(i) + "]: window must have 0 <= begin_us < end_us");
    }
  }
  for (std::size_t i = 0; i < dust.size(); ++i) {
    const std::string at = "dust[" + std::to_string(i) + "]: ";
    if (!WindowOk(dust[i].window)) return fail(at + "window must have 0 <= begin_us < end_us");
    if (!(dust[i].beam_fraction >= 0 && dust[i].beam_fraction <= 1)) return fail(at + "beam_fraction must be in [0, 1]");
  }
  for (std::size_t i = 0; i < odometry_biases.size(); ++i) {
    const OdometryBiasWindow& b = odometry_biases[i];
    const std::string at = "odometry_biases[" + std::to_string(i) + "]: ";
    if (!WindowOk(b.window)) return fail(at + "window must have 0 <= begin_us < end_us");
    if (!(std::abs(b.bias.scale) <= 0.5 && std::abs(b.bias.yaw_rad_per_m) <= 1)) return fail(at + "|scale| <= 0.5 and |yaw_rad_per_m| <= 1");
  }
  for (std::size_t i = 0; i < jitter.size(); ++i) {
    const std::string at = "jitter[" + std::to_string(i) + "]: ";
    if (!WindowOk(jitter[i].window)) return fail(at + "window must have 0 <= begin_us < end_us");
    if (!(jitter[i].sigma_us >= 0 && jitter[i].max_us >= 0 && jitter[i].max_us <= 1000000)) return fail(at + "sigma_us >= 0 and max_us in [0, 1e6]");
  }
  for (std::size_t i = 1; i < operator_events.size(); ++i) {
    if (operator_events[i].time_us < operator_events[i - 1].time_us) return fail("operator_events[" + std::to_string(i) + "]: events must be in time order");
  }
  return true;
}

std::optional<Frame> FaultInjector::Apply(Frame frame, Rng& rng) {
  const int sensor = SensorIdOf(frame);
  const TimeUs t = frame.time_us;
  const FrameType type = TypeOf(frame);
  // 1. Loss.
  const bool is_laser = type == FrameType::kLaserScan || type == FrameType::kTiltScan;
  if (is_laser && InAny(plan_.laser_dropouts, sensor, t)) return std::nullopt;
  if (type == FrameType::kOdometry && InAny(plan_.odometry_losses, sensor, t)) return std::nullopt;
  if (type == FrameType::kGasReading && InAny(plan_.gas_losses, sensor, t)) return std::nullopt;
  // 2. Stuck: repeat the last good reading; outside a window, remember this one.
  if (sensor >= 0) {
    const auto key = static_cast<std::uint16_t>(sensor);
    if (InAny(plan_.stuck, sensor, t)) {
      const auto it = last_good_.find(key);
      if (it != last_good_.end()) frame.data = it->second;
    } else {
      last_good_[key] = frame.data;
    }
  }
  // 3. Dust.
  if (LaserScan* scan = ScanOf(frame)) {
    for (const DustWindow& d : plan_.dust) {
      if (!Hits(d.sensor_id, sensor) || !d.window.Contains(t)) continue;
      for (float& r : scan->ranges_m) {
        if (rng.Bernoulli(d.beam_fraction)) r = scan->range_max_m;
      }
    }
  }
  // 4. Jitter.
  for (const TimeJitter& j : plan_.jitter) {
    if (!Hits(j.sensor_id, sensor) || !j.window.Contains(t)) continue;
    const double shift = std::clamp(std::round(j.sigma_us * rng.Gaussian()), -static_cast<double>(j.max_us),
                                    static_cast<double>(j.max_us));
    frame.time_us = std::max<TimeUs>(0, frame.time_us + static_cast<TimeUs>(shift));
  }
  return frame;
}

OdometryBias FaultInjector::BiasAt(TimeUs t) const {
  OdometryBias sum;
  for (const OdometryBiasWindow& b : plan_.odometry_biases) {
    if (!b.window.Contains(t)) continue;
    sum.scale += b.bias.scale;
    sum.yaw_rad_per_m += b.bias.yaw_rad_per_m;
  }
  return sum;
}

std::vector<Frame> FaultInjector::OperatorFrames(TimeUs from_us, TimeUs to_us) const {
  std::vector<Frame> frames;
  for (const OperatorEvent& e : plan_.operator_events) {
    if (e.time_us >= from_us && e.time_us < to_us) frames.push_back(Frame{e.time_us, OperatorCommand{e.action}});
  }
  return frames;
}

}  // namespace adit::sim
