#include "io/frame_log_format.h"

#include <variant>

#include "base/check.h"
#include "io/byte_io.h"
#include "io/crc32c.h"

namespace adit {
namespace {

void EncodeScan(const LaserScan& scan, ByteWriter& w) {
  w.U16(scan.sensor_id);
  w.F64(scan.angle_min_rad);
  w.F64(scan.angle_increment_rad);
  w.F32(scan.range_max_m);
  w.U32(static_cast<std::uint32_t>(scan.ranges_m.size()));
  for (float r : scan.ranges_m) w.F32(r);
}

struct PayloadEncoder {
  ByteWriter& w;
  void operator()(const Tick&) const {}
  void operator()(const LaserScan& scan) const { EncodeScan(scan, w); }
  void operator()(const TiltScan& tilt) const {
    w.F64(tilt.tilt_rad);
    EncodeScan(tilt.scan, w);
  }
  void operator()(const Odometry& odom) const {
    w.U16(odom.sensor_id);
    w.F64(odom.x_m);
    w.F64(odom.y_m);
    w.F64(odom.yaw_rad);
  }
  void operator()(const GasReading& gas) const {
    w.U16(gas.sensor_id);
    w.F64(gas.ch4_pct);
    w.F64(gas.o2_pct);
    w.F64(gas.co_ppm);
  }
  void operator()(const OperatorCommand& op) const { w.U8(static_cast<std::uint8_t>(op.action)); }
};

}  // namespace

std::string EncodeFrameLogHeader(const SensorTable& sensors) {
  ByteWriter w;
  w.Bytes(std::string_view(kFrameLogMagic, sizeof(kFrameLogMagic)));
  w.U16(kFrameLogVersion);
  w.U16(static_cast<std::uint16_t>(sensors.sensors.size()));
  for (const SensorInfo& s : sensors.sensors) {
    w.U16(s.id);
    w.U8(static_cast<std::uint8_t>(s.kind));
    w.U8(static_cast<std::uint8_t>(s.name.size()));
    w.Bytes(s.name);
    const MountPose& m = s.T_base_sensor;
    for (double v : {m.x_m, m.y_m, m.z_m, m.roll_rad, m.pitch_rad, m.yaw_rad}) w.F64(v);
  }
  const std::uint32_t crc = Crc32c(w.str());
  w.U32(crc);
  return std::move(w.str());
}

std::string EncodeFrameRecord(const Frame& frame) {
  ByteWriter payload;
  std::visit(PayloadEncoder{payload}, frame.data);
  ADIT_CHECK(payload.str().size() <= kMaxPayloadBytes);
  ByteWriter w;
  w.U32(static_cast<std::uint32_t>(payload.str().size()));
  w.U8(static_cast<std::uint8_t>(TypeOf(frame)));
  w.I64(frame.time_us);
  w.Bytes(payload.str());
  const std::uint32_t crc = Crc32c(w.str());
  w.U32(crc);
  return std::move(w.str());
}

}  // namespace adit
