// Decoded ROS message -> frame conversions (rosbag/bag_convert.h), on messages built here: exact
// stamps, REP-117 range rules, yaw from quaternions (at 0, tiny, generic and near pi),
// and the /tf_static chain that gives the laser's mount pose.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "rosbag/bag_convert.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

RosQuaternion YawQuaternion(double yaw_rad, double scale = 1.0) {
  RosQuaternion q;
  q.w = scale * std::cos(yaw_rad / 2);
  q.z = scale * std::sin(yaw_rad / 2);
  return q;
}

RosTransform Link(const std::string& parent, const std::string& child, double x, double y, double z,
                  double yaw_rad) {
  RosTransform t;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.translation[0] = x;
  t.translation[1] = y;
  t.translation[2] = z;
  t.rotation = YawQuaternion(yaw_rad);
  return t;
}

TEST_CASE("stamps convert to microseconds exactly, rounding the nanoseconds", "[bag_convert]") {
  CHECK(StampToUs({976052857, 337283969}) == 976052857337284);
  CHECK(StampToUs({1211, 520329000}) == 1211520329);
  CHECK(StampToUs({5, 499}) == 5000000);
  CHECK(StampToUs({5, 500}) == 5000001);
  CHECK(StampToUs({5, 999999600}) == 6000000);
  CHECK(StampToUs({4294967295u, 999999999}) == 4294967296000000);  // the largest stamp
}

TEST_CASE("ranges follow REP-117", "[bag_convert]") {
  RosLaserScan message;
  message.angle_min = -1.5f;
  message.angle_increment = 0.25f;
  message.range_min = 0.1f;
  message.range_max = 80.0f;
  const float inf = std::numeric_limits<float>::infinity();
  message.ranges = {1.0f, inf, -inf, std::numeric_limits<float>::quiet_NaN(), -1.0f, 0.05f, 0.1f, 80.5f};
  LaserScan scan;
  REQUIRE_FALSE(ConvertScan(message, 7, &scan).has_value());
  CHECK(scan.sensor_id == 7);
  CHECK(scan.angle_min_rad == -1.5);
  CHECK(scan.angle_increment_rad == 0.25);
  CHECK(scan.range_max_m == 80.0f);
  // +inf: nothing within range; -inf, NaN, negative, below range_min: no valid return;
  // above range_max is kept (frame.h: >= range_max means nothing within range).
  CHECK(scan.ranges_m == std::vector<float>{1.0f, 80.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.1f, 80.5f});
}

TEST_CASE("a scan without a usable range_max is refused", "[bag_convert]") {
  RosLaserScan message;
  message.ranges = {1.0f};
  LaserScan scan;
  for (float range_max : {0.0f, -1.0f, std::numeric_limits<float>::infinity(), std::nanf("")}) {
    message.range_max = range_max;
    const std::optional<std::string> why = ConvertScan(message, 0, &scan);
    REQUIRE(why.has_value());
    CHECK(why->find("range_max") == 0);
  }
}

TEST_CASE("yaw from a quaternion", "[bag_convert]") {
  CHECK(YawOf(YawQuaternion(0.0)) == 0.0);
  CHECK(YawOf(YawQuaternion(1e-8)) == Approx(1e-8).margin(1e-20));
  CHECK(YawOf(YawQuaternion(0.3)) == Approx(0.3).margin(1e-15));
  CHECK(YawOf(YawQuaternion(-2.5)) == Approx(-2.5).margin(1e-15));
  CHECK(std::fabs(YawOf(YawQuaternion(kPi - 1e-9))) == Approx(kPi - 1e-9).margin(1e-12));
  CHECK(YawOf(YawQuaternion(0.3, 2.0)) == Approx(0.3).margin(1e-15));  // not normalised
}

TEST_CASE("odometry keeps x, y and the yaw", "[bag_convert]") {
  RosOdometry message;
  message.position[0] = -3.03429;
  message.position[1] = 8.29121;
  message.position[2] = 5.0;  // 3-D part: not used
  message.orientation = YawQuaternion(0.75);
  const Odometry odom = ConvertOdometry(message, 1);
  CHECK(odom.sensor_id == 1);
  CHECK(odom.x_m == -3.03429);
  CHECK(odom.y_m == 8.29121);
  CHECK(odom.yaw_rad == Approx(0.75).margin(1e-15));
}

TEST_CASE("mount from one static transform, with or without a leading slash", "[bag_convert]") {
  const std::vector<RosTransform> tf = {Link("base_link", "laser", 0.22, 0, 0, 0)};
  const std::optional<MountPose> mount = MountFromStaticTransforms(tf, "/base_link", "/laser");
  REQUIRE(mount.has_value());
  CHECK(mount->x_m == 0.22);
  CHECK(mount->y_m == 0.0);
  CHECK(mount->yaw_rad == 0.0);
  CHECK(MountFromStaticTransforms(tf, "base_link", "base_link")->x_m == 0.0);  // the base itself
}

TEST_CASE("mount through a chain of static transforms", "[bag_convert]") {
  // base_link -> mast: 0.5 m up, turned 90 degrees left; mast -> laser: 0.1 m along mast x.
  const std::vector<RosTransform> tf = {Link("mast", "laser", 0.1, 0, 0, 0.2),
                                        Link("base_link", "mast", 0.3, 0, 0.5, kPi / 2)};
  const std::optional<MountPose> mount = MountFromStaticTransforms(tf, "base_link", "laser");
  REQUIRE(mount.has_value());
  CHECK(mount->x_m == Approx(0.3));
  CHECK(mount->y_m == Approx(0.1));
  CHECK(mount->z_m == Approx(0.5));
  CHECK(mount->yaw_rad == Approx(kPi / 2 + 0.2));
  CHECK(std::fabs(mount->roll_rad) < 1e-12);
  CHECK(std::fabs(mount->pitch_rad) < 1e-12);
}

TEST_CASE("no mount when the frames are not linked or the links loop", "[bag_convert]") {
  CHECK_FALSE(MountFromStaticTransforms({Link("base_link", "camera", 1, 0, 0, 0)}, "base_link", "laser"));
  CHECK_FALSE(MountFromStaticTransforms({Link("a", "b", 1, 0, 0, 0), Link("b", "a", 1, 0, 0, 0)}, "base_link", "a"));
  CHECK_FALSE(MountFromStaticTransforms({Link("base_link", "laser", std::nan(""), 0, 0, 0)}, "base_link", "laser"));
}

TEST_CASE("a later static transform of the same child replaces the earlier", "[bag_convert]") {
  const std::vector<RosTransform> tf = {Link("base_link", "laser", 0.1, 0, 0, 0),
                                        Link("base_link", "laser", 0.04, 0, 0, 0)};
  CHECK(MountFromStaticTransforms(tf, "base_link", "laser")->x_m == 0.04);
}

}  // namespace
}  // namespace adit
