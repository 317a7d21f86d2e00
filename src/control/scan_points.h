// A horizontal 2-D scan as points in the vehicle's base frame, for the reflex and the
// explore behaviour. The base frame: origin at the vehicle's geometric centre, x forward,
// y left, z up (the vehicle is symmetric, so its "front" is the +x end). The sensor pose
// T_base_sensor is a full 3-D mount (roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll)), so an
// upside-down laser (roll = pi) mirrors its beams correctly; points are projected onto the
// base x-y plane.
#pragma once

#include <vector>

#include "base/frame.h"
#include "base/pose2.h"

namespace adit {

// True for a real return: 0 < range_m < range_max_m (0 is "no valid return", >= range_max_m
// is "nothing within range"); NaN and infinities are never real.
bool IsRealReturn(float range_m, float range_max_m);

// Beam `index`'s direction in the base frame, radians (projected onto the x-y plane).
double BeamDirectionInBase(const LaserScan& scan, int index, const MountPose& T_base_sensor);

// The real returns of `scan` in the base frame, in beam order.
std::vector<Point2> ScanPointsInBase(const LaserScan& scan, const MountPose& T_base_sensor);

}  // namespace adit
