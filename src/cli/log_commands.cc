// `adit log check LOG` and `adit log cat LOG`.
#include <cstdio>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "io/file.h"
#include "io/frame_log_reader.h"
#include "io/trace_writer.h"

namespace adit::cli {
namespace {

// Opens a frame log for reading, or prints why not and sets *exit_code (2: the file cannot
// be read; 1: it is not a valid frame log).
std::optional<FrameLogReader> OpenLog(const std::string& log_path, int* exit_code) {
  Outcome<std::string> bytes = ReadFile(log_path);
  if (!bytes.ok()) {
    std::fprintf(stderr, "adit: %s\n", bytes.error().message.c_str());
    *exit_code = 2;
    return std::nullopt;
  }
  Outcome<FrameLogReader> opened = FrameLogReader::Open(std::move(bytes).value(), log_path);
  if (!opened.ok()) {
    std::fprintf(stderr, "adit: %s\n", opened.error().message.c_str());
    *exit_code = 1;
    return std::nullopt;
  }
  return std::move(opened).value();
}

}  // namespace

int RunLogCheck(const std::string& log_path) {
  int exit_code = 0;
  std::optional<FrameLogReader> opened = OpenLog(log_path, &exit_code);
  if (!opened) return exit_code;
  FrameLogReader& reader = *opened;
  Frame frame;
  std::int64_t counts[7] = {};
  while (reader.Next(&frame)) ++counts[static_cast<int>(TypeOf(frame))];
  if (reader.error()) {
    std::fprintf(stderr, "adit: %s\n", reader.error()->message.c_str());
    std::fprintf(stderr, "adit: %lld complete records before it; %zu bytes not read\n",
                 static_cast<long long>(reader.records_read()), reader.bytes_dropped());
    return 1;
  }
  std::printf("%s: valid: %lld frames (%lld laser scans, %lld tilt scans, %lld odometry, %lld gas, "
              "%lld operator, %lld ticks), %zu sensors, %zu bytes\n",
              log_path.c_str(), static_cast<long long>(reader.records_read()), static_cast<long long>(counts[2]),
              static_cast<long long>(counts[3]), static_cast<long long>(counts[4]), static_cast<long long>(counts[5]),
              static_cast<long long>(counts[6]), static_cast<long long>(counts[1]), reader.sensors().sensors.size(),
              reader.size_bytes());
  return 0;
}

int RunLogCat(const std::string& log_path) {
  int exit_code = 0;
  std::optional<FrameLogReader> opened = OpenLog(log_path, &exit_code);
  if (!opened) return exit_code;
  FrameLogReader& reader = *opened;
  // One header line with the sensor table, then one line per frame.
  std::string header = "{\"sensors\":[";
  for (std::size_t i = 0; i < reader.sensors().sensors.size(); ++i) {
    const SensorInfo& s = reader.sensors().sensors[i];
    std::string line = JsonLine()
                           .Int("id", s.id)
                           .Str("kind", SensorKindName(s.kind))
                           .Str("name", s.name)
                           .Num("x_m", s.T_base_sensor.x_m)
                           .Num("y_m", s.T_base_sensor.y_m)
                           .Num("z_m", s.T_base_sensor.z_m)
                           .Num("roll_rad", s.T_base_sensor.roll_rad)
                           .Num("pitch_rad", s.T_base_sensor.pitch_rad)
                           .Num("yaw_rad", s.T_base_sensor.yaw_rad)
                           .Finish();
    line.pop_back();  // the newline
    header += (i > 0 ? "," : "") + line;
  }
  header += "]}\n";
  std::fputs(header.c_str(), stdout);
  Frame frame;
  std::int64_t index = 0;
  while (reader.Next(&frame)) std::fputs(FrameToJson(frame, index++).c_str(), stdout);
  if (reader.error()) {
    std::fprintf(stderr, "adit: %s\n", reader.error()->message.c_str());
    std::fprintf(stderr, "adit: printed the %lld frames before it; dropped %zu bytes\n",
                 static_cast<long long>(reader.records_read()), reader.bytes_dropped());
    return 1;
  }
  return 0;
}

}  // namespace adit::cli
