// A closed-loop scenario: the world, the sensors, the vehicle, the faults, who drives (the
// core, or a scripted route as people pushed the CMU cart), the seed, the time limit, the
// core's parameters and the expected outcome. It is plain data: run/scenario_yaml.h reads
// it strictly from a file, run/runner.h runs it, run/expectations.h judges the run.
// docs/scenarios.md documents every key with its unit and default.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/frame.h"
#include "base/pose2.h"
#include "base/step_output.h"
#include "base/time.h"
#include "core/core_params.h"
#include "sim/fault_plan.h"
#include "sim/floor_plan.h"
#include "sim/sensors.h"
#include "sim/vehicle_model.h"
#include "sim/world.h"
#include "sim/world_builder.h"

namespace adit::run {

// Sensor ids of a scenario's frame log, fixed by role so fault plans can name them and a
// log's table reads the same in every scenario (only the enabled sensors are in it).
enum SensorRole : std::uint16_t {
  kHorizontalId = 0,
  kVerticalId = 1,
  kUpwardId = 2,
  kTiltId = 3,
  kOdometryId = 4,
  kGasId = 5,
  kRearHorizontalId = 6,
};

// The rear horizontal laser: at the rear bumper, facing backwards, scan plane level. The
// vehicle is symmetric and retracts without turning, so the reflex needs eyes at both ends
// (Groundhog carried its lasers at both ends for the same reason).
inline MountPose RearHorizontalMount() {
  MountPose m = sim::DefaultMount(SensorKind::kLaserHorizontal);
  m.x_m = -m.x_m;
  m.yaw_rad = 3.14159265358979323846;
  return m;
}

struct LaserSpec {
  bool enabled = false;
  sim::LaserParams laser;
  MountPose mount;  // T_base_sensor; the role's DefaultMount unless given
};

struct TiltSpec {
  bool enabled = true;
  sim::TiltParams tilt;
  MountPose mount;
};

struct GasSpec {
  bool enabled = true;
  sim::GasSensorParams sensor;
  sim::GasField field;
};

// The world comes from builder parts or from a floor-plan image (exactly one of them).
struct WorldSpec {
  std::vector<sim::DriftSpec> drifts;
  std::vector<sim::RoomAndPillarSpec> rooms;
  struct Stopping {
    Point2 point;
    double along_rad = 0.0;
  };
  std::vector<Stopping> stoppings;
  struct Patch {  // a step, a low ceiling or water over a convex polygon
    std::vector<Point2> polygon;
    double z_m = 0.0;
    sim::Material material = sim::Material::kNoReturn;  // water only
  };
  std::vector<Patch> steps;
  std::vector<Patch> low_ceilings;
  std::vector<Patch> water;
  struct Beam {
    Eigen::Vector3d a_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d b_m = Eigen::Vector3d::Zero();
    double radius_m = 0.1;
  };
  std::vector<Beam> beams;
  struct Rubble {
    Point2 center;
    double floor_z_m = 0.0, length_m = 4.0, width_m = 3.0, height_m = 1.5, yaw_rad = 0.0;
  };
  std::vector<Rubble> rubble;
  struct Rails {
    std::vector<Point2> polyline;
    double floor_z_m = 0.0, gauge_m = 0.9, height_m = 0.1, rail_width_m = 0.07;
  };
  std::vector<Rails> rails;
  Pose2 start;

  std::optional<std::string> floor_plan_path;  // resolved against the scenario's folder
  sim::FloorPlanParams floor_plan;
  sim::WorldParams grid;
};

enum class DriverKind : std::uint8_t {
  kCore = 0,    // the core's commands drive the vehicle
  kRoute = 1,   // a scripted driver follows `route`; the core only maps
};

struct DriverSpec {
  DriverKind kind = DriverKind::kCore;
  std::vector<Point2> route;       // waypoints, world frame (kRoute)
  double speed_mps = 0.3;          // scripted speed: a walking pace pushing a cart
  double lookahead_m = 2.0;        // pure pursuit of the route
  double goal_tolerance_m = 1.0;   // the route is done this close to its last waypoint
  TimeUs start_us = 0;             // operator start sent to the core at this time
};

enum class ExpectationKind : std::uint8_t {
  kStateReached = 0,     // `state` entered, optionally by `by_us`, within driven_m bounds
  kFinalState = 1,       // the run ends in `state`
  kNeverCollided = 2,
  kExitedNearStart = 3,  // ends exited, truth within value of the start
  kRailsPctMax = 4,      // distance with a wheel on a rail <= value % of distance driven
  kDrivenMin = 5,        // truth distance driven >= value
  kStateNever = 6,       // `state` never entered
};

const char* ExpectationKindName(ExpectationKind kind);

struct Expectation {
  std::string id;           // unique in the scenario: names the expectation in reports
  std::string requirement;  // "REQ-7": the requirement it shows (docs/requirements.md)
  ExpectationKind kind = ExpectationKind::kNeverCollided;
  MissionState state = MissionState::kIdle;
  std::optional<TimeUs> by_us;           // state_reached: no later than this mission time
  std::optional<double> driven_m_max;    // state_reached: having driven at most this
  std::optional<double> driven_m_min;    // state_reached: having driven at least this
  double value = 0.0;                    // radius_m, pct or distance_m by kind
};

struct Scenario {
  std::string name;         // file stem; the runner's outputs name it, never the path
  std::string source;       // the file, for messages
  std::string description;
  std::uint64_t seed = 1;
  TimeUs time_limit_us = 600 * kUsPerSecond;
  TimeUs tick_period_us = 100000;  // 10 Hz clock ticks keep the watchdogs running in silence
  TimeUs truth_period_us = 100000; // truth.tum rate

  WorldSpec world;
  LaserSpec horizontal{true, {}, sim::DefaultMount(SensorKind::kLaserHorizontal)};
  LaserSpec rear{true, {}, RearHorizontalMount()};
  LaserSpec vertical{false, {}, sim::DefaultMount(SensorKind::kLaserVertical)};
  LaserSpec upward{false, {}, sim::DefaultMount(SensorKind::kLaserUpward)};
  TiltSpec tilt{true, {}, sim::DefaultMount(SensorKind::kLaserTilt)};
  sim::OdometryParams odometry;
  GasSpec gas;
  sim::VehicleModelParams vehicle;
  sim::FaultPlan faults;
  DriverSpec driver;
  CoreParams core;
  std::string core_yaml;  // the `core:` block as given (empty: defaults), for the record
  std::vector<Expectation> expectations;
};

// The sensor table of the frame log: the enabled sensors, by role id.
SensorTable ScenarioSensors(const Scenario& scenario);

// Builds the world: the floor plan, or the builder parts. Errors name the scenario file.
Outcome<sim::World> BuildScenarioWorld(const Scenario& scenario);

}  // namespace adit::run
