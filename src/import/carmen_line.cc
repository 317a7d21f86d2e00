#include "import/carmen_line.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "io/frame_validate.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxQuotedBytes = 32;  // a quoted token in a message, so that errors stay one line

// Fields after the ranges/remissions: see the layouts in carmen_line.h.
constexpr std::size_t kFlaserTail = 9;
constexpr std::size_t kRobotLaserTail = 14;
constexpr std::size_t kRawLaserTail = 3;
constexpr std::size_t kOdomFields = 10;  // the word and 9 values

// A token as it may appear in an error: at most 32 bytes, non-printable bytes as '?'.
std::string Quote(std::string_view token) {
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMaxQuotedBytes; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > kMaxQuotedBytes) out += "...";
  return out + "'";
}

// Reads numbered fields of one line and phrases what is wrong with them. Field numbers in
// messages are 1-based and count the message word as field 1, as `awk` would.
class FieldReader {
 public:
  FieldReader(CarmenMessage message, const std::vector<std::string_view>& fields)
      : name_(CarmenMessageName(message)), fields_(fields) {}

  std::size_t size() const { return fields_.size(); }

  std::string Why(const std::string& what) const { return std::string(name_) + ": " + what; }
  std::string Why(std::size_t i, const char* what, const std::string& problem) const {
    return Why(std::string(what) + " " + Quote(fields_[i]) + " " + problem + " (field " + std::to_string(i + 1) + ")");
  }

  // Any number, including inf and nan: the caller decides what non-finite means.
  std::optional<std::string> Number(std::size_t i, const char* what, double* value) const {
    const std::string_view token = fields_[i];
    const char* last = token.data() + token.size();
    // from_chars is locale-free and takes every form C's printf writes (1e+09, 1.071885e+001);
    // unlike strtod it refuses a leading '+', which printf does not write either.
    const auto [ptr, ec] = std::from_chars(token.data(), last, *value);
    if (ec == std::errc::result_out_of_range) return Why(i, what, "is out of the range of a double");
    if (ec != std::errc() || ptr != last) return Why(i, what, "is not a number");
    return std::nullopt;
  }

  std::optional<std::string> Finite(std::size_t i, const char* what, double* value) const {
    if (auto why = Number(i, what, value)) return why;
    if (!std::isfinite(*value)) return Why(i, what, "is not finite");
    return std::nullopt;
  }

  // A beam or remission count: a whole number in 0..8192.
  std::optional<std::string> Count(std::size_t i, const char* what, std::size_t* value) const {
    const std::string_view token = fields_[i];
    const char* last = token.data() + token.size();
    std::uint64_t count = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), last, count);
    if (ec == std::errc::result_out_of_range || (ec == std::errc() && ptr == last && count > kMaxBeamsPerScan)) {
      return Why(i, what, "is more than " + std::to_string(kMaxBeamsPerScan));
    }
    if (ec != std::errc() || ptr != last) return Why(i, what, "is not a whole number");
    *value = static_cast<std::size_t>(count);
    return std::nullopt;
  }

  // Ranges [first, first + n): a value that parses but is negative or not finite means "no
  // valid return" (frame.h) and becomes 0; one beyond float's range is clamped to its largest.
  std::optional<std::string> Ranges(std::size_t first, std::size_t n, std::vector<float>* ranges_m) const {
    ranges_m->resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      double r = 0.0;
      if (auto why = Number(first + k, "range", &r)) return why;
      if (!std::isfinite(r) || r < 0.0) r = 0.0;
      (*ranges_m)[k] = static_cast<float>(std::fmin(r, std::numeric_limits<float>::max()));
    }
    return std::nullopt;
  }

  std::optional<std::string> Pose(std::size_t i, Pose2* pose) const {
    if (auto why = Finite(i, "x", &pose->x_m)) return why;
    if (auto why = Finite(i + 1, "y", &pose->y_m)) return why;
    return Finite(i + 2, "theta", &pose->yaw_rad);
  }

  // ipc_timestamp hostname logger_timestamp, starting at field i.
  std::optional<std::string> Times(std::size_t i, double* ipc_time_s) const {
    if (auto why = Finite(i, "ipc_timestamp", ipc_time_s)) return why;
    double logger_time_s = 0.0;  // not used (docs/import.md, "Time"), but must be a number
    return Finite(i + 2, "logger_timestamp", &logger_time_s);
  }

  // The count in field `index` disagrees with the number of fields after it.
  std::optional<std::string> Mismatch(const char* what, std::size_t count, std::size_t expected_after,
                                      std::size_t index, bool at_least = false) const {
    return Why(std::string(what) + " " + std::to_string(count) + " does not match the line (expected " +
               (at_least ? "at least " : "") + std::to_string(expected_after) + " fields after it, found " +
               std::to_string(size() - index - 1) + ")");
  }

 private:
  const char* name_;
  const std::vector<std::string_view>& fields_;
};

std::optional<std::string> ParseOdom(const FieldReader& f, CarmenRecord* record) {
  if (f.size() != kOdomFields) {
    return f.Why("expected 9 values (x y theta tv rv accel ipc_timestamp hostname logger_timestamp), found " +
                 std::to_string(f.size() - 1));
  }
  if (auto why = f.Pose(1, &record->odom_pose)) return why;
  double unused = 0.0;  // tv rv accel: velocities the core does not take
  for (std::size_t i = 4; i <= 6; ++i) {
    if (auto why = f.Finite(i, i == 4 ? "tv" : i == 5 ? "rv" : "accel", &unused)) return why;
  }
  record->has_odom_pose = true;
  return f.Times(7, &record->ipc_time_s);
}

std::optional<std::string> ParseFlaser(const FieldReader& f, CarmenRecord* record) {
  if (f.size() < 2) return f.Why("too few fields (no beam count)");
  std::size_t n = 0;
  if (auto why = f.Count(1, "beam count", &n)) return why;
  if (n == 0) return f.Why("beam count 0 (a scan needs at least one beam)");
  if (f.size() != 2 + n + kFlaserTail) return f.Mismatch("beam count", n, n + kFlaserTail, 1);
  LaserScan& scan = record->scan;
  if (auto why = f.Ranges(2, n, &scan.ranges_m)) return why;
  // FLASER has no angles: the SICK scans of these logs span 180 degrees, right to left.
  // One beam cannot span anything; it is taken to point straight ahead.
  scan.angle_min_rad = n > 1 ? -kPi / 2 : 0.0;
  scan.angle_increment_rad = n > 1 ? kPi / static_cast<double>(n - 1) : 0.0;
  scan.range_max_m = kFlaserRangeMaxM;
  const std::size_t tail = 2 + n;
  Pose2 laser_pose;  // corrected or raw pose of the laser: not a sensor reading, not kept
  if (auto why = f.Pose(tail, &laser_pose)) return why;
  if (auto why = f.Pose(tail + 3, &record->odom_pose)) return why;
  record->has_odom_pose = true;
  return f.Times(tail + 6, &record->ipc_time_s);
}

// The part ROBOTLASER1 and RAWLASERk share: the laser header, ranges and remissions.
// Returns the index of the first field after the remissions in *tail.
std::optional<std::string> ParseLaserBody(const FieldReader& f, std::size_t tail_fields, CarmenRecord* record,
                                          std::size_t* tail) {
  if (f.size() < 9) return f.Why("too few fields (the laser header needs 8 values)");
  double values[6] = {};  // laser_type start_angle field_of_view angular_resolution maximum_range accuracy
  static const char* const kNames[6] = {"laser_type", "start_angle", "field_of_view", "angular_resolution",
                                        "maximum_range", "accuracy"};
  for (std::size_t i = 0; i < 6; ++i) {
    if (auto why = f.Finite(i + 1, kNames[i], &values[i])) return why;
  }
  double remission_mode = 0.0;
  if (auto why = f.Finite(7, "remission_mode", &remission_mode)) return why;
  if (!(values[4] > 0.0) || values[4] > std::numeric_limits<float>::max()) {
    return f.Why(5, "maximum_range", "must be above 0 and fit a float");
  }
  std::size_t n = 0;
  if (auto why = f.Count(8, "beam count", &n)) return why;
  if (n == 0) return f.Why("beam count 0 (a scan needs at least one beam)");
  if (f.size() < 9 + n + 1 + tail_fields) return f.Mismatch("beam count", n, n + 1 + tail_fields, 8, true);
  std::size_t m = 0;
  if (auto why = f.Count(9 + n, "remission count", &m)) return why;
  if (f.size() != 10 + n + m + tail_fields) return f.Mismatch("remission count", m, m + tail_fields, 9 + n);
  LaserScan& scan = record->scan;
  if (auto why = f.Ranges(9, n, &scan.ranges_m)) return why;
  double remission = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    if (auto why = f.Number(10 + n + k, "remission", &remission)) return why;
  }
  // Beam i points at start_angle + i * angular_resolution, as in CARMEN's own laser code.
  // field_of_view is redundant with them ((n - 1) * resolution in every log we have).
  scan.angle_min_rad = values[1];
  scan.angle_increment_rad = values[3];
  scan.range_max_m = static_cast<float>(values[4]);
  *tail = 10 + n + m;
  return std::nullopt;
}

std::optional<std::string> ParseRobotLaser(const FieldReader& f, CarmenRecord* record) {
  std::size_t tail = 0;
  if (auto why = ParseLaserBody(f, kRobotLaserTail, record, &tail)) return why;
  if (auto why = f.Pose(tail, &record->laser_pose)) return why;
  if (auto why = f.Pose(tail + 3, &record->odom_pose)) return why;
  static const char* const kNames[5] = {"tv", "rv", "forward_safety_dist", "side_safety_dist", "turn_axis"};
  double unused = 0.0;
  for (std::size_t i = 0; i < 5; ++i) {
    if (auto why = f.Finite(tail + 6 + i, kNames[i], &unused)) return why;
  }
  record->has_laser_pose = true;
  record->has_odom_pose = true;
  return f.Times(tail + 11, &record->ipc_time_s);
}

std::optional<std::string> ParseRawLaser(const FieldReader& f, CarmenRecord* record) {
  std::size_t tail = 0;
  if (auto why = ParseLaserBody(f, kRawLaserTail, record, &tail)) return why;
  return f.Times(tail, &record->ipc_time_s);
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

}  // namespace

std::optional<CarmenMessage> CarmenMessageOf(std::string_view word) {
  if (word == "ODOM") return CarmenMessage::kOdom;
  if (word == "FLASER") return CarmenMessage::kFlaser;
  if (word == "ROBOTLASER1") return CarmenMessage::kRobotLaser1;
  if (word == "RAWLASER1") return CarmenMessage::kRawLaser1;
  if (word == "RAWLASER2") return CarmenMessage::kRawLaser2;
  if (word == "RAWLASER3") return CarmenMessage::kRawLaser3;
  if (word == "RAWLASER4") return CarmenMessage::kRawLaser4;
  return std::nullopt;
}

const char* CarmenMessageName(CarmenMessage message) {
  switch (message) {
    case CarmenMessage::kOdom: return "ODOM";
    case CarmenMessage::kFlaser: return "FLASER";
    case CarmenMessage::kRobotLaser1: return "ROBOTLASER1";
    case CarmenMessage::kRawLaser1: return "RAWLASER1";
    case CarmenMessage::kRawLaser2: return "RAWLASER2";
    case CarmenMessage::kRawLaser3: return "RAWLASER3";
    case CarmenMessage::kRawLaser4: return "RAWLASER4";
  }
  return "?";
}

void SplitFields(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !IsSpace(line[i])) ++i;
    if (i > start) fields->push_back(line.substr(start, i - start));
  }
}

std::optional<std::string> ParseCarmenLine(CarmenMessage message, const std::vector<std::string_view>& fields,
                                           CarmenRecord* record) {
  record->message = message;
  const FieldReader reader(message, fields);
  switch (message) {
    case CarmenMessage::kOdom: return ParseOdom(reader, record);
    case CarmenMessage::kFlaser: return ParseFlaser(reader, record);
    case CarmenMessage::kRobotLaser1: return ParseRobotLaser(reader, record);
    default: return ParseRawLaser(reader, record);
  }
}

}  // namespace adit
