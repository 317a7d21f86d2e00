// Simulated worlds and sensor readings for the vertical SLAM tests and its evaluation
// (tests/bench/vertical_slam_eval.cc): a straight drift with a flat start, a grade and a
// flat top, built with the simulator's own builder, and the horizontal and vertical laser
// scans at the simulator's 3-D pose of the vehicle on the floor (sim::VehiclePose3).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "base/frame.h"
#include "base/pose2.h"
#include "sim/random.h"
#include "sim/sensors.h"
#include "sim/world.h"
#include "sim/world_builder.h"
#include "slam/vertical_slam.h"

namespace adit::vs_testing {

constexpr double kVehicleLength_m = 2.0;  // sim::VehicleModelParams body defaults
constexpr double kVehicleWidth_m = 1.2;

struct RampSpec {
  double flat_before_m = 20.0;  // level floor before the grade: the estimate starts level
  double grade_m = 300.0;       // plan length of the grade
  double grade = 0.05;          // rise over run
  double flat_after_m = 20.0;   // level floor at the top
  double width_m = 4.0;
  double height_m = 2.2;
  double end_cap_m = 0.0;       // > 0: extra drift so the far dead end is out of range
};

// The drift runs along +x: flat from -flat_before_m to 0, the grade from 0 to grade_m, flat
// to grade_m + flat_after_m. The vehicle starts 5 m into the flat part.
inline sim::World RampWorld(const RampSpec& spec) {
  sim::WorldBuilder builder("vertical_slam ramp");
  sim::DriftSpec drift;
  drift.name = "ramp";
  const double top_m = spec.grade * spec.grade_m;
  drift.centreline = {{-spec.flat_before_m, 0.0}, {0.0, 0.0}, {spec.grade_m, 0.0},
                      {spec.grade_m + spec.flat_after_m, 0.0}};
  drift.floor_z_m = {0.0, 0.0, top_m, top_m};
  drift.width_m = spec.width_m;
  drift.height_m = spec.height_m;
  builder.AddDrift(drift);
  builder.SetStart(Pose2{-spec.flat_before_m + 5.0, 0.0, 0.0});
  Outcome<sim::World> world = sim::World::Build(builder.Finish());
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", world.error().message.c_str());
    std::abort();
  }
  return std::move(world).value();
}

// A level drift from x = -5 along +x for `straight_m`, then (after_m > 0) a turn of
// `turn_rad` to the left and `after_m` more; a dead end at each end.
inline sim::World BendWorld(double straight_m, double turn_rad, double after_m, double width_m = 4.0) {
  sim::WorldBuilder builder("vertical_slam bend");
  sim::DriftSpec drift;
  drift.name = "bend";
  drift.centreline = {{-5.0, 0.0}, {straight_m, 0.0}};
  if (after_m > 0.0) {
    drift.centreline.push_back({straight_m + after_m * std::cos(turn_rad), after_m * std::sin(turn_rad)});
  }
  drift.width_m = width_m;
  builder.AddDrift(drift);
  builder.SetStart(Pose2{0.0, 0.0, 0.0});
  Outcome<sim::World> world = sim::World::Build(builder.Finish());
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", world.error().message.c_str());
    std::abort();
  }
  return std::move(world).value();
}

// What the vehicle senses at one plan pose.
struct Reading {
  Eigen::Isometry3d T_world_base;  // truth, on the floor
  LaserScan horizontal;
  LaserScan vertical;
};

inline Reading Sense(const sim::World& world, const Pose2& plan, const sim::LaserParams& laser, sim::Rng& rng) {
  Reading r;
  r.T_world_base = sim::VehiclePose3(world, plan, kVehicleLength_m, kVehicleWidth_m);
  const MountPose h = sim::DefaultMount(SensorKind::kLaserHorizontal);
  const MountPose v = sim::DefaultMount(SensorKind::kLaserVertical);
  r.horizontal = sim::SimulateScan(world, r.T_world_base * sim::MountToIsometry(h), laser, 0, rng);
  r.vertical = sim::SimulateScan(world, r.T_world_base * sim::MountToIsometry(v), laser, 1, rng);
  return r;
}

inline slam::Pose3 TruthPose3(const Eigen::Isometry3d& T_world_base) { return slam::FromIsometry(T_world_base); }

}  // namespace adit::vs_testing
