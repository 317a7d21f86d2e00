// A cross-section of the drift: one scan of a laser whose plane stands across the vehicle's
// direction of travel (the upward laser), as the CMU mine mapper took them (S. Thrun et al.,
// "A system for volumetric robotic mapping of abandoned mines", ICRA 2003, sec. III; the
// report CMU-CS-02-185).
//   1. Each beam's return is put into the base frame (the mount) and the map frame (the
//      pose). A beam with no valid return (0) or nothing within range leaves a gap.
//   2. In the base frame's y-z plane (u = left, v = up, the plane across the travel
//      direction) the valid returns, in beam order, form the section's ring. Seen from one
//      sensor the ring is star-shaped around it, so in beam order it is a simple polygon.
//   3. The polygon is the ring closed by the straight chord from its last valid return back
//      to its first: nothing outside what the laser saw is added (with a 180-degree upward
//      laser the chord runs level at the sensor, and the area is that above it; with a
//      270-degree laser it runs along the floor under the vehicle). Gaps inside the ring are
//      bridged by their chord for the area only -- the mesh leaves them open.
//   4. Area and centroid by the shoelace formula; width and height are the extents of the
//      ring in u and v.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "base/frame.h"
#include "base/time.h"

namespace adit::mapping {

struct CrossSection {
  TimeUs time_us = 0;
  std::uint16_t sensor_id = 0;
  double route_m = 0.0;                         // route distance of the vehicle at this scan
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d origin_map_m = Eigen::Vector3d::Zero();  // the sensor
  std::vector<Eigen::Vector3d> ring_map_m;      // one per beam (zero where !valid); VolumetricMap
  std::vector<bool> valid;                      // empties both once the ring is in the mesh
  std::int64_t valid_beams = 0;
  double area_m2 = 0.0;                         // 0 when fewer than 3 valid returns
  double width_m = 0.0;
  double height_m = 0.0;
  Eigen::Vector3d centroid_map_m = Eigen::Vector3d::Zero();
};

// The beam's unit direction in the sensor frame (sim/sensors.h's convention).
Eigen::Vector3d BeamDirection(double angle_rad, double tilt_rad);

// T_base_sensor of a mount (R = Rz(yaw) Ry(pitch) Rx(roll)), as the simulator mounts it.
Eigen::Isometry3d MountIsometry(const MountPose& mount);

// Whether `T_base_sensor`'s scan plane stands across the base x axis within angle_max_rad.
bool IsCrossPlane(const Eigen::Isometry3d& T_base_sensor, double angle_max_rad);

// Steps 1-4 for one scan (ranges already checked finite and non-negative).
CrossSection MakeCrossSection(TimeUs time_us, const LaserScan& scan, const Eigen::Isometry3d& T_base_sensor,
                              const Eigen::Isometry3d& T_map_base, double route_m);

}  // namespace adit::mapping
