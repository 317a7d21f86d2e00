// The CARMEN importer (import/carmen_reader.h) on small inline logs: each message type
// gives exactly the numbers written; malformed lines give the exact "NAME:LINE: ..." error;
// skipped lines are counted by word; the time policy shows through; plain and gzip files
// read alike. Real logs: carmen_fixture_test.cc.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "import/carmen_reader.h"
#include "io/file.h"
#include "io/frame_validate.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Every frame passes the checks the frame-log writer makes; returns how many did not.
int CountInvalidFrames(const ImportedLog& log) {
  TimeOrderCheck order;
  int invalid = 0;
  for (const Frame& frame : log.frames) {
    if (CheckFrame(frame, log.sensors) || order.Accept(frame)) ++invalid;
  }
  if (CheckSensorTable(log.sensors)) ++invalid;
  return invalid;
}

ImportedLog Parse(const std::string& text) {
  Outcome<ImportedLog> log = ParseCarmen(text, "t.clf");
  INFO((log.ok() ? std::string() : log.error().message));
  REQUIRE(log.ok());
  CHECK(CountInvalidFrames(log.value()) == 0);
  return std::move(log).value();
}

std::string ParseError(const std::string& text) {
  Outcome<ImportedLog> log = ParseCarmen(text, "t.clf");
  REQUIRE_FALSE(log.ok());
  return log.error().message;
}

const std::string kOdom = "ODOM 1.5 -2.25 0.125 0.3 0.1 0 100.5 host 0.5\n";

TEST_CASE("ODOM gives an odometry frame with its pose and ipc time", "[carmen]") {
  const ImportedLog log = Parse(kOdom);
  REQUIRE(log.frames.size() == 1);
  CHECK(log.frames[0].time_us == 100500000);
  const auto& odom = std::get<Odometry>(log.frames[0].data);
  CHECK(odom.sensor_id == kCarmenOdometryId);
  CHECK(odom.x_m == 1.5);
  CHECK(odom.y_m == -2.25);
  CHECK(odom.yaw_rad == 0.125);
  CHECK(log.stats.lines == 1);
  CHECK(log.stats.odometry == 1);
  CHECK(log.stats.scans == 0);
}

TEST_CASE("FLASER spans 180 degrees; its odometry pose is used when there is no ODOM", "[carmen]") {
  const ImportedLog log = Parse("FLASER 5 1.0 2.5 -1 81.91 0.02 9.0 9.0 9.0 4.0 5.0 0.5 7.25 b21 0.086295\n");
  REQUIRE(log.frames.size() == 2);
  const auto& scan = std::get<LaserScan>(log.frames[0].data);
  CHECK(scan.sensor_id == kCarmenFrontLaserId);
  CHECK(scan.angle_min_rad == -kPi / 2);
  CHECK(scan.angle_increment_rad == kPi / 4);
  CHECK(scan.range_max_m == 80.0f);
  CHECK(scan.ranges_m == std::vector<float>{1.0f, 2.5f, 0.0f, 81.91f, 0.02f});  // negative: no valid return
  CHECK(log.frames[0].time_us == 7250000);
  const auto& odom = std::get<Odometry>(log.frames[1].data);
  CHECK(odom.x_m == 4.0);  // odom_x, not the laser pose x
  CHECK(odom.y_m == 5.0);
  CHECK(odom.yaw_rad == 0.5);
  CHECK(log.frames[1].time_us == 7250000);
  CHECK(log.stats.scans == 1);
  CHECK(log.stats.odometry == 1);
}

TEST_CASE("FLASER beside ODOM lines gives no second odometry", "[carmen]") {
  const ImportedLog log = Parse(kOdom + "FLASER 5 1 2 3 4 5 0 0 0 7 7 7 101 h 1\n");
  CHECK(log.stats.odometry == 1);
  CHECK(std::get<Odometry>(log.frames[0].data).x_m == 1.5);
}

TEST_CASE("FLASER with 180 beams has the Intel bag's increment pi/179", "[carmen]") {
  std::string line = "FLASER 180";
  for (int i = 0; i < 180; ++i) line += " 1.5";
  const ImportedLog log = Parse(line + " 0 0 0 0 0 0 1 h 1\n");
  CHECK(std::get<LaserScan>(log.frames[0].data).angle_increment_rad == kPi / 179);
}

TEST_CASE("non-finite ranges become 0; three-digit exponents parse", "[carmen]") {
  const ImportedLog log = Parse("FLASER 5 inf nan -inf -0 1.071885e+001 0 0 0 0 0 0 1.13486e+09 h 1\n");
  const auto& scan = std::get<LaserScan>(log.frames[0].data);
  CHECK(scan.ranges_m == std::vector<float>{0.0f, 0.0f, 0.0f, 0.0f, 10.71885f});
  CHECK(log.frames[0].time_us == 1134860000000000);
}

TEST_CASE("ROBOTLASER1 uses its own angles and range and gives the mount pose", "[carmen]") {
  // Robot at (1, 2) facing +y; the laser 0.22 m ahead of it, i.e. at (1, 2.22).
  const std::string line =
      "ROBOTLASER1 0 -0.5 1.0 0.5 81.9 0.01 0 3 1.0 inf 2.0 2 0.5 0.5 "
      "1 2.22 1.5707963267948966 1 2 1.5707963267948966 0.1 0.2 0.3 0.4 0.5 1232658478.161285 h 0.1\n";
  const ImportedLog log = Parse(line);
  REQUIRE(log.frames.size() == 2);  // no ODOM: the robot pose is the odometry
  const auto& scan = std::get<LaserScan>(log.frames[0].data);
  CHECK(scan.angle_min_rad == -0.5);
  CHECK(scan.angle_increment_rad == 0.5);
  CHECK(scan.range_max_m == 81.9f);
  CHECK(scan.ranges_m == std::vector<float>{1.0f, 0.0f, 2.0f});
  CHECK(log.frames[0].time_us == 1232658478161285);
  const auto& odom = std::get<Odometry>(log.frames[1].data);
  CHECK(odom.x_m == 1.0);
  CHECK(odom.y_m == 2.0);
  const MountPose& mount = log.sensors.sensors[0].T_base_sensor;
  CHECK(mount.x_m == Approx(0.22));
  CHECK(std::fabs(mount.y_m) < 1e-12);
  CHECK(std::fabs(mount.yaw_rad) < 1e-12);
}

TEST_CASE("RAWLASER2..4 are sensors 2..4; RAWLASER1 repeating FLASER is skipped", "[carmen]") {
  const std::string raw_tail = " 0 -1.0 2.0 1.0 30 0.01 0 3 1 2 3 0 ";
  const ImportedLog log = Parse("FLASER 5 1 2 3 4 5 0 0 0 0 0 0 1 h 1\n"
                                "RAWLASER1" + raw_tail + "1 h 1\n"
                                "RAWLASER3" + raw_tail + "2 h 2\n");
  REQUIRE(log.sensors.sensors.size() == 3);
  CHECK(log.sensors.sensors[2].id == 3);
  CHECK(log.sensors.sensors[2].name == "laser3");
  CHECK(log.stats.skipped.at("RAWLASER1") == 1);
  CHECK(log.stats.scans == 2);
  const auto& raw = std::get<LaserScan>(log.frames.back().data);
  CHECK(raw.sensor_id == 3);
  CHECK(raw.angle_min_rad == -1.0);
  CHECK(raw.range_max_m == 30.0f);
  CHECK(raw.ranges_m == std::vector<float>{1, 2, 3});
}

TEST_CASE("FLASER with one beam points ahead; with 3 beams it is refused", "[carmen]") {
  const ImportedLog log = Parse("FLASER 1 4.5 0 0 0 0 0 0 1 h 1\n");
  CHECK(std::get<LaserScan>(log.frames[0].data).angle_min_rad == 0.0);
  CHECK(std::get<LaserScan>(log.frames[0].data).angle_increment_rad == 0.0);
  // 180 degrees over 3 beams is 1.57 rad per beam: more than a laser's 1 rad (frame_validate.h).
  CHECK(ParseError("FLASER 3 1 2 3 0 0 0 0 0 0 1 h 1\n") ==
        "t.clf:1: FLASER: scan angles out of range (|angle_min| <= 8 rad, |increment| <= 1 rad)");
}

TEST_CASE("RAWLASER1 alone is the front laser", "[carmen]") {
  const ImportedLog log = Parse("RAWLASER1 0 -1.0 2.0 1.0 30 0.01 0 3 1 2 3 1 77 5 h 1\n");
  REQUIRE(log.frames.size() == 1);  // no pose: no odometry
  CHECK(std::get<LaserScan>(log.frames[0].data).sensor_id == kCarmenFrontLaserId);
  CHECK(log.frames[0].time_us == 5000000);
}

TEST_CASE("other lines are skipped and counted by their first word", "[carmen]") {
  const ImportedLog log = Parse("# message formats defined: PARAM SYNC ODOM\n"
                                "#PARAM simulator_num_readings 181 nohost 0\n"
                                "\n"
                                "   \t\r\n"
                                "PARAM robot_front_laser_max 80.99 nohost 0\n"
                                "PARAM robot_use_laser on nohost 0\n"
                                "NEFF 29.8952\n"
                                "SYNC x\n"
                                "RLASER 1 2\n" +
                                kOdom);
  CHECK(log.stats.lines == 10);
  CHECK(log.stats.skipped == std::map<std::string, std::int64_t>{
                                 {"#", 2}, {"(blank)", 2}, {"NEFF", 1}, {"PARAM", 2}, {"RLASER", 1}, {"SYNC", 1}});
  CHECK(log.frames.size() == 1);
}

TEST_CASE("CRLF line ends and a last line without newline are read", "[carmen]") {
  const ImportedLog log = Parse("ODOM 1 2 3 0 0 0 1 h 1\r\nODOM 4 5 6 0 0 0 2 h 2");
  REQUIRE(log.frames.size() == 2);
  CHECK(std::get<Odometry>(log.frames[1].data).yaw_rad == 6.0);
  CHECK(log.stats.lines == 2);
}

TEST_CASE("malformed lines give FILE:LINE: MESSAGE: what is wrong", "[carmen]") {
  CHECK(ParseError("# c\nODOM 1 abc 3 0 0 0 1 h 1\n") == "t.clf:2: ODOM: y 'abc' is not a number (field 3)");
  CHECK(ParseError("ODOM nan 2 3 0 0 0 1 h 1\n") == "t.clf:1: ODOM: x 'nan' is not finite (field 2)");
  CHECK(ParseError("ODOM 1 2 3 0 0 0 1e400 h 1\n") ==
        "t.clf:1: ODOM: ipc_timestamp '1e400' is out of the range of a double (field 8)");
  CHECK(ParseError("ODOM 1 2 3 0 0 0 1 h\n") ==
        "t.clf:1: ODOM: expected 9 values (x y theta tv rv accel ipc_timestamp hostname logger_timestamp), found 8");
  CHECK(ParseError("ODOM 1 2 3 0 0 0 1 h x\n") == "t.clf:1: ODOM: logger_timestamp 'x' is not a number (field 10)");
  CHECK(ParseError("\n\nFLASER\n") == "t.clf:3: FLASER: too few fields (no beam count)");
  CHECK(ParseError("FLASER 3 1 2 0 0 0 0 0 0 1 h 1\n") ==
        "t.clf:1: FLASER: beam count 3 does not match the line (expected 12 fields after it, found 11)");
  CHECK(ParseError("FLASER 1 1 2 0 0 0 0 0 0 1 h 1\n") ==
        "t.clf:1: FLASER: beam count 1 does not match the line (expected 10 fields after it, found 11)");
  CHECK(ParseError("FLASER 2 1 2 0 0 0 0 0 0 1 h 1 extra\n") ==
        "t.clf:1: FLASER: beam count 2 does not match the line (expected 11 fields after it, found 12)");
  CHECK(ParseError("FLASER 9000 1\n") == "t.clf:1: FLASER: beam count '9000' is more than 8192 (field 2)");
  CHECK(ParseError("FLASER 9999999999999999999999999999999999999999 1\n") ==
        "t.clf:1: FLASER: beam count '99999999999999999999999999999999...' is more than 8192 (field 2)");
  CHECK(ParseError("FLASER -3 1\n") == "t.clf:1: FLASER: beam count '-3' is not a whole number (field 2)");
  CHECK(ParseError("FLASER 0 0 0 0 0 0 0 1 h 1\n") == "t.clf:1: FLASER: beam count 0 (a scan needs at least one beam)");
  CHECK(ParseError("FLASER 5 1 1..5 3 4 5 0 0 0 0 0 0 1 h 1\n") ==
        "t.clf:1: FLASER: range '1..5' is not a number (field 4)");
  CHECK(ParseError("FLASER 5 1 2 3 4 5 0 inf 0 0 0 0 1 h 1\n") == "t.clf:1: FLASER: y 'inf' is not finite (field 9)");
}

TEST_CASE("malformed ROBOTLASER1 and RAWLASER lines", "[carmen]") {
  CHECK(ParseError("ROBOTLASER1 0 -1.5 3.0\n") ==
        "t.clf:1: ROBOTLASER1: too few fields (the laser header needs 8 values)");
  CHECK(ParseError("RAWLASER1 0 -1.0 2.0 1.0 0 0.01 0 3 1 2 3 0 5 h 1\n") ==
        "t.clf:1: RAWLASER1: maximum_range '0' must be above 0 and fit a float (field 6)");
  CHECK(ParseError("RAWLASER1 0 -1.0 2.0 1.0 30 0.01 0 3 1 2 3 2 7 5 h 1\n") ==
        "t.clf:1: RAWLASER1: remission count 2 does not match the line (expected 5 fields after it, found 4)");
  CHECK(ParseError("RAWLASER2 0 -1.0 2.0 1.0 30 0.01 0 3 1 2\n") ==
        "t.clf:1: RAWLASER2: beam count 3 does not match the line (expected at least 7 fields after it, found 2)");
  // Parses, but the frame check refuses it: an increment above 1 rad is not a laser.
  CHECK(ParseError("RAWLASER1 0 -1.0 4.0 2.0 30 0.01 0 3 1 2 3 0 5 h 1\n") ==
        "t.clf:1: RAWLASER1: scan angles out of range (|angle_min| <= 8 rad, |increment| <= 1 rad)");
}

TEST_CASE("binary junk is skipped or refused, never a crash", "[carmen]") {
  const std::string junk("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\nFLASER \xff\n", 27);
  const std::string message = ParseError(junk);
  CHECK(message == "t.clf:4: FLASER: beam count '?' is not a whole number (field 2)");
  const ImportedLog log = Parse(std::string("\x89PNG\r\n\0\0\0\rIHDR\n", 14));
  CHECK(log.frames.empty());
  CHECK(log.stats.skipped.at("?PNG") == 1);
  CHECK(log.stats.skipped.at("???") == 1);  // NUL bytes are not whitespace: a word
}

TEST_CASE("time policy: echo lines at time 0 take the time of the line before", "[carmen]") {
  const ImportedLog log = Parse("ODOM 0 0 0 0 0 0 10.0 pippo 10.0\n"
                                "FLASER 5 1 2 3 4 5 0 0 0 0 0 0 10.2 pippo 10.2\n"
                                "ODOM 1 1 1 0 0 0 0 pippo 0\n"
                                "NEFF 30\n"
                                "ODOM 2 2 2 0 0 0 10.4 pippo 10.4\n");
  CHECK(log.stats.time_source == TimeSource::kRecorded);
  CHECK(log.stats.time_repairs == 1);
  REQUIRE(log.frames.size() == 4);
  CHECK(log.frames[2].time_us == 10200000);
  CHECK(std::get<Odometry>(log.frames[2].data).x_m == 1.0);  // kept in line order, not moved to the front
}

TEST_CASE("time policy: an all-zero clock gives line order", "[carmen]") {
  const ImportedLog log = Parse("ODOM 0 0 0 0 0 0 0 pippo 0\n"
                                "FLASER 5 1 2 3 4 5 0 0 0 0 0 0 0 pippo 0\n"
                                "NEFF 30\n"
                                "ODOM 1 1 1 0 0 0 0 pippo 0\n");
  CHECK(log.stats.time_source == TimeSource::kLineOrder);
  CHECK(log.stats.time_repairs == 3);
  REQUIRE(log.frames.size() == 3);
  CHECK(log.frames[0].time_us == 1000);
  CHECK(log.frames[1].time_us == 2000);
  CHECK(log.frames[2].time_us == 4000);  // line 4: time_us / 1000 is the line number
}

TEST_CASE("ReadCarmenFile reads plain and gzip files alike", "[carmen]") {
  const std::string text = kOdom + "FLASER 5 1 2 3 4 5 0 0 0 0 0 0 101 h 1\n";
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string id = std::to_string(::getpid());  // several builds may run tests at once
  const std::string plain = (dir / ("adit_carmen_test_" + id + ".log")).string();
  const std::string gz = (dir / ("adit_carmen_test_" + id + ".log.gz")).string();
  REQUIRE_FALSE(WriteFileAtomic(plain, text).has_value());
  gzFile out = gzopen(gz.c_str(), "wb");
  REQUIRE(out != nullptr);
  REQUIRE(gzwrite(out, text.data(), static_cast<unsigned>(text.size())) == static_cast<int>(text.size()));
  REQUIRE(gzclose(out) == Z_OK);
  Outcome<ImportedLog> from_plain = ReadCarmenFile(plain);
  Outcome<ImportedLog> from_gz = ReadCarmenFile(gz);
  std::remove(plain.c_str());
  std::remove(gz.c_str());
  REQUIRE(from_plain.ok());
  REQUIRE(from_gz.ok());
  CHECK(from_gz.value().frames.size() == 2);
  CHECK(from_gz.value().stats.lines == from_plain.value().stats.lines);
  CHECK(std::get<LaserScan>(from_gz.value().frames[1].data).ranges_m == std::vector<float>{1, 2, 3, 4, 5});
}

TEST_CASE("ReadCarmenFile errors name the file", "[carmen]") {
  Outcome<ImportedLog> missing = ReadCarmenFile("no/such/file.clf");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.rfind("no/such/file.clf: cannot open", 0) == 0);
}

}  // namespace
}  // namespace adit
