// The ROS 1 bag importer (rosbag/bag_reader.h) on real bags: the fixture cuts of the
// Intel, fr079 and fr-clinic bags (fixtures/logs/SOURCES.md) import with the right counts,
// beams, angles, stamps and laser mounts, and give the same frames as librosbag_storage +
// the ROS message types (the oracle); a [shared] case imports the three whole bags of
// ../shared/data when that folder exists (it passes, doing nothing, where it does not).
#include <catch2/catch.hpp>

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/frame_validate.h"
#include "rosbag/bag_convert.h"
#include "rosbag/bag_reader.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Fixture(const std::string& name) { return std::string(ADIT_SOURCE_DIR) + "/fixtures/logs/" + name; }

int CountInvalidFrames(const ImportedLog& log) {
  TimeOrderCheck order;
  int invalid = CheckSensorTable(log.sensors) ? 1 : 0;
  for (const Frame& frame : log.frames) {
    if (CheckFrame(frame, log.sensors) || order.Accept(frame)) ++invalid;
  }
  return invalid;
}

ImportedLog Read(const std::string& path) {
  Outcome<ImportedLog> log = ReadRosBag(path, {});
  INFO((log.ok() ? std::string() : log.error().message));
  REQUIRE(log.ok());
  CHECK(CountInvalidFrames(log.value()) == 0);
  return std::move(log).value();
}

LaserScan FirstScan(const ImportedLog& log) {
  for (const Frame& frame : log.frames) {
    if (const auto* scan = std::get_if<LaserScan>(&frame.data)) return *scan;
  }
  return LaserScan{};  // no scan: its empty ranges fail the caller's checks
}

TEST_CASE("fixture: the first 60 s of the Intel bag", "[bag][fixture]") {
  const ImportedLog log = Read(Fixture("intel-first60s.bag"));
  CHECK(log.stats.lines == 1503);
  CHECK(log.stats.scans == 306);
  CHECK(log.stats.odometry == 598);
  CHECK(log.frames.size() == 904);
  CHECK(log.stats.skipped == std::map<std::string, std::int64_t>{{"/tf", 598}, {"/tf_static", 1}});
  CHECK(log.stats.time_repairs == 0);
  CHECK(log.frames.front().time_us == 976052857337284);  // /odom header.stamp 976052857.337283969
  const LaserScan& scan = FirstScan(log);
  CHECK(scan.ranges_m.size() == 180);
  CHECK(scan.angle_min_rad == static_cast<float>(-kPi / 2));  // float in the message
  CHECK(scan.angle_increment_rad == Approx(kPi / 179).epsilon(1e-6));
  CHECK(scan.range_max_m == 80.0f);
  CHECK(log.frames[1].time_us == 976052857337530);  // the first scan's stamp
  CHECK(std::holds_alternative<LaserScan>(log.frames[1].data));
  CHECK(log.sensors.sensors[0].T_base_sensor.x_m == 0.0);  // tf_static: laser at the base
}

TEST_CASE("fixture: fr079 and fr-clinic carry their laser mounts", "[bag][fixture]") {
  const ImportedLog fr079 = Read(Fixture("fr079-first60s.bag"));
  CHECK(fr079.stats.scans == 279);
  CHECK(fr079.stats.odometry == 504);
  CHECK(FirstScan(fr079).ranges_m.size() == 360);
  CHECK(FirstScan(fr079).angle_increment_rad == Approx(kPi / 359).epsilon(1e-6));
  CHECK(fr079.sensors.sensors[0].T_base_sensor.x_m == Approx(0.04));
  CHECK(fr079.frames.front().time_us == 1211520329);  // relative stamps, as in fr079.clf
  const ImportedLog clinic = Read(Fixture("fr-clinic_robotlaser-first240s.bag"));
  CHECK(clinic.stats.scans == 128);
  CHECK(clinic.stats.odometry == 128);
  CHECK(FirstScan(clinic).ranges_m.size() == 181);
  CHECK(FirstScan(clinic).range_max_m == 81.9f);
  CHECK(clinic.sensors.sensors[0].T_base_sensor.x_m == Approx(0.22));
}

// A total order on frames, to compare two readers whose order differs only among frames of
// equal time (rosbag orders equal receive times by its index, the reader by file position).
std::vector<double> Key(const Frame& frame) {
  std::vector<double> key = {static_cast<double>(frame.time_us), static_cast<double>(frame.data.index())};
  if (const auto* scan = std::get_if<LaserScan>(&frame.data)) key.insert(key.end(), scan->ranges_m.begin(), scan->ranges_m.end());
  if (const auto* odom = std::get_if<Odometry>(&frame.data)) key.insert(key.end(), {odom->x_m, odom->y_m, odom->yaw_rad});
  return key;
}

void SortByKey(std::vector<Frame>* frames) {
  std::sort(frames->begin(), frames->end(), [](const Frame& a, const Frame& b) { return Key(a) < Key(b); });
}

// The frames librosbag_storage and the ROS message types give, converted by the same rules.
std::vector<Frame> FramesWithRosbag(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<Frame> frames;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    if (const auto scan = m.instantiate<sensor_msgs::LaserScan>()) {
      RosLaserScan decoded;
      decoded.range_min = scan->range_min;
      decoded.range_max = scan->range_max;
      decoded.angle_min = scan->angle_min;
      decoded.angle_increment = scan->angle_increment;
      decoded.ranges = scan->ranges;
      LaserScan converted;
      REQUIRE_FALSE(ConvertScan(decoded, kBagLaserId, &converted).has_value());
      frames.push_back({StampToUs({scan->header.stamp.sec, scan->header.stamp.nsec}), converted});
    } else if (const auto odom = m.instantiate<nav_msgs::Odometry>()) {
      const auto& q = odom->pose.pose.orientation;
      frames.push_back({StampToUs({odom->header.stamp.sec, odom->header.stamp.nsec}),
                        Odometry{kBagOdometryId, odom->pose.pose.position.x, odom->pose.pose.position.y,
                                 YawOf({q.x, q.y, q.z, q.w})}});
    }
  }
  SortByKey(&frames);
  return frames;
}

TEST_CASE("the fixtures give the frames librosbag_storage gives", "[bag][fixture]") {
  for (const char* name : {"intel-first60s.bag", "fr079-first60s.bag", "fr-clinic_robotlaser-first240s.bag"}) {
    INFO(name);
    ImportedLog log = Read(Fixture(name));
    const std::vector<Frame> oracle = FramesWithRosbag(Fixture(name));
    SortByKey(&log.frames);
    REQUIRE(log.frames.size() == oracle.size());
    for (std::size_t i = 0; i < oracle.size(); ++i) {
      INFO("frame " << i);
      REQUIRE(log.frames[i].time_us == oracle[i].time_us);
      REQUIRE(log.frames[i].data.index() == oracle[i].data.index());
      if (const auto* scan = std::get_if<LaserScan>(&log.frames[i].data)) {
        const auto& expected = std::get<LaserScan>(oracle[i].data);
        CHECK(scan->ranges_m == expected.ranges_m);
        CHECK(scan->angle_min_rad == expected.angle_min_rad);
        CHECK(scan->angle_increment_rad == expected.angle_increment_rad);
        CHECK(scan->range_max_m == expected.range_max_m);
      } else {
        const auto& odom = std::get<Odometry>(log.frames[i].data);
        const auto& expected = std::get<Odometry>(oracle[i].data);
        CHECK(odom.x_m == expected.x_m);
        CHECK(odom.y_m == expected.y_m);
        CHECK(odom.yaw_rad == expected.yaw_rad);
      }
    }
  }
}

TEST_CASE("the three bags of shared/data import whole", "[bag][shared]") {
  const std::string dir = std::string(ADIT_SOURCE_DIR) + "/../shared/data/carmen/inesctec_slam_benchmark/";
  if (!std::filesystem::exists(dir)) {
    SUCCEED("../shared/data is absent: skipped");
    return;
  }
  const ImportedLog intel = Read(dir + "intel.orig.bag");
  CHECK(intel.stats.scans == 13631);
  CHECK(intel.stats.odometry == 26915);
  CHECK(intel.frames.size() == 40546);
  const ImportedLog fr079 = Read(dir + "fr079.orig.bag");
  CHECK(fr079.stats.scans == 4934);
  CHECK(fr079.stats.odometry == 8951);
  const ImportedLog clinic = Read(dir + "fr-clinic_robotlaser.orig.bag");
  CHECK(clinic.stats.scans == 6917);
  CHECK(clinic.stats.odometry == 6917);
  CHECK(UsToSeconds(clinic.frames.back().time_us) == Approx(1232663298.32));
}

}  // namespace
}  // namespace adit
