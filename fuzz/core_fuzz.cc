// Fuzz target: bytes -> a bounded sequence of frames (at most 4096) through Core::Step.
// After every step it checks the invariants that certification relies on:
//  - no NaN or infinity in the command; |speed| and |curvature| within the vehicle limits;
//  - speed 0 with the brakes on in idle, scan, blocked, exited and aborted;
//  - every state change is one the chart allows (mission/state_chart.h), and the changes
//    of a step chain from the previous state to the state reported;
//  - output time never decreases.
// Frames are built from the bytes without validation, so invalid ones (NaN ranges, unknown
// sensors, time going back) reach the core as they might from a buggy caller.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "core/core.h"
#include "mission/state_chart.h"

namespace {

void Require(bool condition) {
  if (!condition) std::abort();
}

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::uint8_t U8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint16_t U16() { return static_cast<std::uint16_t>(U8() | (U8() << 8)); }
  // A float: mostly a small range from one byte, sometimes raw bits (NaN, infinities).
  float F32() {
    const std::uint8_t mode = U8();
    if (mode < 240) return static_cast<float>(mode) * 0.1f;
    std::uint32_t bits = static_cast<std::uint32_t>(U16()) | (static_cast<std::uint32_t>(U16()) << 16);
    float value;
    std::memcpy(&value, &bits, 4);
    return value;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

adit::SensorTable Sensors() {
  using namespace adit;
  SensorTable table;
  table.sensors.push_back({0, SensorKind::kLaserHorizontal, "front_horizontal", {1.0, 0, 0.3, 0, 0, 0}});
  table.sensors.push_back({1, SensorKind::kOdometry, "odometry", {}});
  table.sensors.push_back({2, SensorKind::kGas, "gas", {}});
  table.sensors.push_back({3, SensorKind::kLaserTilt, "tilt", {}});
  return table;
}

adit::FrameData NextData(Bytes& in) {
  using namespace adit;
  const std::uint8_t kind = in.U8() % 7;
  const std::uint16_t sensor = in.U8() % 5;  // 4 is unknown
  switch (kind) {
    case 0: return Tick{};
    case 1:
    case 2: {
      LaserScan scan{sensor, -1.5707963, 0.0174533 * (1 + in.U8() % 4), 80.0f, {}};
      const int beams = 1 + in.U8() % 181;
      const float base = in.F32();
      for (int i = 0; i < beams; ++i) scan.ranges_m.push_back(i % 16 == 0 ? in.F32() : base);
      if (kind == 2) return TiltScan{scan, static_cast<double>(in.F32()) - 1.0};
      return scan;
    }
    case 3: return Odometry{sensor, static_cast<double>(in.F32()), static_cast<double>(in.F32()), static_cast<double>(in.F32())};
    case 4: return GasReading{sensor, static_cast<double>(in.F32()) * 0.1, 20.9, static_cast<double>(in.F32())};
    case 5: return OperatorCommand{static_cast<OperatorAction>(in.U8() % 6)};
    default: return Tick{};
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace adit;
  Bytes in(data, size);
  const CoreParams params;
  Core core(params, Sensors());
  MissionState state = MissionState::kIdle;
  TimeUs time_us = 0, last_out_us = 0;
  for (int step = 0; step < 4096 && !in.empty(); ++step) {
    const std::uint8_t dt = in.U8();
    time_us += dt < 250 ? dt * 4000 : -static_cast<TimeUs>(in.U16());  // sometimes back in time
    const StepOutput out = core.Step(Frame{time_us, NextData(in)});
    const Command& c = out.command;
    Require(std::isfinite(c.speed_mps) && std::isfinite(c.curvature_inv_m));
    Require(std::fabs(c.speed_mps) <= params.vehicle.speed_mps_max);
    Require(std::fabs(c.curvature_inv_m) <= params.vehicle.curvature_inv_m_max);
    if (!StateAllowsMotion(out.state)) Require(c.speed_mps == 0.0 && c.stop);
    for (const StateChange& change : out.changes) {
      Require(change.from == state);
      Require(IsAllowedTransition(change.from, change.to));
      state = change.to;
    }
    Require(state == out.state);
    Require(out.time_us >= last_out_us);
    last_out_us = out.time_us;
  }
  return 0;
}
