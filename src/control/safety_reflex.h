// The safety reflex: whatever the planners ask, the speed is cut to zero when a laser
// return lies inside the stopping envelope in the direction of travel. It runs on the
// latest horizontal scan, after the planners and the vehicle clamp, and has the last word
// on speed (a later SpeedRamp can only lower |speed| further).
//
// The envelope (base frame of control/scan_points.h; d = +1 driving forwards, -1 backwards):
//   1. the leading end is x = d * length_m / 2;
//   2. stopping length L = |v| * latency_s + v^2 / (2 * decel_mps2) + front_margin_m
//      (distance covered before the brakes act, then braking, then a margin);
//   3. a return p intrudes when 0 <= d * p.x - length_m / 2 <= L and
//      |p.y| <= width_m / 2 + side_margin_m.
// Returns behind the leading end -- beside or inside the body, or behind the vehicle -- are
// not in the direction of travel and never stop it. Curvature is not swept: at Groundhog's
// speeds the stopping length is well under a metre, where the arc stays within the margin.
#pragma once

#include <string>
#include <vector>

#include "base/pose2.h"
#include "base/step_output.h"
#include "base/vehicle.h"

namespace adit {

struct ReflexParams {
  double side_margin_m = 0.15;   // each side: steering and localisation slop at a walking pace
  double front_margin_m = 0.30;  // beyond the braking distance: range noise and a safe gap

  template <class V>
  void VisitFields(V& v) {
    v.Field("side_margin_m", side_margin_m, "m", "envelope margin on each side of the vehicle");
    v.Field("front_margin_m", front_margin_m, "m", "envelope margin beyond the braking distance");
  }
  bool IsValid(std::string* why) const;
};

struct ReflexResult {
  Command command;                 // the desired command, or speed 0 and stop when fired
  bool fired = false;
  Point2 nearest_point_base;       // when fired: the intruding return nearest the leading end
  double gap_m = 0.0;              // when fired: its distance ahead of the leading end
  double envelope_length_m = 0.0;  // L above; 0 when the command does not move
  std::string reason;              // when fired: "return 0.42 m ahead of the front, inside ..."
};

// Stopping length L (step 2) at `speed_mps` (either sign).
double StoppingLength(double speed_mps, const VehicleParams& vehicle, const ReflexParams& params);

// Applies the reflex to `desired` given the real returns `points_base` of the latest
// horizontal scan (ScanPointsInBase). A command with stop set or speed 0 passes unchanged.
// Ties between equally near returns go to the first in `points_base`.
ReflexResult ApplySafetyReflex(const Command& desired, const std::vector<Point2>& points_base,
                               const VehicleParams& vehicle, const ReflexParams& params);

}  // namespace adit
