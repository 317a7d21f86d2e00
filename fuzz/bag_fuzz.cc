// Fuzz target: bytes as a ROS 1 bag, through the hand-written bag parser and the three
// message decoders (docs/import.md says why the parser is ours). Invariants beyond "no
// crash" (the sanitizers catch out-of-bounds reads and huge allocations from bad counts):
//  - a parse error names the bag;
//  - a LaserScan that decodes and converts gives a frame that passes CheckFrame, so nothing
//    invalid can reach a frame log from a damaged bag.
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "io/frame_validate.h"
#include "rosbag/bag_convert.h"
#include "rosbag/bag_format.h"
#include "rosbag/ros_messages.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace adit;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto bag = ParseBagRecords(bytes, "f.bag");
  if (!bag.ok()) {
    if (bag.error().message.rfind("f.bag: ", 0) != 0) std::abort();
    return 0;
  }
  SensorTable sensors;
  sensors.sensors.push_back({0, SensorKind::kLaserHorizontal, "front_horizontal", {}});
  for (const auto& message : bag.value().messages) {
    RosLaserScan ros_scan;
    if (!DecodeLaserScan(message.data, &ros_scan)) {
      LaserScan scan;
      if (!ConvertScan(ros_scan, 0, &scan) && CheckFrame(Frame{0, scan}, sensors)) std::abort();
    }
    RosOdometry odometry;
    DecodeOdometry(message.data, &odometry);
    std::vector<RosTransform> transforms;
    if (!DecodeTfMessage(message.data, &transforms) && !transforms.empty()) {
      MountFromStaticTransforms(transforms, "base_link", "laser");
    }
  }
  return 0;
}
