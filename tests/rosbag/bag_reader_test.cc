// The ROS 1 bag importer (rosbag/bag_reader.h) on bags written here with
// librosbag_storage: topic choice by type and name, the errors that list topics, REP-117
// ranges, zero stamps and stamp order; garbage, empty, cut, damaged and missing files give
// errors, never a crash. Real bags: bag_fixture_test.cc.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Header.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "io/file.h"
#include "io/frame_validate.h"
#include "rosbag/bag_reader.h"

namespace adit {
namespace {

std::string Fixture(const std::string& name) { return std::string(ADIT_SOURCE_DIR) + "/fixtures/logs/" + name; }

// Unique per process: ctest runs test cases of several builds at once.
std::string TempPath(const std::string& name) {
  const std::string file = "adit_bag_reader_test_" + std::to_string(::getpid()) + "_" + name;
  return (std::filesystem::temp_directory_path() / file).string();
}

int CountInvalidFrames(const ImportedLog& log) {
  TimeOrderCheck order;
  int invalid = CheckSensorTable(log.sensors) ? 1 : 0;
  for (const Frame& frame : log.frames) {
    if (CheckFrame(frame, log.sensors) || order.Accept(frame)) ++invalid;
  }
  return invalid;
}

ImportedLog Read(const std::string& path, const BagImportOptions& options = {}) {
  Outcome<ImportedLog> log = ReadRosBag(path, options);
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

sensor_msgs::LaserScan Scan(double stamp_s, std::vector<float> ranges) {
  sensor_msgs::LaserScan scan;
  scan.header.stamp = ros::Time(stamp_s);
  scan.header.frame_id = "laser";
  scan.angle_min = -0.5f;
  scan.angle_increment = 0.5f;
  scan.range_min = 0.1f;
  scan.range_max = 30.0f;
  scan.ranges = std::move(ranges);
  return scan;
}

nav_msgs::Odometry Odom(double stamp_s, double x_m) {
  nav_msgs::Odometry odom;
  odom.header.stamp = ros::Time(stamp_s);
  odom.child_frame_id = "base_link";
  odom.pose.pose.position.x = x_m;
  odom.pose.pose.orientation.w = 1.0;
  return odom;
}

// A bag with two scan topics, odometry received out of stamp order, and a zero stamp.
std::string WriteTestBag(const std::string& name) {
  const std::string path = TempPath(name);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const float inf = std::numeric_limits<float>::infinity();
  bag.write("/scan", ros::Time(10.0), Scan(10.0, {1.0f, inf, std::nanf("")}));
  bag.write("/base_scan", ros::Time(10.0), Scan(10.0, {2.0f, 2.0f, 2.0f}));
  bag.write("/odom", ros::Time(10.1), Odom(10.2, 2.0));
  bag.write("/odom", ros::Time(10.2), Odom(10.1, 1.0));  // stamped before the one received earlier
  bag.write("/scan", ros::Time(11.0), Scan(0.0, {3.0f, 3.0f, 3.0f}));  // stamp never set
  bag.write("/chatter", ros::Time(11.0), Odom(11.0, 0.0).header);
  bag.close();
  return path;
}

TEST_CASE("topics are chosen by type, ties by name, or as asked", "[bag]") {
  const std::string path = WriteTestBag("choice.bag");
  const ImportedLog by_type = Read(path);
  CHECK(FirstScan(by_type).ranges_m == std::vector<float>{2.0f, 2.0f, 2.0f});  // "/base_scan" < "/scan"
  CHECK(by_type.stats.skipped == std::map<std::string, std::int64_t>{{"/chatter", 1}, {"/scan", 2}});
  CHECK(by_type.stats.lines == 6);
  const ImportedLog asked = Read(path, {"/scan", "/odom"});
  CHECK(asked.stats.scans == 2);
  CHECK(FirstScan(asked).ranges_m == std::vector<float>{1.0f, 30.0f, 0.0f});  // REP-117 through the reader
  std::remove(path.c_str());
}

TEST_CASE("frames are ordered by stamp; a zero stamp takes the receive time", "[bag]") {
  const std::string path = WriteTestBag("order.bag");
  const ImportedLog log = Read(path, {"/scan", ""});
  std::remove(path.c_str());
  REQUIRE(log.frames.size() == 4);
  CHECK(log.frames[0].time_us == 10000000);
  CHECK(log.frames[1].time_us == 10100000);
  CHECK(std::get<Odometry>(log.frames[1].data).x_m == 1.0);
  CHECK(log.frames[2].time_us == 10200000);
  CHECK(log.frames[3].time_us == 11000000);
  CHECK(log.stats.time_repairs == 1);
}

TEST_CASE("errors name the bag and list its topics", "[bag]") {
  const std::string path = WriteTestBag("errors.bag");
  const std::string topics =
      "topics: /base_scan (sensor_msgs/LaserScan) /chatter (std_msgs/Header) /odom (nav_msgs/Odometry) "
      "/scan (sensor_msgs/LaserScan)";
  Outcome<ImportedLog> missing = ReadRosBag(path, {"/front_scan", ""});
  Outcome<ImportedLog> wrong_type = ReadRosBag(path, {"", "/scan"});
  std::remove(path.c_str());
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message == path + ": no topic /front_scan in the bag; " + topics);
  REQUIRE_FALSE(wrong_type.ok());
  CHECK(wrong_type.error().message ==
        path + ": topic /scan is sensor_msgs/LaserScan, not nav_msgs/Odometry; " + topics);
}

TEST_CASE("a bag without a LaserScan topic is an error; without odometry it is not", "[bag]") {
  const std::string odom_only = TempPath("odom_only.bag");
  const std::string scan_only = TempPath("scan_only.bag");
  {
    rosbag::Bag bag(odom_only, rosbag::bagmode::Write);
    bag.write("/odom", ros::Time(1.0), Odom(1.0, 0.0));
  }
  {
    rosbag::Bag bag(scan_only, rosbag::bagmode::Write);
    bag.write("/scan", ros::Time(1.0), Scan(1.0, {1.0f, 1.0f, 1.0f}));
  }
  Outcome<ImportedLog> no_scan = ReadRosBag(odom_only, {});
  Outcome<ImportedLog> no_odom = ReadRosBag(scan_only, {});
  std::remove(odom_only.c_str());
  std::remove(scan_only.c_str());
  REQUIRE_FALSE(no_scan.ok());
  CHECK(no_scan.error().message == odom_only + ": no sensor_msgs/LaserScan topic; topics: /odom (nav_msgs/Odometry)");
  REQUIRE(no_odom.ok());
  CHECK(no_odom.value().stats.odometry == 0);
  CHECK(no_odom.value().frames.size() == 1);
}

TEST_CASE("a scan the frame checks refuse is an error naming the message", "[bag]") {
  const std::string path = TempPath("bad_scan.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/scan", ros::Time(1.0), Scan(1.0, {1.0f}));
    sensor_msgs::LaserScan wide = Scan(2.0, {1.0f, 1.0f});
    wide.angle_increment = 2.0f;
    bag.write("/scan", ros::Time(2.0), wide);
  }
  Outcome<ImportedLog> log = ReadRosBag(path, {});
  std::remove(path.c_str());
  REQUIRE_FALSE(log.ok());
  CHECK(log.error().message ==
        path + ": /scan message 2: scan angles out of range (|angle_min| <= 8 rad, |increment| <= 1 rad)");
}

std::string ReadError(const std::string& path) {
  Outcome<ImportedLog> log = ReadRosBag(path, {});
  REQUIRE_FALSE(log.ok());
  CHECK(log.error().message.rfind(path + ": ", 0) == 0);
  return log.error().message;
}

TEST_CASE("garbage, empty, cut and missing files are errors, not crashes", "[bag]") {
  const std::string garbage = TempPath("garbage.bag");
  const std::string empty = TempPath("empty.bag");
  const std::string cut = TempPath("cut.bag");
  REQUIRE_FALSE(WriteFileAtomic(garbage, "this is not a bag\n\x01\x02\x03").has_value());
  REQUIRE_FALSE(WriteFileAtomic(empty, "").has_value());
  const std::string bag_bytes = ReadFile(Fixture("intel-first60s.bag")).value();
  REQUIRE_FALSE(WriteFileAtomic(cut, bag_bytes.substr(0, bag_bytes.size() / 2)).has_value());
  CHECK(ReadError(garbage) == garbage + ": not a ROS bag (it does not start with \"#ROSBAG V2.0\")");
  CHECK(ReadError(empty) == empty + ": not a ROS bag (it does not start with \"#ROSBAG V2.0\")");
  CHECK(ReadError(cut).find(": cut short: the bag ends inside a record") != std::string::npos);
  CHECK(ReadError(TempPath("no_such.bag")).find(": cannot open: ") != std::string::npos);
  std::remove(garbage.c_str());
  std::remove(empty.c_str());
  std::remove(cut.c_str());
}

TEST_CASE("damaged bytes anywhere give an error or valid frames, never a crash", "[bag]") {
  // librosbag_storage dies of SIGSEGV on some of these (a damaged index offset): the reason
  // the reader parses bags itself (docs/import.md). Every 97th byte, flipped.
  const std::string bag_bytes = ReadFile(Fixture("intel-first60s.bag")).value();
  const std::string path = TempPath("damaged.bag");
  int errors = 0, imports = 0;
  for (std::size_t at = 0; at < bag_bytes.size(); at += 97) {
    std::string damaged = bag_bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0xA5);
    REQUIRE_FALSE(WriteFileAtomic(path, damaged).has_value());
    Outcome<ImportedLog> log = ReadRosBag(path, {});
    if (!log.ok()) {
      ++errors;
      CHECK(log.error().message.rfind(path + ": ", 0) == 0);
    } else {
      ++imports;
      CHECK(CountInvalidFrames(log.value()) == 0);
    }
  }
  std::remove(path.c_str());
  CHECK(errors > 0);   // the sweep did reach parts that matter
  CHECK(imports > 0);  // and parts that do not (padding, the index the reader does not use)
}

}  // namespace
}  // namespace adit
