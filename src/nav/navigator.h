// One plan cycle of the explore behaviour: the latest stationary sweep (and the one before)
// -> terrain map centred on the vehicle -> C-space -> A* to a goal ahead along the corridor
// (docs/navigation.md, "In the loop").
//   1. The terrain map (terrain/terrain_map.h) is centred on the vehicle, its corner snapped
//      to the cell grid, over the points of this sweep and of the previous one. The previous
//      sweep sees what this one cannot: the floor under the vehicle and the blind band
//      between the bumper and the first floor return of the steepest tilt line (0.9 m
//      ahead of a laser 0.9 m up at 45 deg). Its points count only in cells this sweep has
//      none in: odometry's heading drift between the two would smear every wall both see.
//   2. Cells under the vehicle's footprint at its pose that are still unknown become
//      traversable at cost 0: the vehicle stands on them. On the first sweep of a mission
//      (no previous one) the planned footprint of step 3 (with its stand-off at both ends)
//      and the blind band, first_sweep_blind_m ahead of it, are treated the same way -- the
//      operator starts the vehicle on clear ground, and the safety reflex still watches it.
//      Untraversable cells stay so.
//   3. The goal is moved across the corridor to the middle of the traversable span through
//      it (centre_goal): the corridor line follows the vehicle's own positions, so without
//      this an offset never shrinks and odometry drift walks the vehicle into a wall.
//      Then, on the C-space, to the middle of the cheapest lanes across the corridor
//      (nav/cheapest_lane.h): A* reaches the goal disc, it does not choose where across the
//      drift to drive (between the rails of `rails`, the middle is the worst lane).
//      The footprint planned with is the vehicle's, length_margin_m longer at each end: the
//      vehicle stops that far short of what blocks it. If the start itself is in collision
//      with that footprint (tracking error, a turn near a corner) the plan is made again with
//      the vehicle's own footprint: the reduced margin; and if the vehicle's own footprint
//      is "in collision" where it stands unharmed, from a start up to start_tolerance_m
//      beside it (the map and the pose disagree by a cell or two). If all of these fail
//      where the laser measures a narrow passage (request.narrow_width_m) at least
//      2 * squeeze_m wider than the vehicle, once more with the footprint squeeze_m narrower
//      a side: each wall of a 1.5 m passage comes out a cell thick or two in the terrain map
//      (the overlapping regions of step 2 of terrain_map.h, and a wall 1 cm from a cell edge
//      spilling over it with the laser's noise), which is all of a 1.2 m vehicle's 0.15 m a
//      side (narrow_passage seed 66, stopped centred inside the narrows, "start in
//      collision"). There the walls seen now steer to the centimetre, and the plan still
//      checks the floor, the roof and what stands in the way. C-space (plan/cspace.h) and A* (plan/astar.h) from the vehicle's pose to the point
//      goal_ahead_m ahead along the corridor direction (nav/corridor_direction.h; the
//      vehicle's heading when there is no estimate). A* grows the goal region on failure.
//      The path is smoothed (nav/path_smoothing.h) so the follower does not copy the
//      lattice's heading-bin wiggle.
//   5. The grid is laid along grid_yaw_rad (rotated about the vehicle), in practice the drift's
//      direction: heading bin 0 then runs along the walls. With the odometry frame's axes a
//      drift 0.02 rad off an axis (odometry's heading drift) crosses a cell row every 5 m,
//      and in a 1.5 m passage, where only the heading bin along the walls fits a 1.2 m
//      vehicle, no lattice path stayed inside the free band (narrow_passage seeds 2-3).
//   6. The retract plans with the same steps, backwards (PlanRequest::reversing): the goal
//      the breadcrumb goal_ahead_m back along the recorded route (PlanRequest::goal_odom: the
//      lane explore chose on the way in, where it was driven; the sweeps and the breadcrumbs
//      share the way in's odometry), a goal state facing the way the vehicle faces (it never turns round: A*'s lattice moves backwards as well as forwards), over
//      the sweeps kept from the way in, with retract_length_margin_m of stand-off.
//   4. A result says why it failed: the sweep is unusable (no points, NaN, none in the
//      map), the vehicle's start is in collision, no goal cell is reachable, the budget is
//      spent, or the only paths cost too much. Any failure means "blocked".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/pose2.h"
#include "base/vehicle.h"
#include "nav/cheapest_lane.h"
#include "nav/corridor_direction.h"
#include "nav/path_follower.h"
#include "plan/astar.h"
#include "plan/footprint_kernel.h"
#include "terrain/terrain_map.h"

namespace adit::nav {

// A*'s defaults, but a goal state must face along the corridor, within one heading bin (astar.h
// step 3): a path that ends 20-40 deg off leaves the next plan starting across the drift.
inline plan::AStarParams ExploreAStarParams() {
  plan::AStarParams params;
  params.goal_heading_tolerance_rad = 0.2;  // one heading bin (11.25 deg) each way
  return params;
}

struct NavigatorParams {
  bool enabled = true;               // with a tilt laser in the sensor table; else the gap follower
  double goal_ahead_m = 5.0;         // the default: one scan interval ahead
  double first_sweep_blind_m = 0.5;  // step 2: beyond the stand-off; the default mount's band ends 0.8 m past the bumper
  double start_tolerance_m = 0.2;     // step 3: a start "in collision" may shift this far across
  double squeeze_m = 0.1;            // step 3: between walls the laser measures, the footprint this much narrower a side
  double centre_reach_m = 3.0;       // step 3: free farther than this on a side: a junction, no centring
  bool centre_goal = true;           // step 3: goal to the middle of the free span across the corridor
  std::int64_t smooth_half_window = 2;  // step 3: moving average of +-2 path points (nav/path_smoothing.h)
  double length_margin_m = 1.0;      // planned footprint = vehicle + this at each end: a stand-off
                                     // from what blocks the way (no lateral margin: a 1.5 m
                                     // passage leaves a 1.2 m vehicle 0.15 m a side)
  // Step 6, the retract (core/core.h): plans backwards over the sweeps kept, with a smaller
  // stand-off (the "reduced safety margin": the way was driven, and the vehicle
  // must be able to back out of the place explore stopped short of).
  std::int64_t retract_plans = 2;       // stretches of goal_ahead_m planned at the retract's start; 0: route only
  double retract_length_margin_m = 0.3; // the retract's stand-off at each end
  LaneParams lane;                   // step 3: the goal moves to the cheapest lane across (nav/cheapest_lane.h)
  terrain::TerrainParams terrain;    // origin_*: overwritten, the map is centred on the vehicle
  plan::FootprintParams footprint;
  plan::AStarParams astar = ExploreAStarParams();
  CorridorParams corridor;
  PathFollowerParams follower;

  template <class V>
  void VisitFields(V& v) {
    v.Field("enabled", enabled, "", "plan on tilt sweeps (needs a tilt laser); off: the widest-gap follower explores");
    v.Field("goal_ahead_m", goal_ahead_m, "m", "each plan's goal lies this far ahead along the corridor");
    v.Field("start_tolerance_m", start_tolerance_m, "m", "a start in collision may be shifted this far across the heading (map and pose disagree)");
    v.Field("squeeze_m", squeeze_m, "m", "a failed plan in a narrow passage the laser measures is made again with the footprint this much narrower at each side (0: off)");
    v.Field("centre_reach_m", centre_reach_m, "m", "centring looks this far each side; farther free space is a junction (no centring)");
    v.Field("centre_goal", centre_goal, "", "move the goal across the corridor to the middle of the traversable span");
    v.Field("smooth_half_window", smooth_half_window, "", "the path is smoothed over +-this many points before it is followed (0: off)");
    v.Field("length_margin_m", length_margin_m, "m", "the planned footprint is this much longer at each end: stand-off from obstacles");
    v.Field("retract_plans", retract_plans, "", "retract: stretches planned backwards over the kept sweeps before the recorded route alone leads (0: none)");
    v.Field("retract_length_margin_m", retract_length_margin_m, "m", "retract: the planned footprint's stand-off at each end (reduced from length_margin_m)");
    v.Field("first_sweep_blind_m", first_sweep_blind_m, "m", "first sweep only: unseen floor this far ahead of the bumper is taken as clear");
    v.Group("lane", lane, "the goal's lane across the corridor, chosen by the C-space's price");
    v.Group("terrain", terrain, "2.5-D terrain map of a sweep (origin is set per plan)");
    v.Group("footprint", footprint, "oriented footprint kernels of the C-space");
    v.Group("astar", astar, "A* over the C-space, with the growing goal region");
    v.Group("corridor", corridor, "corridor direction estimator");
    v.Group("follower", follower, "PD path follower");
  }
  bool IsValid(std::string* why) const;
};

struct PlanRequest {
  const std::vector<terrain::Point3>* sweep = nullptr;           // this sweep, odometry frame
  const std::vector<terrain::Point3>* previous_sweep = nullptr;  // the one before, or null
  Pose2 T_odom_base;
  double corridor_yaw_rad = 0.0;  // step 3's direction
  // Step 5: the direction the plan's grid is laid along (its x axis), odometry frame;
  // nullopt: the odometry frame's own axes.
  std::optional<double> grid_yaw_rad;
  // Step 3's squeeze: the width of a narrow passage the horizontal laser measures beside the
  // vehicle or just ahead of it (control/wall_centring.h steps 5-6: there the walls steer);
  // nullopt: none.
  std::optional<double> narrow_width_m;
  // Step 6: sweeps older than previous_sweep, newest first; each fills only cells the newer
  // ones left without points (as previous_sweep does for sweep).
  std::vector<const std::vector<terrain::Point3>*> older_sweeps;
  // Step 6: the vehicle backs along corridor_yaw_rad, facing the other way: the goal lies
  // goal_ahead_m along corridor_yaw_rad and a goal state faces corridor_yaw_rad + pi. The
  // first-sweep rule of step 2 never applies (the ground was driven).
  bool reversing = false;
  // Step 6: the goal itself (odometry frame), kept where it is -- neither centred across the
  // corridor nor moved to the cheapest lane; nullopt: goal_ahead_m along corridor_yaw_rad.
  std::optional<Point2> goal_odom;
};

struct NavPlan {
  bool ok = false;
  std::string why;                // a sentence naming the failure, empty when ok
  std::vector<Point2> path;       // odometry frame, start first
  Point2 goal;
  double cost = 0.0;
  double length_m = 0.0;
  std::int64_t expansions = 0;
  std::int64_t searches = 0;
  double goal_radius_m = 0.0;
  double length_margin_m = 0.0;     // the stand-off planned with (0 after step 3's retry)
  double start_offset_m = 0.0;      // across the heading, left positive (step 3's shifted start)
  double squeeze_m = 0.0;           // the footprint this much narrower a side (step 3's squeeze)
  plan::PlanFailure failure = plan::PlanFailure::kNone;  // A*'s, when it was A* that failed
  std::int64_t points = 0;          // sweep points used
  std::int64_t cells_unknown = 0;   // of the terrain map, after step 2
  std::int64_t cells_untraversable = 0;
};

// Steps 1-4. `workspace` may be null.
NavPlan PlanAhead(const PlanRequest& request, const NavigatorParams& params, const VehicleParams& vehicle,
                  plan::AStarWorkspace* workspace);

}  // namespace adit::nav
