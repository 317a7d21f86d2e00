// Hand-built scans for control tests: beams every 1 degree from -90 to +90 degrees, all at
// one range unless set, so a test can say "beams 100..120 open" and compute the angles.
#pragma once

#include <vector>

#include "base/frame.h"

namespace adit::testing {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// 181 beams, beam i at (i - 90) degrees, every range `range_m`, range_max 30 m.
inline LaserScan FanScan(float range_m) {
  LaserScan scan;
  scan.angle_min_rad = -90.0 * kDegToRad;
  scan.angle_increment_rad = 1.0 * kDegToRad;
  scan.range_max_m = 30.0f;
  scan.ranges_m.assign(181, range_m);
  return scan;
}

inline void SetBeams(LaserScan* scan, int first, int last, float range_m) {
  for (int i = first; i <= last; ++i) scan->ranges_m[i] = range_m;
}

}  // namespace adit::testing
