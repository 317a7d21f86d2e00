// The safety reflex: whatever the planners ask, the speed is cut to zero when a laser
// return would come too close to the body before the vehicle could stop. It runs on the
// latest horizontal scan, after the planners and the vehicle clamp, and has the last word
// on speed (a later SpeedRamp can only lower |speed| further).
//
// The envelope (base frame of control/scan_points.h; d = +1 driving forwards, -1 backwards):
//   1. stopping length L = |v| * latency_s + v^2 / (2 * decel_mps2) + front_margin_m
//      (distance covered before the brakes act, then braking, then a margin);
//   2. the body (length_m x width_m) is swept along the commanded arc (curvature k) over
//      d * L, sampled every <= 2 cm;
//   3. a return's clearance is its distance from the body's rectangle at a sampled pose;
//   4. it intrudes when, at some sampled pose, its clearance is below side_margin_m AND
//      below its clearance now (by more than 5 mm).
// Why swept and "closer than now": a straight box of width + 2 * margin stopped the vehicle
// at the mouth of a passage 1.5 m wide for a 1.2 m vehicle (0.15 m a side) whenever it was a
// centimetre off centre, and ignored the commanded turn that was steering it clear. A wall
// alongside at constant distance is not approached, so it never fires; a turn that swings a
// corner into it does, at the front or the rear. Returns the vehicle drives away from never
// stop it.
#pragma once

#include <string>
#include <vector>

#include "base/pose2.h"
#include "base/step_output.h"
#include "base/vehicle.h"

namespace adit {

struct ReflexParams {
  double side_margin_m = 0.05;   // closest approach to the swept body: steering lag within L
  double front_margin_m = 0.30;  // beyond the braking distance: range noise and a safe gap

  template <class V>
  void VisitFields(V& v) {
    v.Field("side_margin_m", side_margin_m, "m", "closest a return may come to the body swept over the stopping length");
    v.Field("front_margin_m", front_margin_m, "m", "envelope margin beyond the braking distance");
  }
  bool IsValid(std::string* why) const;
};

struct ReflexResult {
  Command command;                 // the desired command, or speed 0 and stop when fired
  bool fired = false;
  Point2 nearest_point_base;       // when fired: the return that intrudes first along the arc
  double gap_m = 0.0;              // when fired: its clearance from the body now
  double envelope_length_m = 0.0;  // L above; 0 when the command does not move
  std::string reason;              // when fired: "return 0.42 m from the body (x .., y ..) ..."
};

// Stopping length L (step 2) at `speed_mps` (either sign).
double StoppingLength(double speed_mps, const VehicleParams& vehicle, const ReflexParams& params);

// Applies the reflex to `desired` given the real returns `points_base` of the latest
// horizontal scan (ScanPointsInBase). A command with stop set or speed 0 passes unchanged.
// The return reported is the one met first along the arc; ties go to the one nearer the body
// now, then to the first in `points_base`.
ReflexResult ApplySafetyReflex(const Command& desired, const std::vector<Point2>& points_base,
                               const VehicleParams& vehicle, const ReflexParams& params);

}  // namespace adit
