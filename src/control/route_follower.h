// The temporary retract behaviour (until the navigation module lands): drive back out
// along the way in, backwards -- the vehicle is symmetric and never turns around.
//
// RouteRecorder keeps breadcrumbs of the odometry pose while exploring:
//   1. the first pose observed is breadcrumbs[0], the start;
//   2. a new breadcrumb is added once the vehicle is spacing_m from the last one;
//      With each breadcrumb goes the vehicle's offset across the drift from the side walls
//      there (control/wall_centring.h; NaN when the walls were not both seen), so the
//      retract can retrace where the planner put the vehicle -- beside a rail, round an
//      obstacle -- rather than the middle, which odometry drift cannot shift;
//   3. memory is bounded: at breadcrumbs_max, every second breadcrumb is dropped (the start
//      is kept) and spacing_m doubles. So a route costs 1000 / breadcrumb_spacing_m crumbs
//      per km (2000, 32 kB at 0.5 m) up to breadcrumbs_max * breadcrumb_spacing_m (4.1 km
//      at the defaults), and never more than breadcrumbs_max crumbs (128 kB) in all; beyond
//      that the whole route stays, at a coarser spacing.
//
// FollowRouteBackwards, each step:
//   4. drops the newest breadcrumbs that are passed -- nearer than lookahead_m, or ahead of
//      the vehicle (x > 0 in the base frame, i.e. behind it as it reverses) -- but never the
//      start;
//   5. steers by pure pursuit to the newest breadcrumb left, p in the base frame:
//      curvature = 2 p.y / |p|^2 (Coulter 1992, CMU-RI-TR-92-01). Curvature is geometric
//      (yaw' = speed * curvature), so the circle through p is the same in either direction:
//      a target behind and to the left (p.x < 0, p.y > 0) gives positive curvature;
//   6. speed = -retract_speed_mps / (1 + turn_slowdown_m * |curvature|), clamped to the
//      vehicle;
//   7. reports the start reached -- and commands a stop -- once only the start is left and
//      it is within goal_tolerance_m, or has been passed (x >= 0).
// The core records in explore only (scan and blocked do not move), never in retract.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "base/pose2.h"
#include "base/step_output.h"
#include "base/vehicle.h"

namespace adit {

struct RouteParams {
  double breadcrumb_spacing_m = 0.5;   // < lookahead_m / 2: pure pursuit always has a target
  std::int64_t breadcrumbs_max = 8192; // 128 kB of Point2; 4.1 km at 0.5 m before thinning
  double lookahead_m = 1.5;            // ~0.75 vehicle lengths: tight drifts, little cutting
  double retract_speed_mps = 0.3;      // Groundhog crept at ~0.3 m/s
  double turn_slowdown_m = 1.0;        // halves the speed at 1/m curvature
  double goal_tolerance_m = 0.5;       // the start is reached within this

  template <class V>
  void VisitFields(V& v) {
    v.Field("breadcrumb_spacing_m", breadcrumb_spacing_m, "m", "distance between recorded breadcrumbs");
    v.Field("breadcrumbs_max", breadcrumbs_max, "", "breadcrumbs kept at most; thinned by half beyond");
    v.Field("lookahead_m", lookahead_m, "m", "pure-pursuit lookahead when reversing");
    v.Field("retract_speed_mps", retract_speed_mps, "m/s", "reversing speed on a straight route");
    v.Field("turn_slowdown_m", turn_slowdown_m, "m", "speed divided by 1 + this * |curvature|");
    v.Field("goal_tolerance_m", goal_tolerance_m, "m", "the start counts as reached within this");
  }
  bool IsValid(std::string* why) const;
};

// Breadcrumbs in the odometry frame; breadcrumbs[0] is the start, the back the newest.
struct Route {
  std::vector<Point2> breadcrumbs;
  std::vector<double> wall_offset_m;  // per breadcrumb: left of the walls' centre line, or NaN
  double spacing_m = 0.0;  // current spacing (doubles on each thinning)
};

class RouteRecorder {
 public:
  // Steps 1-3 for one odometry pose T_odom_base; wall_offset_m is NaN when not measured.
  void Observe(const Pose2& T_odom_base, const RouteParams& params,
               double wall_offset_m = std::numeric_limits<double>::quiet_NaN());
  // True when Observe(T_odom_base) would add a breadcrumb: the caller measures the wall
  // offset only then.
  bool WouldRecord(const Pose2& T_odom_base) const;
  const Route& route() const { return route_; }
  Route& mutable_route() { return route_; }

 private:
  Route route_;
};

struct RouteFollowResult {
  Command command;            // reversing, or speed 0 and stop at the start / without a route
  bool start_reached = false;
  std::size_t breadcrumbs_left = 0;
  Point2 target_base;         // the breadcrumb steered to, in the base frame
  double target_wall_offset_m = std::numeric_limits<double>::quiet_NaN();  // recorded there
  std::string reason;         // why the speed is 0, when it is
};

// Steps 4-7. Consumes passed breadcrumbs from `route`.
RouteFollowResult FollowRouteBackwards(Route* route, const Pose2& T_odom_base,
                                       const VehicleParams& vehicle, const RouteParams& params);

}  // namespace adit
