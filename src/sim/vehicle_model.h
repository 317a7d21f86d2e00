// The simulated vehicle: kinematics, command limits and latency, slip, exact collision of
// its footprint with the world, and wheel contacts with rails.
//
// Kinematics. Groundhog steers both axles (in opposite senses), so its body centre moves on
// an arc of the commanded curvature with the body tangent to the arc: a unicycle at the
// centre with yaw rate = speed * curvature, either direction of travel. Each step is
// integrated exactly along the arc (x += (sin(th + dth) - sin th) / k, ...), with the
// series limit for a straight path.
// Commands. A command takes effect latency_us after it is given (a FIFO of integer times,
// bounded by commands_max). Speed is clamped to +-speed_mps_max and approaches its target
// at accel_mps2 (speeding up) or decel_mps2 (slowing, and whenever stop is set); curvature
// is clamped to +-curvature_inv_m_max and slews at curvature_rate_inv_m_per_s.
// Slip. The wheels' speed is not the ground speed: ground speed = wheel speed * (1 -
// slip_mean - slip_sigma * N(0,1)) per step, and the yaw rate gets a skid term
// yaw_slip_sigma_rad_per_sqrt_m * N(0,1) * sqrt(distance) -- what the odometry cannot see.
// Collision (exact): the body is the box length x width x [clearance, height] above the
// floor under its centre. It collides with a wall when the oriented rectangle meets a wall
// segment (Liang-Barsky clip in the body frame); with an obstacle whose shape meets the box
// (separating axes for boxes, closest point for cylinders, convex minimisation for beams,
// the widest cross-section for rubble); with a roof lower than its top anywhere over the
// footprint, and with a floor rising more than step_m_max above its wheels (both exact,
// because the planes are linear over the clipped footprint polygon).
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "base/pose2.h"
#include "base/step_output.h"
#include "base/time.h"
#include "base/vehicle.h"
#include "sim/random.h"
#include "sim/world.h"

namespace adit::sim {

struct VehicleModelParams {
  VehicleParams body;                       // size and limits shared with the core
  std::int64_t latency_us = 200000;         // actual command-to-wheels delay (body.latency_s is the core's assumption)
  double accel_mps2 = 0.3;                  // speeding-up limit (Groundhog: slow hydraulic drive)
  double curvature_rate_inv_m_per_s = 1.0;  // steering slew: full lock to full lock in 1.6 s
  double slip_mean = 0.0;                   // systematic slip: 0.1 = 10 % slower over ground than the wheels
  double slip_sigma = 0.02;                 // random slip per step, fraction of speed
  double yaw_slip_sigma_rad_per_sqrt_m = 0.003;  // skid of the steering, per sqrt(m) driven
  double clearance_m = 0.15;                // body underside above the floor; lower things pass under
  double step_m_max = 0.2;                  // highest step the wheels climb (~ wheel radius / 2)
  double wheel_base_m = 1.4;                // axle to axle
  double track_m = 1.0;                     // wheel centre to wheel centre across
  double wheel_width_m = 0.2;               // contact patch across
  double wheel_patch_m = 0.3;               // contact patch along
  std::int64_t commands_max = 4096;         // pending commands bound: 20 s of latency at 200 Hz

  template <class V>
  void VisitFields(V& v) {
    v.Group("body", body, "vehicle shape and limits (base/vehicle.h)");
    v.Field("latency_us", latency_us, "us", "command-to-wheels delay");
    v.Field("accel_mps2", accel_mps2, "m/s^2", "acceleration limit");
    v.Field("curvature_rate_inv_m_per_s", curvature_rate_inv_m_per_s, "1/(m s)", "steering slew limit");
    v.Field("slip_mean", slip_mean, "", "systematic ground-speed loss, fraction");
    v.Field("slip_sigma", slip_sigma, "", "random ground-speed slip per step, fraction");
    v.Field("yaw_slip_sigma_rad_per_sqrt_m", yaw_slip_sigma_rad_per_sqrt_m, "rad/sqrt(m)", "steering skid");
    v.Field("clearance_m", clearance_m, "m", "body underside above the floor");
    v.Field("step_m_max", step_m_max, "m", "highest step the wheels climb");
    v.Field("wheel_base_m", wheel_base_m, "m", "axle distance");
    v.Field("track_m", track_m, "m", "wheel distance across");
    v.Field("wheel_width_m", wheel_width_m, "m", "wheel contact patch width");
    v.Field("wheel_patch_m", wheel_patch_m, "m", "wheel contact patch length");
    v.Field("commands_max", commands_max, "", "bound on commands waiting out the latency");
  }
  bool IsValid(std::string* why) const;
};

struct Collision {
  bool hit = false;
  std::string what;  // a sentence with the figures: "wall 12 from (x, y) to (x, y)", ...
};

// The exact footprint test at one pose.
Collision CheckCollision(const World& world, const Pose2& T_world_base, const VehicleModelParams& params);

// Which of the four wheels (front-left, front-right, rear-left, rear-right) stand on a rail.
std::vector<bool> WheelsOnRails(const World& world, const Pose2& T_world_base, const VehicleModelParams& params);

struct VehicleStep {
  Pose2 T_world_base;
  double speed_mps = 0.0;          // ground speed, signed
  double wheel_speed_mps = 0.0;    // what the wheels turn at (odometry's view, before slip)
  double distance_m = 0.0;         // driven this step, over ground
  Collision collision;
  int new_rail_contacts = 0;       // wheels that went onto a rail this step
};

class VehicleModel {
 public:
  VehicleModel(const VehicleModelParams& params, const Pose2& start);

  // Queue a command given at time_us; it acts from time_us + latency_us.
  void Command(TimeUs time_us, const adit::Command& command);
  // Advance from now_us to now_us + dt_us: apply the commands due by now_us, limit, slip,
  // move, collide.
  VehicleStep Step(const World& world, TimeUs now_us, TimeUs dt_us, Rng& rng);

  const Pose2& pose() const { return pose_; }
  double wheel_speed_mps() const { return speed_mps_; }
  double curvature_inv_m() const { return curvature_inv_m_; }
  std::int64_t rail_contacts() const { return rail_contacts_; }

 private:
  struct Pending {
    TimeUs apply_us;
    adit::Command command;
  };
  VehicleModelParams params_;
  Pose2 pose_;
  double speed_mps_ = 0.0;
  double curvature_inv_m_ = 0.0;
  adit::Command active_;  // default: stopped
  std::deque<Pending> pending_;
  std::vector<bool> on_rail_{false, false, false, false};
  std::int64_t rail_contacts_ = 0;
};

}  // namespace adit::sim
