#include "rosbag/bag_convert.h"

#include <Eigen/Geometry>

#include <cmath>
#include <map>

#include "io/frame_validate.h"

namespace adit {
namespace {

constexpr int kMaxTransformChain = 64;  // deeper than any robot's tf tree; also ends cycles

Eigen::Quaterniond ToEigen(const RosQuaternion& q) {
  Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  // A zero quaternion (an unset field) carries no rotation.
  if (!(e.norm() > 1e-12)) return Eigen::Quaterniond::Identity();
  return e.normalized();
}

MountPose ToMount(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  // ZYX Euler angles (yaw about z, then pitch about y, then roll about x), as tf's getRPY.
  const double sin_pitch = 2.0 * (q.w() * q.y() - q.z() * q.x());
  MountPose mount;
  mount.x_m = t.x();
  mount.y_m = t.y();
  mount.z_m = t.z();
  mount.roll_rad = std::atan2(2.0 * (q.w() * q.x() + q.y() * q.z()), 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()));
  mount.pitch_rad = std::asin(std::fmax(-1.0, std::fmin(1.0, sin_pitch)));
  mount.yaw_rad = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
  return mount;
}

}  // namespace

TimeUs StampToUs(const BagTime& stamp) {
  return static_cast<TimeUs>(stamp.sec) * kUsPerSecond + (static_cast<TimeUs>(stamp.nsec) + 500) / 1000;
}

std::optional<std::string> ConvertScan(const RosLaserScan& message, std::uint16_t sensor_id, LaserScan* scan) {
  const float range_max_m = message.range_max;
  if (!std::isfinite(range_max_m) || !(range_max_m > 0.0f)) {
    return "range_max " + std::to_string(range_max_m) + " is not a positive finite number";
  }
  // A range_min that is not a number or negative discards nothing.
  const float range_min_m = std::isfinite(message.range_min) ? message.range_min : 0.0f;
  scan->sensor_id = sensor_id;
  scan->angle_min_rad = message.angle_min;
  scan->angle_increment_rad = message.angle_increment;
  scan->range_max_m = range_max_m;
  scan->ranges_m.resize(message.ranges.size());
  for (std::size_t i = 0; i < message.ranges.size(); ++i) {
    const float r = message.ranges[i];
    float range_m = 0.0f;
    if (r == INFINITY) {
      range_m = range_max_m;
    } else if (std::isfinite(r) && r >= 0.0f && r >= range_min_m) {
      range_m = r;
    }
    scan->ranges_m[i] = range_m;
  }
  // Only what the frame checks accept leaves here (angles in range, 1..8192 beams), with
  // their reason: the bag fuzzer found a message with angle_min -2.6e33 that converted.
  SensorTable table;
  table.sensors.push_back(SensorInfo{sensor_id, SensorKind::kLaserHorizontal, "scan", {}});
  return CheckFrame(Frame{0, *scan}, table);
}

double YawOf(const RosQuaternion& q) {
  // The homogeneous form (w^2 + x^2 - y^2 - z^2 rather than 1 - 2 (y^2 + z^2)) is the same
  // for a unit quaternion and stays right for one that is not normalised.
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z);
}

Odometry ConvertOdometry(const RosOdometry& message, std::uint16_t sensor_id) {
  return Odometry{sensor_id, message.position[0], message.position[1], YawOf(message.orientation)};
}

std::string CanonicalFrame(const std::string& frame_id) {
  return !frame_id.empty() && frame_id[0] == '/' ? frame_id.substr(1) : frame_id;
}

std::optional<MountPose> MountFromStaticTransforms(const std::vector<RosTransform>& transforms,
                                                   const std::string& base_frame, const std::string& sensor_frame) {
  std::map<std::string, const RosTransform*> parent_of;  // child -> its transform
  for (const RosTransform& t : transforms) parent_of[CanonicalFrame(t.child_frame_id)] = &t;
  const std::string base = CanonicalFrame(base_frame);
  std::string frame = CanonicalFrame(sensor_frame);
  // T_frame_sensor, grown one link up at a time until frame is the base.
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (int depth = 0; depth <= kMaxTransformChain; ++depth) {
    if (frame == base) {
      const MountPose mount = ToMount(q, t);
      for (double v : {mount.x_m, mount.y_m, mount.z_m, mount.roll_rad, mount.pitch_rad, mount.yaw_rad}) {
        if (!std::isfinite(v)) return std::nullopt;  // a damaged transform is no mount
      }
      return mount;
    }
    const auto it = parent_of.find(frame);
    if (it == parent_of.end()) return std::nullopt;
    const RosTransform& link = *it->second;
    const Eigen::Quaterniond q_parent_frame = ToEigen(link.rotation);
    const Eigen::Vector3d t_parent_frame(link.translation[0], link.translation[1], link.translation[2]);
    t = q_parent_frame * t + t_parent_frame;
    q = q_parent_frame * q;
    frame = CanonicalFrame(link.header.frame_id);
  }
  return std::nullopt;
}

}  // namespace adit
