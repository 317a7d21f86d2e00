// Hand decoders of ROS 1 messages (rosbag/ros_messages.h) against ROS's own serialization
// as the oracle: messages built with the ROS message types and serialized by
// roscpp_serialization decode to the same numbers; md5sums match ROS's; every cut of the
// bytes, extra bytes and a counted array longer than the message are errors.
#include <catch2/catch.hpp>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/serialization.h>
#include <sensor_msgs/LaserScan.h>

#include <limits>
#include <string>
#include <vector>

#include "rosbag/ros_messages.h"

namespace adit {
namespace {

template <class T>
std::string Serialize(const T& message) {
  std::string bytes(ros::serialization::serializationLength(message), '\0');
  ros::serialization::OStream out(reinterpret_cast<std::uint8_t*>(bytes.data()), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, message);
  return bytes;
}

sensor_msgs::LaserScan RosScan() {
  sensor_msgs::LaserScan scan;
  scan.header.seq = 7;
  scan.header.stamp = ros::Time(976052857, 337530017);
  scan.header.frame_id = "laser";
  scan.angle_min = -1.5707964f;
  scan.angle_max = 1.5707964f;
  scan.angle_increment = 0.017550798f;
  scan.time_increment = 1e-5f;
  scan.scan_time = 0.2f;
  scan.range_min = 0.1f;
  scan.range_max = 80.0f;
  scan.ranges = {1.5f, std::numeric_limits<float>::infinity(), 0.25f};
  scan.intensities = {10.0f, 20.0f, 30.0f};
  return scan;
}

nav_msgs::Odometry RosOdom() {
  nav_msgs::Odometry odom;
  odom.header.stamp = ros::Time(1211, 530144000);
  odom.header.frame_id = "odom";
  odom.child_frame_id = "base_link";
  odom.pose.pose.position.x = -3.03429;
  odom.pose.pose.position.y = 8.29121;
  odom.pose.pose.position.z = 0.5;
  odom.pose.pose.orientation.z = 0.0103136;
  odom.pose.pose.orientation.w = 0.99994681;
  odom.pose.covariance[0] = 99.0;  // after the pose: must be read past, not into it
  odom.twist.twist.linear.x = 0.3;
  return odom;
}

TEST_CASE("md5sums are ROS's", "[ros_messages]") {
  CHECK(std::string(kRosLaserScanMd5) == ros::message_traits::MD5Sum<sensor_msgs::LaserScan>::value());
  CHECK(std::string(kRosLaserScanType) == ros::message_traits::DataType<sensor_msgs::LaserScan>::value());
  CHECK(std::string(kRosOdometryMd5) == ros::message_traits::MD5Sum<nav_msgs::Odometry>::value());
  CHECK(std::string(kRosOdometryType) == ros::message_traits::DataType<nav_msgs::Odometry>::value());
}

TEST_CASE("LaserScan decodes to ROS's numbers", "[ros_messages]") {
  const sensor_msgs::LaserScan expected = RosScan();
  RosLaserScan scan;
  REQUIRE_FALSE(DecodeLaserScan(Serialize(expected), &scan).has_value());
  CHECK(scan.header.seq == 7);
  CHECK(scan.header.stamp.sec == 976052857);
  CHECK(scan.header.stamp.nsec == 337530017);
  CHECK(scan.header.frame_id == "laser");
  CHECK(scan.angle_min == expected.angle_min);
  CHECK(scan.angle_max == expected.angle_max);
  CHECK(scan.angle_increment == expected.angle_increment);
  CHECK(scan.time_increment == expected.time_increment);
  CHECK(scan.scan_time == expected.scan_time);
  CHECK(scan.range_min == expected.range_min);
  CHECK(scan.range_max == expected.range_max);
  CHECK(scan.ranges == expected.ranges);
}

TEST_CASE("Odometry decodes its pose and reads past covariance and twist", "[ros_messages]") {
  const nav_msgs::Odometry expected = RosOdom();
  RosOdometry odom;
  REQUIRE_FALSE(DecodeOdometry(Serialize(expected), &odom).has_value());
  CHECK(odom.header.stamp.sec == 1211);
  CHECK(odom.header.stamp.nsec == 530144000);
  CHECK(odom.child_frame_id == "base_link");
  CHECK(odom.position[0] == expected.pose.pose.position.x);
  CHECK(odom.position[1] == expected.pose.pose.position.y);
  CHECK(odom.position[2] == expected.pose.pose.position.z);
  CHECK(odom.orientation.z == expected.pose.pose.orientation.z);
  CHECK(odom.orientation.w == expected.pose.pose.orientation.w);
}

TEST_CASE("TFMessage decodes every transform", "[ros_messages]") {
  std::vector<geometry_msgs::TransformStamped> expected(2);  // tf2_msgs/TFMessage is this array
  expected[0].header.frame_id = "base_link";
  expected[0].child_frame_id = "laser";
  expected[0].transform.translation.x = 0.22;
  expected[0].transform.rotation.w = 1.0;
  expected[1].header.frame_id = "odom";
  expected[1].child_frame_id = "base_link";
  expected[1].transform.translation.y = -1.0;
  expected[1].transform.rotation.z = 1.0;
  std::vector<RosTransform> transforms;
  REQUIRE_FALSE(DecodeTfMessage(Serialize(expected), &transforms).has_value());
  REQUIRE(transforms.size() == 2);
  CHECK(transforms[0].header.frame_id == "base_link");
  CHECK(transforms[0].child_frame_id == "laser");
  CHECK(transforms[0].translation[0] == 0.22);
  CHECK(transforms[0].rotation.w == 1.0);
  CHECK(transforms[1].translation[1] == -1.0);
  CHECK(transforms[1].rotation.z == 1.0);
  CHECK(transforms[1].rotation.w == 0.0);
}

TEST_CASE("every cut of a message and extra bytes are errors", "[ros_messages]") {
  const std::string scan_bytes = Serialize(RosScan());
  const std::string odom_bytes = Serialize(RosOdom());
  RosLaserScan scan;
  RosOdometry odom;
  for (std::size_t n = 0; n < scan_bytes.size(); ++n) {
    INFO(n);
    CHECK(DecodeLaserScan(scan_bytes.substr(0, n), &scan).has_value());
  }
  for (std::size_t n = 0; n < odom_bytes.size(); ++n) {
    INFO(n);
    CHECK(DecodeOdometry(odom_bytes.substr(0, n), &odom).has_value());
  }
  CHECK(*DecodeLaserScan(scan_bytes + "x", &scan) == "does not decode as sensor_msgs/LaserScan (1 bytes left over)");
  CHECK(*DecodeOdometry(odom_bytes.substr(0, 100), &odom) ==
        "does not decode as nav_msgs/Odometry (a field runs past the end)");
}

TEST_CASE("a count longer than the message is refused before allocating", "[ros_messages]") {
  sensor_msgs::LaserScan empty;  // frame_id "" and no ranges: the ranges count is at byte 44
  std::string bytes = Serialize(empty);
  REQUIRE(bytes.size() == 52);
  bytes[44] = bytes[45] = bytes[46] = bytes[47] = '\xff';  // 4294967295 ranges
  RosLaserScan scan;
  CHECK(DecodeLaserScan(bytes, &scan).has_value());
  CHECK(scan.ranges.capacity() < 1000);
  std::vector<RosTransform> transforms;
  CHECK(DecodeTfMessage(std::string("\xff\xff\xff\x7f", 4), &transforms).has_value());
}

}  // namespace
}  // namespace adit
