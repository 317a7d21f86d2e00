// The scripted driver of a driven scenario: it takes the vehicle round a fixed route, as
// people pushed the CMU mapping cart through Bruceton, while the core only maps. It steers
// by pure pursuit (Coulter 1992, CMU-RI-TR-92-01) on the true pose -- a person walking the
// cart sees where they are -- so the route is the same whatever the core estimates:
//   1. project the vehicle onto the current route segment; move on to the next segment
//      when the projection passes the segment's end;
//   2. the goal point lies lookahead_m further along the route from the projection;
//   3. curvature = 2 sin(alpha) / lookahead_m, alpha the goal's bearing in the body frame;
//   4. done (stop) within goal_tolerance_m of the last waypoint, on the last segment.
#pragma once

#include <cstddef>

#include "base/pose2.h"
#include "base/step_output.h"
#include "run/scenario.h"

namespace adit::run {

class RouteDriver {
 public:
  explicit RouteDriver(const DriverSpec& spec) : spec_(spec) {}

  // The command for the vehicle at its true pose (steps 1-4).
  Command Drive(const Pose2& T_world_base);
  bool done() const { return done_; }

 private:
  DriverSpec spec_;
  std::size_t segment_ = 0;  // route[segment_] -> route[segment_ + 1]
  bool done_ = false;
};

}  // namespace adit::run
