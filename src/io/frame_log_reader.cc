#include "io/frame_log_reader.h"

#include <cstring>

#include "io/byte_io.h"
#include "io/crc32c.h"
#include "io/file.h"
#include "io/frame_log_format.h"

namespace adit {
namespace {

bool DecodeScan(ByteReader& r, LaserScan* scan) {
  std::uint32_t beams = 0;
  if (!r.U16(&scan->sensor_id) || !r.F64(&scan->angle_min_rad) || !r.F64(&scan->angle_increment_rad) ||
      !r.F32(&scan->range_max_m) || !r.U32(&beams)) {
    return false;
  }
  if (beams > kMaxBeamsPerScan || r.remaining() != 4u * beams) return false;
  scan->ranges_m.resize(beams);
  for (std::uint32_t i = 0; i < beams; ++i) r.F32(&scan->ranges_m[i]);
  return true;
}

// Decodes a payload whose layout must fill it exactly; returns false if it does not.
bool DecodePayload(std::uint8_t type, std::string_view payload, FrameData* data) {
  ByteReader r(payload);
  switch (static_cast<FrameType>(type)) {
    case FrameType::kTick:
      *data = Tick{};
      return payload.empty();
    case FrameType::kLaserScan: {
      LaserScan scan;
      if (!DecodeScan(r, &scan)) return false;
      *data = std::move(scan);
      return true;
    }
    case FrameType::kTiltScan: {
      TiltScan tilt;
      if (!r.F64(&tilt.tilt_rad) || !DecodeScan(r, &tilt.scan)) return false;
      *data = std::move(tilt);
      return true;
    }
    case FrameType::kOdometry: {
      Odometry odom;
      if (!r.U16(&odom.sensor_id) || !r.F64(&odom.x_m) || !r.F64(&odom.y_m) || !r.F64(&odom.yaw_rad)) return false;
      *data = odom;
      return r.remaining() == 0;
    }
    case FrameType::kGasReading: {
      GasReading gas;
      if (!r.U16(&gas.sensor_id) || !r.F64(&gas.ch4_pct) || !r.F64(&gas.o2_pct) || !r.F64(&gas.co_ppm)) return false;
      *data = gas;
      return r.remaining() == 0;
    }
    case FrameType::kOperatorCommand: {
      std::uint8_t action = 0;
      if (!r.U8(&action)) return false;
      *data = OperatorCommand{static_cast<OperatorAction>(action)};
      return r.remaining() == 0;
    }
  }
  return false;
}

bool ReadHeader(ByteReader& r, SensorTable* sensors, std::string* why) {
  std::string_view magic;
  if (!r.Bytes(sizeof(kFrameLogMagic), &magic) || std::memcmp(magic.data(), kFrameLogMagic, sizeof(kFrameLogMagic)) != 0) {
    *why = "not a frame log (bad magic)";
    return false;
  }
  std::uint16_t version = 0, count = 0;
  if (!r.U16(&version) || !r.U16(&count)) {
    *why = "header cut short";
    return false;
  }
  if (version != kFrameLogVersion) {
    *why = "unsupported version " + std::to_string(version) + " (this build reads " +
           std::to_string(kFrameLogVersion) + ")";
    return false;
  }
  if (count > kMaxSensors) {
    *why = "sensor count " + std::to_string(count) + " above 256";
    return false;
  }
  for (std::uint16_t i = 0; i < count; ++i) {
    SensorInfo s;
    std::uint8_t kind = 0, name_len = 0;
    std::string_view name;
    MountPose& m = s.T_base_sensor;
    if (!r.U16(&s.id) || !r.U8(&kind) || !r.U8(&name_len) || !r.Bytes(name_len, &name) || !r.F64(&m.x_m) ||
        !r.F64(&m.y_m) || !r.F64(&m.z_m) || !r.F64(&m.roll_rad) || !r.F64(&m.pitch_rad) || !r.F64(&m.yaw_rad)) {
      *why = "header cut short in sensor " + std::to_string(i);
      return false;
    }
    s.kind = static_cast<SensorKind>(kind);
    s.name = std::string(name);
    sensors->sensors.push_back(std::move(s));
  }
  return true;
}

}  // namespace

Outcome<FrameLogReader> FrameLogReader::Open(std::string bytes, std::string name) {
  FrameLogReader reader(std::move(bytes), std::move(name));
  ByteReader r(reader.bytes_);
  std::string why;
  if (!ReadHeader(r, &reader.sensors_, &why)) return Error{reader.name_ + ": byte " + std::to_string(r.pos()) + ": " + why};
  const std::size_t header_end = r.pos();
  std::uint32_t crc = 0;
  if (!r.U32(&crc)) return Error{reader.name_ + ": header cut short before its CRC"};
  if (crc != Crc32cExtend(0, reader.bytes_.data(), header_end)) {
    return Error{reader.name_ + ": header CRC mismatch (the header is damaged)"};
  }
  if (auto bad = CheckSensorTable(reader.sensors_)) return Error{reader.name_ + ": bad sensor table: " + *bad};
  reader.pos_ = r.pos();
  return reader;
}

bool FrameLogReader::Fail(std::size_t offset, const std::string& why, bool truncated) {
  error_ = Error{name_ + ": record " + std::to_string(records_read_) + " at byte " + std::to_string(offset) + ": " + why};
  truncated_ = truncated;
  bytes_dropped_ = bytes_.size() - offset;
  pos_ = bytes_.size();
  return false;
}

bool FrameLogReader::Next(Frame* frame) {
  if (error_ || pos_ >= bytes_.size()) return false;
  const std::size_t start = pos_;
  ByteReader r(std::string_view(bytes_).substr(start));
  std::uint32_t length = 0;
  std::uint8_t type = 0;
  std::int64_t time_us = 0;
  if (!r.U32(&length) || !r.U8(&type) || !r.I64(&time_us)) {
    return Fail(start, "truncated tail: incomplete record prefix, " + std::to_string(bytes_.size() - start) + " bytes dropped", true);
  }
  if (length > kMaxPayloadBytes) {
    return Fail(start, "payload length " + std::to_string(length) + " above the limit " + std::to_string(kMaxPayloadBytes), false);
  }
  std::string_view payload;
  std::uint32_t crc = 0;
  if (!r.Bytes(length, &payload) || !r.U32(&crc)) {
    return Fail(start, "truncated tail: incomplete record, " + std::to_string(bytes_.size() - start) + " bytes dropped", true);
  }
  if (crc != Crc32cExtend(0, bytes_.data() + start, kRecordPrefixBytes + length)) return Fail(start, "CRC mismatch", false);
  frame->time_us = time_us;
  if (!DecodePayload(type, payload, &frame->data)) {
    return Fail(start, "type " + std::to_string(type) + " with a payload of " + std::to_string(length) + " bytes that does not match its layout", false);
  }
  if (auto why = CheckFrame(*frame, sensors_)) return Fail(start, *why, false);
  if (auto why = time_order_.Accept(*frame)) return Fail(start, *why, false);
  pos_ = start + r.pos();
  ++records_read_;
  return true;
}

Outcome<FrameLogContents> ReadFrameLog(std::string bytes, const std::string& name) {
  Outcome<FrameLogReader> opened = FrameLogReader::Open(std::move(bytes), name);
  if (!opened.ok()) return opened.error();
  FrameLogReader& reader = opened.value();
  FrameLogContents contents;
  contents.sensors = reader.sensors();
  Frame frame;
  while (reader.Next(&frame)) contents.frames.push_back(std::move(frame));
  contents.error = reader.error();
  contents.truncated = reader.truncated();
  contents.bytes_dropped = reader.bytes_dropped();
  return contents;
}

Outcome<FrameLogContents> ReadFrameLogFile(const std::string& path) {
  Outcome<std::string> bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.error();
  return ReadFrameLog(std::move(bytes).value(), path);
}

}  // namespace adit
