// Sensor models of the simulator: 2-D lasers (horizontal, vertical, upward, the tilting
// sweep), wheel odometry and the gas sensor. Each produces the frames of base/frame.h;
// every random draw comes from the Rng passed in.
//
// Laser beam i of a scan points along R_y(tilt) * (cos a_i, sin a_i, 0) in the sensor
// frame, a_i = -fov/2 + i * fov/(beams-1), and the sensor frame is T_world_base *
// T_base_sensor (the mount pose, roll-pitch-yaw as R = Rz(yaw) Ry(pitch) Rx(roll)). The
// range is the exact CastRay3 distance (sim/ray_cast.h) plus Gaussian noise, and then:
//   nothing within range_max_m  -> range_max_m ("nothing within range", frame.h);
//   a "no return" surface        -> 0 ("no valid return": mud and dark water absorb);
//   a "specular" surface         -> the beam is mirrored once about the surface normal and
//                                   the range is the whole folded path (the laser reports
//                                   a phantom point below the water, as real lasers do
//                                   over still water); a second specular bounce or an
//                                   escape after the mirror gives range_max_m.
// Default mount poses (DefaultMount) put the lasers where Groundhog carried them: at the
// front bumper for the horizontal and vertical lasers, the upward laser on the deck.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "base/frame.h"
#include "base/pose2.h"
#include "base/time.h"
#include "sim/random.h"
#include "sim/world.h"

namespace adit::sim {

// SICK LMS-200/291-like defaults: 181 beams over 180 degrees at 75 Hz, sigma ~1 cm, 80 m.
struct LaserParams {
  std::int64_t beams = 181;          // 1 degree spacing over the field of view
  double fov_rad = 3.14159265358979323846;  // 180 degrees, centred on the sensor x axis
  std::int64_t period_us = 13333;    // 75 Hz
  double range_sigma_m = 0.01;       // SICK LMS: ~1 cm systematic-free noise at < 8 m
  double range_max_m = 80.0;         // SICK LMS 80 m mode

  template <class V>
  void VisitFields(V& v) {
    v.Field("beams", beams, "", "beams per scan");
    v.Field("fov_rad", fov_rad, "rad", "field of view, centred on the sensor x axis");
    v.Field("period_us", period_us, "us", "time between scans (13333 us = 75 Hz)");
    v.Field("range_sigma_m", range_sigma_m, "m", "Gaussian range noise");
    v.Field("range_max_m", range_max_m, "m", "largest range; nothing nearer reads as this");
  }
  bool IsValid(std::string* why) const;
};

// The tilting laser: a LaserParams scan line per tilt angle, swept while the vehicle
// stands still. 256 lines at 75 Hz take 256 * 13333 us = 3.41 s.
struct TiltParams {
  LaserParams laser;
  std::int64_t tilt_steps = 256;  // lines per sweep (181 x 256 points)
  double tilt_min_rad = -0.7854;  // -45 degrees: positive tilt turns the plane downwards
  double tilt_max_rad = 0.7854;   // +45 degrees

  template <class V>
  void VisitFields(V& v) {
    v.Group("laser", laser, "the scan line");
    v.Field("tilt_steps", tilt_steps, "", "scan lines per sweep");
    v.Field("tilt_min_rad", tilt_min_rad, "rad", "first tilt (about the sensor y axis; + points down)");
    v.Field("tilt_max_rad", tilt_max_rad, "rad", "last tilt");
  }
  bool IsValid(std::string* why) const;
};

using Isometry3 = Eigen::Isometry3d;

// T_base_sensor of a mount pose.
Isometry3 MountToIsometry(const MountPose& mount);

// Default mounts (Groundhog-like; base frame at the body centre on the floor, x forward).
MountPose DefaultMount(SensorKind kind);

// T_world_base of a vehicle at a plan pose: z on the floor under its centre, pitch and
// roll from the floor heights at its bumpers and sides (length_m, width_m apart).
Isometry3 VehiclePose3(const World& world, const Pose2& T_world_base, double length_m, double width_m);

// One scan, beams per params, the plane tilted by tilt_rad (0 for the fixed lasers).
LaserScan SimulateScan(const World& world, const Isometry3& T_world_sensor, const LaserParams& params,
                       std::uint16_t sensor_id, Rng& rng, double tilt_rad = 0.0);

// A whole tilt sweep: tilt_steps frames, line k at time_us + k * period_us.
std::vector<Frame> SimulateTiltSweep(const World& world, const Isometry3& T_world_sensor,
                                     const TiltParams& params, std::uint16_t sensor_id, TimeUs time_us,
                                     Rng& rng);

// Range of one beam (no noise), after the material rules above. Exposed for the tests.
double BeamRange(const World& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                 double range_max_m);

// Wheel odometry: the integrated pose with noise that grows as a random walk in the
// distance driven (Thrun, Burgard, Fox, Probabilistic Robotics, 5.4: noise proportional to
// the motion), sigma = k * sqrt(distance), plus optional biases from the fault plan.
struct OdometryParams {
  bool enabled = true;                        // false: the runner makes no odometry frames (the cart had none)
  double distance_sigma_m_per_sqrt_m = 0.02;  // 2 cm after 1 m, 20 cm after 100 m: wheel slip
  double yaw_sigma_rad_per_sqrt_m = 0.005;    // 0.3 deg after 1 m: skid steering scrub
  std::int64_t period_us = 20000;             // 50 Hz

  template <class V>
  void VisitFields(V& v) {
    v.Field("enabled", enabled, "", "whether the vehicle has wheel odometry");
    v.Field("distance_sigma_m_per_sqrt_m", distance_sigma_m_per_sqrt_m, "m/sqrt(m)", "distance noise (slip)");
    v.Field("yaw_sigma_rad_per_sqrt_m", yaw_sigma_rad_per_sqrt_m, "rad/sqrt(m)", "heading noise per distance");
    v.Field("period_us", period_us, "us", "time between readings");
  }
  bool IsValid(std::string* why) const;
};

// Systematic odometry errors (a fault plan's "odometry bias").
struct OdometryBias {
  double scale = 0.0;                // relative distance error, e.g. 0.05 = reads 5 % long
  double yaw_rad_per_m = 0.0;        // heading drift per metre driven
};

class OdometryModel {
 public:
  OdometryModel(const OdometryParams& params, std::uint16_t sensor_id) : params_(params), sensor_id_(sensor_id) {}

  // The vehicle moved from T_world_prev to T_world_now; returns the new reading.
  Odometry Update(const Pose2& T_world_prev, const Pose2& T_world_now, const OdometryBias& bias, Rng& rng);
  const Pose2& T_odom_base() const { return T_odom_base_; }

 private:
  OdometryParams params_;
  std::uint16_t sensor_id_;
  Pose2 T_odom_base_;
};

// Gas: a background plus pockets whose concentration falls off as a Gaussian of the plan
// distance from the pocket's centre, so each pocket has a gradient to follow or avoid.
struct GasPocket {
  Point2 center;
  double sigma_m = 10.0;      // spread: concentration is 61 % of the peak at sigma, 14 % at 2 sigma
  double ch4_peak_pct = 0.0;  // methane added at the centre
  double co_peak_ppm = 0.0;   // carbon monoxide added at the centre
  double o2_drop_pct = 0.0;   // oxygen displaced at the centre
};

struct GasField {
  double ch4_pct = 0.0;   // fresh air
  double o2_pct = 20.9;
  double co_ppm = 0.0;
  std::vector<GasPocket> pockets;

  GasReading At(const Point2& p) const;  // exact field value (no sensor), sensor_id 0
};

struct GasSensorParams {
  double ch4_sigma_pct = 0.02;  // catalytic methanometer: +-0.1 % CH4 accuracy class
  double o2_sigma_pct = 0.05;   // electrochemical O2 cell
  double co_sigma_ppm = 1.0;    // electrochemical CO cell, 1 ppm resolution
  std::int64_t period_us = 1000000;  // 1 Hz

  template <class V>
  void VisitFields(V& v) {
    v.Field("ch4_sigma_pct", ch4_sigma_pct, "%", "methane reading noise");
    v.Field("o2_sigma_pct", o2_sigma_pct, "%", "oxygen reading noise");
    v.Field("co_sigma_ppm", co_sigma_ppm, "ppm", "carbon monoxide reading noise");
    v.Field("period_us", period_us, "us", "time between readings");
  }
  bool IsValid(std::string* why) const;
};

// A reading at a plan position; concentrations are clamped at 0 (and O2 at 100 %).
GasReading SimulateGas(const GasField& field, const Point2& position, const GasSensorParams& params,
                       std::uint16_t sensor_id, Rng& rng);

}  // namespace adit::sim
