// The three ROS 1 message types the bag importer reads, decoded by hand from their
// serialization (little-endian; a string or variable array is a uint32 count then its
// elements; fixed arrays have no count). A connection's md5sum names the exact message
// definition, so a layout is never guessed: other md5sums are refused by the reader.
// Decoding checks every count against the bytes left before allocating, and that the
// message is used up exactly, so damaged bytes give an error, never a huge allocation.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rosbag/bag_format.h"

namespace adit {

constexpr const char* kRosLaserScanType = "sensor_msgs/LaserScan";
constexpr const char* kRosLaserScanMd5 = "90c7ef2dc6895d81024acba2ac42f369";
constexpr const char* kRosOdometryType = "nav_msgs/Odometry";
constexpr const char* kRosOdometryMd5 = "cd5e73d190d741a2f92e81eda573aca7";
constexpr const char* kRosTfMessageType = "tf2_msgs/TFMessage";
constexpr const char* kRosTfMessageMd5 = "94810edda583a504dfda3829e70d7eec";

struct RosHeader {
  std::uint32_t seq = 0;
  BagTime stamp;
  std::string frame_id;
};

struct RosQuaternion {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double w = 1.0;
};

// sensor_msgs/LaserScan without its intensities (read past, not kept).
struct RosLaserScan {
  RosHeader header;
  float angle_min = 0.0f;
  float angle_max = 0.0f;
  float angle_increment = 0.0f;
  float time_increment = 0.0f;
  float scan_time = 0.0f;
  float range_min = 0.0f;
  float range_max = 0.0f;
  std::vector<float> ranges;
};

// nav_msgs/Odometry: the pose only (covariances and twist are read past).
struct RosOdometry {
  RosHeader header;
  std::string child_frame_id;
  double position[3] = {0.0, 0.0, 0.0};
  RosQuaternion orientation;
};

// One geometry_msgs/TransformStamped of a tf2_msgs/TFMessage.
struct RosTransform {
  RosHeader header;  // header.frame_id is the parent frame
  std::string child_frame_id;
  double translation[3] = {0.0, 0.0, 0.0};
  RosQuaternion rotation;
};

// Each returns why the bytes are not that message, or nullopt.
std::optional<std::string> DecodeLaserScan(std::string_view bytes, RosLaserScan* scan);
std::optional<std::string> DecodeOdometry(std::string_view bytes, RosOdometry* odometry);
std::optional<std::string> DecodeTfMessage(std::string_view bytes, std::vector<RosTransform>* transforms);

}  // namespace adit
