// The core's one parameter tree: every module's params as a group. `adit params print`
// prints it; a YAML file given with --params overrides any part of it (io/params_yaml.h).
#pragma once

#include <string>

#include "base/error.h"
#include "base/vehicle.h"
#include "control/command_limits.h"
#include "control/gap_follower.h"
#include "control/route_follower.h"
#include "control/safety_reflex.h"
#include "control/wall_centring.h"
#include "core/start_homing.h"
#include "mission/mission_params.h"
#include "nav/navigator.h"
#include "slam/slam2d.h"

namespace adit {

struct CoreParams {
  VehicleParams vehicle;
  SupervisorParams supervisor;
  ReflexParams reflex;
  GapFollowerParams gap_follower;
  RouteParams route;
  HomingParams homing;
  WallCentringParams wall_centring;
  nav::NavigatorParams nav;
  CommandLimitsParams limits;
  // 2-D SLAM inside Step. Off by default for now: control still steers by odometry, and
  // matching every scan costs ~0.2 ms, which the closed-loop speed goals cannot yet afford
  // (docs/slam2d.md). On, the pose estimate and loop closures go into the trace.
  bool slam_enabled = false;
  slam::Slam2dParams slam;
  // With no odometry sensor in the table, integrate the core's own commands as odometry
  // (core/command_odometry.h). Off by default: on a replayed log the commands move nothing.
  bool command_odometry = false;

  template <class V>
  void VisitFields(V& v) {
    v.Field("slam_enabled", slam_enabled, "", "run 2-D SLAM on the horizontal laser; poses and loop closures go into the trace");
    v.Field("command_odometry", command_odometry, "", "no odometry sensor: integrate the core's own commands as odometry (closed loop only)");
    v.Group("vehicle", vehicle, "the vehicle's shape and limits (Groundhog defaults)");
    v.Group("supervisor", supervisor, "mission supervisor: gas, watchdogs, budget, scans (docs/state-chart.md)");
    v.Group("reflex", reflex, "safety reflex: the stopping envelope's margins");
    v.Group("gap_follower", gap_follower, "explore without the planner (no tilt laser, no pose, nav off): widest free gap");
    v.Group("route", route, "retract behaviour: reverse along the breadcrumbs of the way in");
    v.Group("homing", homing, "retract: near the start, match the scans to the start's own (odometry drifts along the drift)");
    v.Group("wall_centring", wall_centring, "retract: keep to the middle between the side walls (odometry drifts)");
    v.Group("nav", nav, "explore with the planner: sweep -> terrain -> C-space -> A* -> PD follower (docs/navigation.md)");
    v.Group("limits", limits, "command limits applied last: speed ramp");
    v.Group("slam", slam, "2-D SLAM: scan matching, local maps, pose graph, loop closure (docs/slam2d.md)");
  }
  // Every group's IsValid; `why` names the group.
  bool IsValid(std::string* why) const;
};

// Reads a YAML params text over the defaults; the result is validated. `name` names the
// file in messages ("FILE:LINE: ...", "FILE: invalid: ...").
Outcome<CoreParams> ParseCoreParams(const std::string& yaml_text, const std::string& name);

}  // namespace adit
