// A frame is one timestamped sensor reading, the only input of Core::Step. Frames carry
// a sensor id that indexes the log's sensor table (which laser, where it is mounted).
// Every number is checked finite by the frame-log reader before the core sees it.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "base/time.h"

namespace adit {

enum class SensorKind : std::uint8_t {
  kLaserHorizontal = 1,  // forward 2-D laser, scan plane horizontal (2-D SLAM, reflex)
  kLaserVertical = 2,    // forward 2-D laser, scan plane turned 90 degrees (vertical SLAM)
  kLaserUpward = 3,      // laser sweeping walls and ceiling as the vehicle moves
  kLaserTilt = 4,        // the tilting 3-D laser, swept while the vehicle stands still
  kOdometry = 5,         // wheel odometry
  kGas = 6,              // methane / oxygen / carbon-monoxide sensor
};

const char* SensorKindName(SensorKind kind);

// Mount pose of a sensor on the vehicle: T_base_sensor as translation and roll-pitch-yaw.
struct MountPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};

struct SensorInfo {
  std::uint16_t id = 0;
  SensorKind kind = SensorKind::kLaserHorizontal;
  std::string name;  // e.g. "front_horizontal", "/scan"
  MountPose T_base_sensor;
};

struct SensorTable {
  std::vector<SensorInfo> sensors;  // ids unique; order is the order written

  const SensorInfo* Find(std::uint16_t id) const;
};

// One 2-D laser scan. Beam i points at angle_min_rad + i * angle_increment_rad in the
// sensor frame. A range of 0 means "no valid return"; a range >= range_max_m means
// "nothing within range". Ranges are float: the sensors give millimetres at best.
struct LaserScan {
  std::uint16_t sensor_id = 0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  float range_max_m = 0.0f;
  std::vector<float> ranges_m;
};

// A scan of the tilting laser: a 2-D scan whose plane is tilted by tilt_rad about the
// sensor's y axis.
struct TiltScan {
  LaserScan scan;
  double tilt_rad = 0.0;
};

// Wheel odometry: the integrated pose T_odom_base. Only differences between readings
// mean anything; the odometry origin is arbitrary.
struct Odometry {
  std::uint16_t sensor_id = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct GasReading {
  std::uint16_t sensor_id = 0;
  double ch4_pct = 0.0;  // methane, percent by volume
  double o2_pct = 20.9;  // oxygen, percent by volume
  double co_ppm = 0.0;   // carbon monoxide, parts per million
};

enum class OperatorAction : std::uint8_t {
  kStart = 1,   // begin exploring
  kAbort = 2,   // stop now, mission over
  kResume = 3,  // leave a hold whose cause has cleared
  kReturn = 4,  // stop exploring, drive back out
};

const char* OperatorActionName(OperatorAction action);

struct OperatorCommand {
  OperatorAction action = OperatorAction::kStart;
};

// A clock tick: no data, lets the core's watchdogs run when no sensor speaks.
struct Tick {};

// The frame kinds, in the order of FrameType below.
using FrameData = std::variant<Tick, LaserScan, TiltScan, Odometry, GasReading, OperatorCommand>;

// On-disk record types (docs/formats.md). Values are stable: never renumber.
enum class FrameType : std::uint8_t {
  kTick = 1,
  kLaserScan = 2,
  kTiltScan = 3,
  kOdometry = 4,
  kGasReading = 5,
  kOperatorCommand = 6,
};

struct Frame {
  TimeUs time_us = 0;
  FrameData data;
};

FrameType TypeOf(const Frame& frame);
const char* FrameTypeName(FrameType type);

// The sensor a frame came from, or -1 for ticks and operator commands (which have none).
int SensorIdOf(const Frame& frame);

}  // namespace adit
