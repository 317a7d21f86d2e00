#include "import/carmen_reader.h"

#include <array>
#include <vector>

#include "import/carmen_line.h"
#include "import/carmen_time.h"
#include "import/gzip.h"
#include "io/file.h"
#include "io/frame_validate.h"

namespace adit {
namespace {

constexpr std::size_t kMessageKinds = 7;     // the values of CarmenMessage
constexpr std::size_t kMaxSkipKeyBytes = 32;  // a skipped word longer than this is cut

std::size_t Index(CarmenMessage message) { return static_cast<std::size_t>(message); }

// The key a skipped line is counted under: its first word, cut and made printable so that
// a binary file gives a readable (and bounded) map.
std::string SkipKey(std::string_view word) {
  if (word[0] == '#') return "#";
  std::string key(word.substr(0, kMaxSkipKeyBytes));
  for (char& c : key) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  }
  return key;
}

struct ParsedLines {
  std::vector<CarmenRecord> records;  // known messages, in line order
  std::array<bool, kMessageKinds> present{};
  ImportStats stats;  // lines and skipped so far
};

// Pass 1: every line, parsed strictly. Known messages become records; the rest are counted.
Outcome<ParsedLines> ParseLines(std::string_view text, const std::string& name) {
  ParsedLines parsed;
  std::vector<std::string_view> fields;
  std::int64_t line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    SplitFields(line, &fields);
    if (fields.empty()) {
      ++parsed.stats.skipped["(blank)"];
      continue;
    }
    const std::optional<CarmenMessage> message = CarmenMessageOf(fields[0]);
    if (!message) {
      ++parsed.stats.skipped[SkipKey(fields[0])];
      continue;
    }
    CarmenRecord record;
    if (auto why = ParseCarmenLine(*message, fields, &record)) {
      return Error{name + ":" + std::to_string(line_number) + ": " + *why};
    }
    record.line = line_number;
    parsed.present[Index(*message)] = true;
    parsed.records.push_back(std::move(record));
  }
  parsed.stats.lines = line_number;
  return parsed;
}

SensorTable MakeSensors(const ParsedLines& parsed, CarmenMessage front) {
  SensorTable sensors;
  SensorInfo laser{kCarmenFrontLaserId, SensorKind::kLaserHorizontal, "front_horizontal", {}};
  // ROBOTLASER1 gives the laser and the robot pose in one frame: their difference is the mount.
  for (const CarmenRecord& r : parsed.records) {
    if (r.message != front || !r.has_laser_pose) continue;
    const Pose2 T_base_laser = Between(r.odom_pose, r.laser_pose);
    laser.T_base_sensor = MountPose{T_base_laser.x_m, T_base_laser.y_m, 0.0, 0.0, 0.0, T_base_laser.yaw_rad};
    break;
  }
  sensors.sensors.push_back(laser);
  sensors.sensors.push_back({kCarmenOdometryId, SensorKind::kOdometry, "odometry", {}});
  // CARMEN's laser2..4 are often a rear or a vertical laser; the log does not say which.
  for (CarmenMessage raw : {CarmenMessage::kRawLaser2, CarmenMessage::kRawLaser3, CarmenMessage::kRawLaser4}) {
    if (!parsed.present[Index(raw)]) continue;
    const auto id = static_cast<std::uint16_t>(2 + Index(raw) - Index(CarmenMessage::kRawLaser2));
    sensors.sensors.push_back({id, SensorKind::kLaserHorizontal, "laser" + std::to_string(id), {}});
  }
  return sensors;
}

std::uint16_t LaserId(CarmenMessage message) {
  switch (message) {
    case CarmenMessage::kRawLaser2: return 2;
    case CarmenMessage::kRawLaser3: return 3;
    case CarmenMessage::kRawLaser4: return 4;
    default: return kCarmenFrontLaserId;
  }
}

// Pass 2: the front-laser records that repeat the chosen front laser are dropped (counted
// as skipped); the rest keep their line order.
std::vector<CarmenRecord> KeepRecords(CarmenMessage front, ParsedLines* parsed) {
  std::vector<CarmenRecord> kept;
  kept.reserve(parsed->records.size());
  for (CarmenRecord& r : parsed->records) {
    const bool front_kind = r.message == CarmenMessage::kFlaser || r.message == CarmenMessage::kRobotLaser1 ||
                            r.message == CarmenMessage::kRawLaser1;
    if (front_kind && r.message != front) {
      ++parsed->stats.skipped[CarmenMessageName(r.message)];
      continue;
    }
    kept.push_back(std::move(r));
  }
  return kept;
}

// Appends `frame` after checking it; the check is the importer's promise (imported_log.h).
Status Emit(Frame frame, const CarmenRecord& r, const SensorTable& sensors, const std::string& name,
            std::vector<Frame>* frames) {
  if (auto why = CheckFrame(frame, sensors)) {
    return Error{name + ":" + std::to_string(r.line) + ": " + CarmenMessageName(r.message) + ": " + *why};
  }
  frames->push_back(std::move(frame));
  return std::nullopt;
}

}  // namespace

Outcome<ImportedLog> ParseCarmen(std::string_view text, const std::string& name) {
  // Pass 1: parse every line.
  Outcome<ParsedLines> parsed_or = ParseLines(text, name);
  if (!parsed_or.ok()) return parsed_or.error();
  ParsedLines& parsed = parsed_or.value();
  // Pass 2: choose the front laser and the odometry source, drop repeated scans.
  const CarmenMessage front = parsed.present[Index(CarmenMessage::kRobotLaser1)] ? CarmenMessage::kRobotLaser1
                              : parsed.present[Index(CarmenMessage::kFlaser)]    ? CarmenMessage::kFlaser
                                                                                 : CarmenMessage::kRawLaser1;
  const bool odometry_from_laser = !parsed.present[Index(CarmenMessage::kOdom)];
  ImportedLog log;
  log.sensors = MakeSensors(parsed, front);
  std::vector<CarmenRecord> records = KeepRecords(front, &parsed);
  log.stats = parsed.stats;
  // Pass 3: the time policy (carmen_time.h).
  std::vector<CarmenTimedLine> timed(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) timed[i] = {records[i].line, records[i].ipc_time_s};
  const CarmenTimePlan plan = PlanCarmenTimes(timed);
  log.stats.time_source = plan.source;
  // Pass 4: frames.
  log.frames.reserve(records.size() * (odometry_from_laser ? 2 : 1));
  for (std::size_t i = 0; i < records.size(); ++i) {
    CarmenRecord& r = records[i];
    const std::size_t frames_before = log.frames.size();
    if (r.message == CarmenMessage::kOdom) {
      const Odometry odom{kCarmenOdometryId, r.odom_pose.x_m, r.odom_pose.y_m, r.odom_pose.yaw_rad};
      if (auto error = Emit({plan.time_us[i], odom}, r, log.sensors, name, &log.frames)) return *error;
      ++log.stats.odometry;
    } else {
      r.scan.sensor_id = LaserId(r.message);
      if (auto error = Emit({plan.time_us[i], std::move(r.scan)}, r, log.sensors, name, &log.frames)) return *error;
      ++log.stats.scans;
      if (odometry_from_laser && r.message == front && r.has_odom_pose) {
        const Odometry odom{kCarmenOdometryId, r.odom_pose.x_m, r.odom_pose.y_m, r.odom_pose.yaw_rad};
        if (auto error = Emit({plan.time_us[i], odom}, r, log.sensors, name, &log.frames)) return *error;
        ++log.stats.odometry;
      }
    }
    if (plan.repaired[i]) log.stats.time_repairs += static_cast<std::int64_t>(log.frames.size() - frames_before);
  }
  // The plan is non-decreasing in line order already; the stable sort keeps that a promise
  // of this function rather than of the plan.
  SortFramesByTime(&log.frames);
  return log;
}

Outcome<ImportedLog> ReadCarmenFile(const std::string& path) {
  Outcome<std::string> bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.error();
  if (!IsGzip(bytes.value())) return ParseCarmen(bytes.value(), path);
  Outcome<std::string> text = Gunzip(bytes.value(), path);
  if (!text.ok()) return text.error();
  return ParseCarmen(text.value(), path);
}

}  // namespace adit
