// Pure conversions from decoded ROS 1 messages (ros_messages.h) to adit frames, used by
// bag_reader.cc; kept apart from the bag I/O so that each rule (REP-117 ranges, exact
// stamps, yaw, the tf chain) is tested on a message built in the test.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/frame.h"
#include "rosbag/ros_messages.h"

namespace adit {

// Exact: seconds * 10^6 plus nanoseconds / 1000 rounded to nearest, in integers (a double
// of an epoch time carries only ~0.2 us).
TimeUs StampToUs(const BagTime& stamp);

// REP-117: +inf ("nothing within range") -> range_max; -inf ("too close"), NaN
// ("erroneous"), negative and below range_min (sensor_msgs/LaserScan: "should be
// discarded") -> 0, adit's "no valid return". Returns why the message cannot be a scan:
// range_max not positive and finite, or any reason of the frame checks (io/frame_validate.h:
// angles out of range, no beams or too many), so a scan it returns always passes them.
std::optional<std::string> ConvertScan(const RosLaserScan& message, std::uint16_t sensor_id, LaserScan* scan);

// Yaw (rotation about z) of a quaternion, from its ZYX Euler angles; the quaternion need
// not be normalised.
double YawOf(const RosQuaternion& q);

Odometry ConvertOdometry(const RosOdometry& message, std::uint16_t sensor_id);

// tf frame names with a leading '/' (tf1 style) and without it are the same frame.
std::string CanonicalFrame(const std::string& frame_id);

// T_base_sensor by chaining static transforms from `sensor_frame` up to `base_frame` (at
// most 64 links; a later transform of the same child replaces an earlier one, as in tf2).
// nullopt if the two frames are not linked or the result is not finite.
std::optional<MountPose> MountFromStaticTransforms(const std::vector<RosTransform>& transforms,
                                                   const std::string& base_frame, const std::string& sensor_frame);

}  // namespace adit
