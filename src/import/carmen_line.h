// One line of a CARMEN log (carmen.sourceforge.net, "logger" message formats), parsed into
// plain numbers. This layer knows the field layout of each message; carmen_reader.cc
// decides what becomes a frame and when. Layouts (fields after the message word):
//   ODOM        x y theta tv rv accel ipc_timestamp hostname logger_timestamp
//   FLASER      n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
//   ROBOTLASER1 laser_type start_angle field_of_view angular_resolution maximum_range accuracy
//               remission_mode n r_1..r_n m e_1..e_m laser_x laser_y laser_theta robot_x robot_y
//               robot_theta tv rv forward_safety_dist side_safety_dist turn_axis
//               ipc_timestamp hostname logger_timestamp
//   RAWLASERk   (k = 1..4) as ROBOTLASER1 up to e_m, then ipc_timestamp hostname logger_timestamp
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/frame.h"
#include "base/pose2.h"

namespace adit {

enum class CarmenMessage : std::uint8_t {
  kOdom,
  kFlaser,
  kRobotLaser1,
  kRawLaser1,
  kRawLaser2,
  kRawLaser3,
  kRawLaser4,
};

// FLASER carries no maximum range. 80 m is the SICK LMS 2xx's specified maximum and what
// the INESC TEC conversion of intel.clf wrote into its bag; the "no return" readings of
// these lasers (81.83, 81.91 m) lie above it and so read as "nothing within range".
constexpr float kFlaserRangeMaxM = 80.0f;

struct CarmenRecord {
  CarmenMessage message = CarmenMessage::kOdom;
  std::int64_t line = 0;       // 1-based line number in the file
  double ipc_time_s = 0.0;     // ipc_timestamp as written (finite, not yet policed)
  LaserScan scan;              // laser messages only; sensor_id is set by the reader
  bool has_odom_pose = false;  // ODOM, FLASER (odom_* fields), ROBOTLASER1 (robot_* fields)
  Pose2 odom_pose;
  bool has_laser_pose = false;  // ROBOTLASER1 only: laser pose in the same frame as robot_*
  Pose2 laser_pose;
};

// The message a line's first word names, or nullopt for every other word (PARAM, NEFF,
// SYNC, RLASER, ...), which the reader skips.
std::optional<CarmenMessage> CarmenMessageOf(std::string_view word);
const char* CarmenMessageName(CarmenMessage message);

// Splits a line into its whitespace-separated words (space, tab, CR, VT, FF).
void SplitFields(std::string_view line, std::vector<std::string_view>* fields);

// Parses a line whose first word names `message` into *record (all but `line`). Returns
// what is wrong, without the file:line prefix: too few or too many fields, a number that
// does not parse or is not finite, a beam count that does not match the values or is
// above 8192. Ranges that are negative or not finite become 0 ("no valid return").
std::optional<std::string> ParseCarmenLine(CarmenMessage message, const std::vector<std::string_view>& fields,
                                           CarmenRecord* record);

}  // namespace adit
