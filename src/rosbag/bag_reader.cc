#include "rosbag/bag_reader.h"

#include <map>
#include <vector>

#include "io/file.h"
#include "io/frame_validate.h"
#include "rosbag/bag_convert.h"
#include "rosbag/bag_format.h"
#include "rosbag/ros_messages.h"

namespace adit {
namespace {

constexpr const char* kStaticTfTopic = "/tf_static";
constexpr std::size_t kMaxTopicsListed = 20;  // an error lists at most this many topics

using TopicTypes = std::map<std::string, std::string>;  // topic -> datatype, in name order

// A topic's type is that of its first connection (by id); others must agree when read.
TopicTypes ListTopics(const BagRecords& bag) {
  TopicTypes topics;
  for (const auto& entry : bag.connections) topics.emplace(entry.second.topic, entry.second.type);
  return topics;
}

std::string Describe(const TopicTypes& topics) {
  if (topics.empty()) return "the bag has no topics";
  std::string out = "topics:";
  std::size_t listed = 0;
  for (const auto& [topic, type] : topics) {
    if (listed++ == kMaxTopicsListed) return out + " and " + std::to_string(topics.size() - kMaxTopicsListed) + " more";
    out += " " + topic + " (" + type + ")";
  }
  return out;
}

// The topic asked for, or the first of `type` in name order. Empty if none and not required.
Outcome<std::string> ChooseTopic(const TopicTypes& topics, const std::string& wanted, const std::string& type,
                                 bool required, const std::string& path) {
  if (!wanted.empty()) {
    const auto it = topics.find(wanted);
    if (it == topics.end()) return Error{path + ": no topic " + wanted + " in the bag; " + Describe(topics)};
    if (it->second != type) {
      return Error{path + ": topic " + wanted + " is " + it->second + ", not " + type + "; " + Describe(topics)};
    }
    return wanted;
  }
  for (const auto& [topic, topic_type] : topics) {
    if (topic_type == type) return topic;
  }
  if (required) return Error{path + ": no " + type + " topic; " + Describe(topics)};
  return std::string();
}

// What the message loop learns besides the frames.
struct LoopState {
  std::string laser_topic;
  std::string odom_topic;
  std::int64_t scans_seen = 0;
  std::int64_t odometry_seen = 0;
  std::string laser_frame;  // header.frame_id of the first scan
  std::string base_frame;   // child_frame_id of the first odometry message
  std::vector<RosTransform> static_transforms;
};

Status CheckDefinition(const BagConnection& c, const char* type, const char* md5sum, const std::string& where) {
  if (c.type == type && c.md5sum == md5sum) return std::nullopt;
  return Error{where + "its connection is " + c.type + " with md5sum " + c.md5sum + "; this reader decodes " + type +
               " with md5sum " + md5sum};
}

// A frame's time: header.stamp, or the receive time if the stamp was never set.
TimeUs FrameTime(const BagTime& stamp, const BagTime& receive_time, ImportStats* stats) {
  if (stamp.sec != 0 || stamp.nsec != 0) return StampToUs(stamp);
  ++stats->time_repairs;
  return StampToUs(receive_time);
}

Status ConvertScanMessage(const BagMessage& m, const BagConnection& c, LoopState* state, ImportedLog* log,
                          const std::string& where) {
  if (auto error = CheckDefinition(c, kRosLaserScanType, kRosLaserScanMd5, where)) return error;
  RosLaserScan message;
  if (auto why = DecodeLaserScan(m.data, &message)) return Error{where + *why};
  LaserScan scan;
  if (auto why = ConvertScan(message, kBagLaserId, &scan)) return Error{where + *why};
  if (state->laser_frame.empty()) state->laser_frame = message.header.frame_id;
  Frame frame{FrameTime(message.header.stamp, m.receive_time, &log->stats), std::move(scan)};
  if (auto why = CheckFrame(frame, log->sensors)) return Error{where + *why};
  log->frames.push_back(std::move(frame));
  return std::nullopt;
}

Status ConvertOdometryMessage(const BagMessage& m, const BagConnection& c, LoopState* state, ImportedLog* log,
                              const std::string& where) {
  if (auto error = CheckDefinition(c, kRosOdometryType, kRosOdometryMd5, where)) return error;
  RosOdometry message;
  if (auto why = DecodeOdometry(m.data, &message)) return Error{where + *why};
  if (state->base_frame.empty()) state->base_frame = message.child_frame_id;
  Frame frame{FrameTime(message.header.stamp, m.receive_time, &log->stats), ConvertOdometry(message, kBagOdometryId)};
  if (auto why = CheckFrame(frame, log->sensors)) return Error{where + *why};
  log->frames.push_back(std::move(frame));
  return std::nullopt;
}

// One message: a scan, an odometry reading, the static transforms, or skipped.
Status ConvertMessage(const BagMessage& m, const BagConnection& c, LoopState* state, ImportedLog* log,
                      const std::string& path) {
  if (c.topic == state->laser_topic) {
    const std::string where = path + ": " + c.topic + " message " + std::to_string(++state->scans_seen) + ": ";
    return ConvertScanMessage(m, c, state, log, where);
  }
  if (c.topic == state->odom_topic) {
    const std::string where = path + ": " + c.topic + " message " + std::to_string(++state->odometry_seen) + ": ";
    return ConvertOdometryMessage(m, c, state, log, where);
  }
  ++log->stats.skipped[c.topic];
  if (c.topic == kStaticTfTopic && c.type == kRosTfMessageType && c.md5sum == kRosTfMessageMd5) {
    std::vector<RosTransform> transforms;
    if (auto why = DecodeTfMessage(m.data, &transforms)) return Error{path + ": " + c.topic + " message: " + *why};
    state->static_transforms.insert(state->static_transforms.end(), transforms.begin(), transforms.end());
  }
  return std::nullopt;
}

}  // namespace

Outcome<ImportedLog> ReadRosBag(const std::string& path, const BagImportOptions& options) {
  Outcome<std::string> bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.error();
  Outcome<BagRecords> bag = ParseBagRecords(bytes.value(), path);
  if (!bag.ok()) return bag.error();
  // 1. Choose the topics.
  const TopicTypes topics = ListTopics(bag.value());
  Outcome<std::string> laser_topic = ChooseTopic(topics, options.laser_topic, kRosLaserScanType, true, path);
  if (!laser_topic.ok()) return laser_topic.error();
  Outcome<std::string> odom_topic = ChooseTopic(topics, options.odom_topic, kRosOdometryType, false, path);
  if (!odom_topic.ok()) return odom_topic.error();
  ImportedLog log;
  log.sensors.sensors.push_back({kBagLaserId, SensorKind::kLaserHorizontal, "front_horizontal", {}});
  log.sensors.sensors.push_back({kBagOdometryId, SensorKind::kOdometry, "odometry", {}});
  // 2. Every message in file order (rosbag's own order for a bag written by one recorder).
  LoopState state;
  state.laser_topic = laser_topic.value();
  state.odom_topic = odom_topic.value();
  log.stats.lines = static_cast<std::int64_t>(bag.value().messages.size());
  log.frames.reserve(bag.value().messages.size());
  for (const BagMessage& m : bag.value().messages) {
    const BagConnection& c = bag.value().connections.at(m.connection);  // ParseBagRecords checked it exists
    if (auto error = ConvertMessage(m, c, &state, &log, path)) return *error;
  }
  log.stats.scans = state.scans_seen;
  log.stats.odometry = state.odometry_seen;
  // 3. The laser mount, if /tf_static links the scan frame to the base frame.
  const std::string base_frame = state.base_frame.empty() ? "base_link" : state.base_frame;
  if (auto mount = MountFromStaticTransforms(state.static_transforms, base_frame, state.laser_frame)) {
    log.sensors.sensors[0].T_base_sensor = *mount;
  }
  // 4. Stamps, not receive times, order the frames.
  SortFramesByTime(&log.frames);
  return log;
}

}  // namespace adit
