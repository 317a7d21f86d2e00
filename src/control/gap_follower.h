// The temporary explore behaviour (until the planner of plan/ lands): drive forwards into
// the widest free gap of the horizontal scan, a reactive "follow the open corridor" rule.
//
//   1. A beam is free when its range is >= free_range_m, or >= range_max_m ("nothing
//      within range"). A range of 0 ("no valid return") is free only if no_return_is_free:
//      off by default, because a dazzled, dusty or dead laser reports zeros, and treating
//      them as open space would drive the vehicle blind.
//   2. Only beams pointing within field_of_view_rad / 2 of straight ahead (+x of the base
//      frame, control/scan_points.h) take part.
//   3. A gap is a run of consecutive free beams; its width is (beams) * |angle increment|.
//      Gaps narrower than the vehicle plus 2 * clearance_m seen at free_range_m
//      (width_rad_min = 2 asin((width_m + 2 clearance_m) / (2 free_range_m))) are dropped.
//   4. The widest gap (most beams) wins; ties go to the gap whose centre is closest to
//      straight ahead (centres within 1e-9 rad count as equally close, so mirror images
//      tie despite rounding), then to the lowest first beam index: deterministic.
//   5. Pure pursuit to the gap centre at lookahead_m: curvature = 2 sin(alpha) / lookahead_m,
//      alpha the centre's direction in the base frame (Coulter 1992, CMU-RI-TR-92-01).
//   6. Speed = cruise_speed_mps / (1 + turn_slowdown_m * |curvature|), times a clearance
//      factor rising linearly from 0 at stop_range_m to 1 at slow_range_m, measured from the
//      front to the nearest real return in the vehicle's lane (|y| <= width_m / 2 +
//      clearance_m). At or below stop_range_m, or with no gap: speed 0 and stop, with why.
//   7. The command is clamped to the vehicle's limits (ClampToVehicle).
#pragma once

#include <string>

#include "base/frame.h"
#include "base/pose2.h"
#include "base/step_output.h"
#include "base/vehicle.h"

namespace adit {

struct GapFollowerParams {
  double free_range_m = 3.0;           // ~1.5 drift widths of open space counts as a way on
  bool no_return_is_free = false;      // zeros are unknown, not open (fail safe, step 1)
  double field_of_view_rad = 3.141592653589793;  // +-90 deg: the front half-plane
  double clearance_m = 0.2;            // room each side of the vehicle for a gap to count
  double lookahead_m = 2.0;            // pure-pursuit lookahead, ~1 vehicle length ahead
  double cruise_speed_mps = 0.3;       // Groundhog crept at ~0.3 m/s
  double turn_slowdown_m = 1.0;        // halves the speed at 1/m curvature
  double stop_range_m = 0.5;           // nearest return this close to the front: stop
  double slow_range_m = 2.0;           // full speed only with this much room ahead

  template <class V>
  void VisitFields(V& v) {
    v.Field("free_range_m", free_range_m, "m", "a beam at least this long is free");
    v.Field("no_return_is_free", no_return_is_free, "", "treat range 0 (no valid return) as free");
    v.Field("field_of_view_rad", field_of_view_rad, "rad", "beams within half of this of straight ahead take part");
    v.Field("clearance_m", clearance_m, "m", "room each side of the vehicle a gap must leave");
    v.Field("lookahead_m", lookahead_m, "m", "pure-pursuit lookahead distance");
    v.Field("cruise_speed_mps", cruise_speed_mps, "m/s", "speed on a straight, clear way");
    v.Field("turn_slowdown_m", turn_slowdown_m, "m", "speed divided by 1 + this * |curvature|");
    v.Field("stop_range_m", stop_range_m, "m", "stop when the nearest return ahead is this close");
    v.Field("slow_range_m", slow_range_m, "m", "slow down when the nearest return ahead is closer");
  }
  bool IsValid(std::string* why) const;
};

// A run of consecutive free beams [first_beam, last_beam] of the scan.
struct Gap {
  int first_beam = 0;
  int last_beam = 0;
  double width_rad = 0.0;
  double centre_rad = 0.0;  // direction of the centre in the base frame
};

struct GapFollowResult {
  Command command;
  bool gap_found = false;
  Gap gap;                        // the chosen gap, when found
  double nearest_ahead_m = 0.0;   // step 6 clearance; infinity when the lane is empty
  std::string reason;             // why the speed is 0, when it is
};

// The gaps of steps 1-3, in beam order.
std::vector<Gap> FindGaps(const LaserScan& scan, const MountPose& T_base_sensor,
                          const VehicleParams& vehicle, const GapFollowerParams& params);

// Steps 1-7 on the latest horizontal scan.
GapFollowResult FollowWidestGap(const LaserScan& scan, const MountPose& T_base_sensor,
                                const VehicleParams& vehicle, const GapFollowerParams& params);

}  // namespace adit
