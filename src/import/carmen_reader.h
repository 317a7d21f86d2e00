// Imports a CARMEN text log (.clf, .log, or either gzip-compressed) into frames. How each
// message maps to frames, the time policy and the sensor table: docs/import.md. In short:
//   - FLASER, ROBOTLASER1 and RAWLASER1 are the front laser (sensor 0, "front_horizontal");
//     if a log has more than one of them, the richest wins (ROBOTLASER1, then FLASER, then
//     RAWLASER1) and the others, which repeat the same scans, are counted as skipped.
//   - RAWLASER2..4 are sensors 2..4 ("laser2".."laser4"), present only if the log has them.
//   - ODOM lines are the odometry (sensor 1, "odometry"). A log without ODOM lines gets its
//     odometry from the odometry pose of its front-laser lines (FLASER odom_*, ROBOTLASER1
//     robot_*), at the same time as the scan.
//   - Every other line (PARAM, NEFF, SYNC, comments, blank lines, unknown words) is skipped
//     and counted by its first word.
// A malformed line of a known message gives Error "NAME:LINE: MESSAGE: what is wrong".
#pragma once

#include <string>
#include <string_view>

#include "base/error.h"
#include "import/imported_log.h"

namespace adit {

// Sensor ids of the CARMEN importer (stable: a frame log written from one keeps them).
constexpr std::uint16_t kCarmenFrontLaserId = 0;
constexpr std::uint16_t kCarmenOdometryId = 1;

// `name` (usually the file path) starts every error message.
Outcome<ImportedLog> ParseCarmen(std::string_view text, const std::string& name);

// Reads `path`; gzip is recognised by its magic bytes, not by the file name.
Outcome<ImportedLog> ReadCarmenFile(const std::string& path);

}  // namespace adit
