// PD path following: from a planned path and the vehicle's pose to a speed and curvature
// command (the Groundhog navigator's follower; the safety reflex stays underneath, in the
// core).
//   1. Progress: the nearest point of the path on the segments at or after the last one
//      used (progress never goes back, so a path that doubles back is followed in order).
//   2. Errors in the travel direction: lateral e (m, positive with the vehicle left of the
//      path) and heading psi = travel heading - segment yaw, wrapped. Travel heading is the
//      yaw forwards and yaw + pi backwards: the vehicle is symmetric.
//   3. PD on the distance travelled: kappa_travel = -(kp * e + kd * psi). Linearised
//      (e' = psi, psi' = kappa per metre) this is e'' + kd e' + kp e = 0, critically damped
//      at kd^2 = 4 kp; the defaults (0.5 1/m^2, 1.5 1/m) are slightly over-damped.
//      Curvature is geometric (yaw' = speed * curvature): backwards, the command is
//      -kappa_travel.
//   4. Speed = cruise / (1 + turn_slowdown_m * |kappa|), and no more than
//      end_gain * (distance to the end) + crawl, so it slows into the end of the path.
//   5. Done when the end is within end_tolerance_m (or passed: progress on the last segment
//      beyond its end); lost when |e| > lateral_error_m_max (the plan no longer describes
//      where the vehicle is). Both stop the vehicle and say why.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "base/pose2.h"
#include "base/step_output.h"
#include "base/vehicle.h"

namespace adit::nav {

struct PathFollowerParams {
  double kp_per_m2 = 1.0;           // step 3
  double kd_per_m = 2.0;            // step 3
  double cruise_speed_mps = 0.3;    // Groundhog crept at ~0.3 m/s
  double turn_slowdown_m = 1.0;     // halves the speed at 1/m curvature
  double end_gain_per_s = 0.5;      // step 4: 0.5 m/s per m to go
  double crawl_speed_mps = 0.05;    // step 4: never slower than this before the end
  double end_tolerance_m = 0.3;     // step 5: one lattice move
  double lateral_error_m_max = 1.0; // step 5: half a drift's spare width

  template <class V>
  void VisitFields(V& v) {
    v.Field("kp_per_m2", kp_per_m2, "1/m^2", "curvature per metre of lateral error");
    v.Field("kd_per_m", kd_per_m, "1/m", "curvature per radian of heading error");
    v.Field("cruise_speed_mps", cruise_speed_mps, "m/s", "speed on a straight path");
    v.Field("turn_slowdown_m", turn_slowdown_m, "m", "speed divided by 1 + this * |curvature|");
    v.Field("end_gain_per_s", end_gain_per_s, "1/s", "speed limit per metre left to the path's end");
    v.Field("crawl_speed_mps", crawl_speed_mps, "m/s", "least speed before the end is reached");
    v.Field("end_tolerance_m", end_tolerance_m, "m", "the path is done within this of its end");
    v.Field("lateral_error_m_max", lateral_error_m_max, "m", "farther than this from the path, it is lost");
  }
  bool IsValid(std::string* why) const;
};

// A path to follow, in the frame of the poses given to Follow.
struct FollowedPath {
  std::vector<Point2> points;  // >= 2 to be followable
  bool backwards = false;      // drive it in reverse (retract)
  std::size_t segment = 0;     // progress: the segment in use (step 1)
};

struct PathFollowResult {
  Command command;             // speed 0 and stop when done or lost
  bool done = false;
  bool lost = false;
  double lateral_error_m = 0.0;
  double heading_error_rad = 0.0;
  double remaining_m = 0.0;    // to the end along the path
  std::string reason;          // when done or lost
};

// Steps 1-5. Advances path->segment.
PathFollowResult FollowPath(FollowedPath* path, const Pose2& T_frame_base, const VehicleParams& vehicle,
                            const PathFollowerParams& params);

}  // namespace adit::nav
