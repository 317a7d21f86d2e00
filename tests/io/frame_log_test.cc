// The frame log: round trip of every frame type; cutting the file at every byte recovers
// exactly the complete records; flipping any byte is detected; invalid frames are refused
// by the writer and by the reader.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "io/file.h"
#include "io/frame_log_format.h"
#include "io/frame_log_reader.h"
#include "io/frame_log_writer.h"

namespace adit {
namespace {

SensorTable TestSensors() {
  SensorTable table;
  table.sensors.push_back({0, SensorKind::kLaserHorizontal, "front_horizontal", {0.5, 0, 0.3, 0, 0, 0}});
  table.sensors.push_back({1, SensorKind::kLaserTilt, "tilt", {0.4, 0, 0.6, 0, 0, 0}});
  table.sensors.push_back({2, SensorKind::kOdometry, "odom", {}});
  table.sensors.push_back({3, SensorKind::kGas, "gas", {}});
  return table;
}

std::vector<Frame> TestFrames() {
  std::vector<Frame> frames;
  frames.push_back({0, OperatorCommand{OperatorAction::kStart}});
  frames.push_back({10, Odometry{2, 1.5, -2.25, 0.125}});
  frames.push_back({20, LaserScan{0, -1.5707963267948966, 0.017453292519943295, 80.0f, {1.0f, 2.5f, 0.0f, 80.0f, 3.25f}}});
  frames.push_back({30, GasReading{3, 0.42, 20.8, 3.0}});
  frames.push_back({30, TiltScan{LaserScan{1, -1.0, 0.5, 30.0f, {4.0f, 5.0f, 6.0f}}, 0.3}});
  frames.push_back({40, Tick{}});
  frames.push_back({50, OperatorCommand{OperatorAction::kAbort}});
  return frames;
}

std::string EncodeLog(const SensorTable& sensors, const std::vector<Frame>& frames) {
  std::string bytes = EncodeFrameLogHeader(sensors);
  for (const Frame& f : frames) bytes += EncodeFrameRecord(f);
  return bytes;
}

// Frames compare equal when their encodings do: the encoding covers every field.
bool SameFrames(const std::vector<Frame>& a, const std::vector<Frame>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (EncodeFrameRecord(a[i]) != EncodeFrameRecord(b[i])) return false;
  }
  return true;
}

// A file name in the temp folder, unique to this process: several build trees may run
// their tests at the same time.
std::string TempPath(const std::string& name) {
  return "/tmp/adit_" + std::to_string(::getpid()) + "_" + name;
}

}  // namespace

TEST_CASE("frame log round-trips every frame type through a file") {
  const std::string path = TempPath("roundtrip.adit");
  {
    auto writer = FrameLogWriter::Create(path, TestSensors());
    REQUIRE(writer.ok());
    for (const Frame& f : TestFrames()) REQUIRE_FALSE(writer.value()->Append(f).has_value());
    REQUIRE_FALSE(writer.value()->Close().has_value());
  }
  auto contents = ReadFrameLogFile(path);
  REQUIRE(contents.ok());
  CHECK_FALSE(contents.value().error.has_value());
  CHECK(contents.value().sensors.sensors.size() == 4);
  CHECK(contents.value().sensors.sensors[1].name == "tilt");
  CHECK(contents.value().sensors.sensors[0].T_base_sensor.z_m == 0.3);
  CHECK(SameFrames(contents.value().frames, TestFrames()));
  std::remove(path.c_str());
}

TEST_CASE("cutting the log at any byte recovers every complete record") {
  const std::string header = EncodeFrameLogHeader(TestSensors());
  const std::vector<Frame> frames = TestFrames();
  std::vector<std::size_t> record_ends;
  std::size_t end = header.size();
  for (const Frame& f : frames) record_ends.push_back(end += EncodeFrameRecord(f).size());
  const std::string whole = EncodeLog(TestSensors(), frames);

  for (std::size_t cut = 0; cut <= whole.size(); ++cut) {
    auto contents = ReadFrameLog(whole.substr(0, cut), "cut.adit");
    if (cut < header.size()) {
      CHECK_FALSE(contents.ok());  // the header itself is incomplete
      continue;
    }
    REQUIRE(contents.ok());
    std::size_t complete = 0;
    while (complete < record_ends.size() && record_ends[complete] <= cut) ++complete;
    const std::vector<Frame> expected(frames.begin(), frames.begin() + complete);
    CHECK(SameFrames(contents.value().frames, expected));
    const std::size_t last_end = complete == 0 ? header.size() : record_ends[complete - 1];
    CHECK(contents.value().bytes_dropped == cut - last_end);
    CHECK(contents.value().error.has_value() == (cut != last_end));
    CHECK(contents.value().truncated == (cut != last_end));
  }
}

TEST_CASE("flipping any byte of the log is detected") {
  const std::string whole = EncodeLog(TestSensors(), TestFrames());
  for (std::size_t i = 0; i < whole.size(); ++i) {
    for (unsigned char mask : {0x01, 0x80, 0xFF}) {
      std::string damaged = whole;
      damaged[i] = static_cast<char>(damaged[i] ^ mask);
      auto contents = ReadFrameLog(damaged, "flip.adit");
      const bool detected = !contents.ok() || contents.value().error.has_value();
      INFO("byte " << i << " mask " << int(mask));
      CHECK(detected);
    }
  }
}

TEST_CASE("a damaged record is reported with its record number and byte offset") {
  const std::string header = EncodeFrameLogHeader(TestSensors());
  std::string bytes = EncodeLog(TestSensors(), TestFrames());
  const std::size_t second = header.size() + EncodeFrameRecord(TestFrames()[0]).size();
  bytes[second + 20] = static_cast<char>(bytes[second + 20] ^ 0x10);
  auto contents = ReadFrameLog(bytes, "bad.adit");
  REQUIRE(contents.ok());
  REQUIRE(contents.value().error.has_value());
  CHECK(contents.value().frames.size() == 1);
  CHECK_FALSE(contents.value().truncated);
  CHECK(contents.value().error->message ==
        "bad.adit: record 1 at byte " + std::to_string(second) + ": CRC mismatch");
}

TEST_CASE("the writer refuses frames the reader would reject, and writes nothing for them") {
  const std::string path = TempPath("refuse.adit");
  auto created = FrameLogWriter::Create(path, TestSensors());
  REQUIRE(created.ok());
  FrameLogWriter& writer = *created.value();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  CHECK(writer.Append({5, LaserScan{0, 0.0, 0.01, 80.0f, {1.0f, nan}}}).has_value());
  CHECK(writer.Append({5, LaserScan{9, 0.0, 0.01, 80.0f, {1.0f}}}).has_value());     // unknown sensor
  CHECK(writer.Append({5, LaserScan{2, 0.0, 0.01, 80.0f, {1.0f}}}).has_value());     // odometry sensor
  CHECK(writer.Append({5, LaserScan{0, 0.0, 0.01, 80.0f, {}}}).has_value());         // no beams
  CHECK(writer.Append({5, GasReading{3, 120.0, 20.0, 0.0}}).has_value());            // 120 % methane
  CHECK(writer.Append({5, OperatorCommand{static_cast<OperatorAction>(9)}}).has_value());
  REQUIRE_FALSE(writer.Append({100, Odometry{2, 0, 0, 0}}).has_value());
  const Status backwards = writer.Append({99, Odometry{2, 0, 0, 0}});
  REQUIRE(backwards.has_value());
  CHECK(backwards->message.find("frame 1: time goes backwards") != std::string::npos);
  REQUIRE_FALSE(writer.Append({99, Tick{}}).has_value());  // another stream: fine
  REQUIRE_FALSE(writer.Close().has_value());
  auto contents = ReadFrameLogFile(path);
  REQUIRE(contents.ok());
  CHECK_FALSE(contents.value().error.has_value());
  CHECK(contents.value().frames.size() == 2);
  std::remove(path.c_str());
}

TEST_CASE("the reader rejects a wrong magic, version or header") {
  std::string bytes = EncodeLog(TestSensors(), TestFrames());
  std::string bad_magic = bytes;
  bad_magic[0] = 'X';
  auto magic = ReadFrameLog(bad_magic, "m.adit");
  REQUIRE_FALSE(magic.ok());
  CHECK(magic.error().message == "m.adit: byte 8: not a frame log (bad magic)");
  std::string bad_version = bytes;
  bad_version[8] = 2;
  REQUIRE_FALSE(ReadFrameLog(bad_version, "v.adit").ok());
  CHECK_FALSE(ReadFrameLog("", "empty.adit").ok());
}

}  // namespace adit
