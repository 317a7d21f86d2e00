#include "io/trace_writer.h"

#include <charconv>
#include <variant>

#include "base/frame.h"
#include "io/json_writer.h"

namespace adit {
namespace {

JsonLine Prefix(const StepOutput& output, const char* type) {
  JsonLine line;
  line.Int("t_us", output.time_us).Int("frame", output.frame_index).Str("type", type);
  return line;
}

std::string RangesJson(const LaserScan& scan) {
  std::string json = "[";
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (i > 0) json.push_back(',');
    // float -> double is exact; the shortest double form of a float can be long, so
    // print the float's own shortest form instead.
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), scan.ranges_m[i]);
    json.append(buffer, result.ptr);
  }
  json.push_back(']');
  return json;
}

void AddScan(const LaserScan& scan, JsonLine& line) {
  line.Int("sensor", scan.sensor_id)
      .Num("angle_min_rad", scan.angle_min_rad)
      .Num("angle_increment_rad", scan.angle_increment_rad)
      .Num("range_max_m", scan.range_max_m)
      .Raw("ranges_m", RangesJson(scan));
}

struct FrameJson {
  JsonLine& line;
  void operator()(const Tick&) const {}
  void operator()(const LaserScan& scan) const { AddScan(scan, line); }
  void operator()(const TiltScan& tilt) const {
    line.Num("tilt_rad", tilt.tilt_rad);
    AddScan(tilt.scan, line);
  }
  void operator()(const Odometry& odom) const {
    line.Int("sensor", odom.sensor_id).Num("x_m", odom.x_m).Num("y_m", odom.y_m).Num("yaw_rad", odom.yaw_rad);
  }
  void operator()(const GasReading& gas) const {
    line.Int("sensor", gas.sensor_id).Num("ch4_pct", gas.ch4_pct).Num("o2_pct", gas.o2_pct).Num("co_ppm", gas.co_ppm);
  }
  void operator()(const OperatorCommand& op) const { line.Str("action", OperatorActionName(op.action)); }
};

}  // namespace

void TraceWriter::Append(const StepOutput& output, std::string* out) {
  for (const StateChange& change : output.changes) {
    *out += Prefix(output, "state")
                .Str("from", MissionStateName(change.from))
                .Str("to", MissionStateName(change.to))
                .Str("reason", change.reason)
                .Finish();
  }
  for (const Event& event : output.events) {
    *out += Prefix(output, "event").Str("name", event.name).Str("detail", event.detail).Finish();
  }
  if (!last_command_ || *last_command_ != output.command) {
    const Command& c = output.command;
    *out += Prefix(output, "command")
                .Num("speed_mps", c.speed_mps)
                .Num("curvature_inv_m", c.curvature_inv_m)
                .Bool("tilt_scan_request", c.tilt_scan_request)
                .Bool("stop", c.stop)
                .Finish();
    last_command_ = c;
  }
  if (output.heartbeat) {
    const Telemetry& t = *output.heartbeat;
    *out += Prefix(output, "heartbeat")
                .Str("state", MissionStateName(t.state))
                .Num("distance_m", t.distance_m)
                .Num("ch4_pct", t.ch4_pct)
                .Int("frames", t.frames)
                .Finish();
  }
  if (output.pose) {
    *out += Prefix(output, "pose")
                .Num("x_m", output.pose->x_m)
                .Num("y_m", output.pose->y_m)
                .Num("yaw_rad", output.pose->yaw_rad)
                .Finish();
  }
}

std::string FrameToJson(const Frame& frame, std::int64_t index) {
  JsonLine line;
  line.Int("index", index).Int("t_us", frame.time_us).Str("type", FrameTypeName(TypeOf(frame)));
  std::visit(FrameJson{line}, frame.data);
  return line.Finish();
}

}  // namespace adit
