// Imports a ROS 1 bag (format 2.0; none, bz2 or lz4 chunks; not encrypted) into frames: one
// sensor_msgs/LaserScan topic becomes the front laser, one nav_msgs/Odometry topic the
// odometry. This header is ROS-free; only src/rosbag/ sees ROS. docs/import.md says how
// each field maps, and why the bag is parsed here (bag_format.h, ros_messages.h) rather
// than by librosbag_storage.
#pragma once

#include <cstdint>
#include <string>

#include "base/error.h"
#include "import/imported_log.h"

namespace adit {

// Sensor ids of the bag importer: the same as the CARMEN importer's, so a consumer routes
// the two kinds of log alike.
constexpr std::uint16_t kBagLaserId = 0;     // "front_horizontal"
constexpr std::uint16_t kBagOdometryId = 1;  // "odometry"

struct BagImportOptions {
  // The LaserScan topic. Empty: the bag's sensor_msgs/LaserScan topic; if it has several,
  // the first in byte order of the names ("/base_scan" before "/scan"). None is an error.
  std::string laser_topic;
  // The Odometry topic. Empty: the bag's nav_msgs/Odometry topic, ties as above; a bag
  // without one imports without odometry (the core must work without it).
  std::string odom_topic;
};

// Reads the whole bag at `path`. Times are header.stamp (what the Kümmerle relations files
// match); a zero (unset) stamp takes the bag's receive time and counts as a repair. Ranges
// follow REP-117: +inf -> range_max, -inf, NaN, negative or below range_min -> 0 (no valid
// return). The laser's mount comes from /tf_static when it links the scan's frame to the
// odometry's child frame. Every error is "PATH: why"; a damaged file is an error, never a
// crash (tests/rosbag/bag_reader_test.cc flips bytes all over a real bag).
Outcome<ImportedLog> ReadRosBag(const std::string& path, const BagImportOptions& options);

}  // namespace adit
