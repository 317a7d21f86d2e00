#include "nav/navigator.h"
#include "nav/path_smoothing.h"

#include <cmath>

#include "base/reason_text.h"
#include "plan/cspace.h"

namespace adit::nav {
namespace {

// True when cell centre (x, y) lies in the rectangle ahead_m_min..ahead_m_max along the
// vehicle's x and within half_width_m of its centre line.
bool InBox(const Pose2& T_odom_base, double x_m, double y_m, double ahead_m_min, double ahead_m_max,
           double half_width_m) {
  const double dx = x_m - T_odom_base.x_m, dy = y_m - T_odom_base.y_m;
  const double c = std::cos(T_odom_base.yaw_rad), s = std::sin(T_odom_base.yaw_rad);
  const double along = c * dx + s * dy, across = -s * dx + c * dy;
  return along >= ahead_m_min && along <= ahead_m_max && std::abs(across) <= half_width_m;
}

// Step 2: unknown cells the vehicle stands on. On the first sweep also the blind band and
// the stand-off behind (nothing earlier saw them), over the planned (longer) footprint.
void MarkKnownUnderVehicle(const Pose2& T_odom_base, bool first_sweep, const NavigatorParams& params,
                           const VehicleParams& real_vehicle, const VehicleParams& planned_vehicle,
                           terrain::TerrainMap* map) {
  // A* checks its start at the centre of the vehicle's cell and the nearest of the kernel
  // headings (plan/astar.cc), not at the pose: cells under either footprint, with one cell of
  // margin for the kernels' rasterisation, are marked. With the exact outline only, a vehicle
  // 0.06 rad off a heading bin whose floor behind was never seen (stopped 2 m after a sweep by
  // a laser dropout) had its rear corners "in collision" (laser_dropout seed 15).
  const double margin_m = map->cells.cell_m();
  const double bin_rad = 2.0 * M_PI / static_cast<double>(params.footprint.headings);
  int start_ix = 0, start_iy = 0;
  map->cells.CellOf(T_odom_base.x_m, T_odom_base.y_m, &start_ix, &start_iy);
  const Pose2 T_odom_start{map->cells.CenterX(start_ix), map->cells.CenterY(start_iy),
                           std::round(WrapAngle(T_odom_base.yaw_rad) / bin_rad) * bin_rad};
  const VehicleParams& vehicle = first_sweep ? planned_vehicle : real_vehicle;
  const double half_length_m = 0.5 * vehicle.length_m + margin_m, half_width_m = 0.5 * vehicle.width_m + margin_m;
  const double ahead_m_max = first_sweep ? half_length_m + params.first_sweep_blind_m : half_length_m;
  const double reach_m = std::hypot(ahead_m_max, half_width_m) + margin_m;  // the start box's centre is a cell off
  terrain::Grid2<terrain::TerrainCell>& cells = map->cells;
  int ix0 = 0, iy0 = 0, ix1 = 0, iy1 = 0;
  // Clamp the search window to the grid (the vehicle is at its centre, so it is inside).
  cells.CellOf(T_odom_base.x_m - reach_m, T_odom_base.y_m - reach_m, &ix0, &iy0);
  cells.CellOf(T_odom_base.x_m + reach_m, T_odom_base.y_m + reach_m, &ix1, &iy1);
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      terrain::TerrainCell& cell = cells.At(ix, iy);
      if (cell.state != terrain::CellState::kUnknown) continue;
      const double x_m = cells.CenterX(ix), y_m = cells.CenterY(iy);
      if (!InBox(T_odom_base, x_m, y_m, -half_length_m, ahead_m_max, half_width_m) &&
          !InBox(T_odom_start, x_m, y_m, -half_length_m, ahead_m_max, half_width_m)) {
        continue;
      }
      cell.state = terrain::CellState::kTraversable;
      cell.cost = 0;
      --map->cells_unknown;
      ++map->cells_traversable;
    }
  }
}

// Step 1's merge: this sweep's points, and the previous sweep's only in cells this one did not
// measure (under and just ahead of the vehicle, shadows). Odometry turns by up to ~0.01 rad
// between two sweeps 5 m apart, which moves the previous sweep's walls 5-10 cm sideways at
// the range where both see them: merged everywhere, a wall would smear into the next cell,
// and in a 1.5 m passage with one free cell a side that is the difference between a path and
// none (narrow_passage).
std::vector<terrain::Point3> MergeSweeps(const std::vector<terrain::Point3>& sweep,
                                         const std::vector<terrain::Point3>* previous_sweep,
                                         const terrain::TerrainParams& terrain_params) {
  std::vector<terrain::Point3> points = sweep;
  if (previous_sweep == nullptr) return points;
  const double cell_m = terrain_params.cell_m;
  const int width = static_cast<int>(std::lround(terrain_params.size_x_m / cell_m));
  const int height = static_cast<int>(std::lround(terrain_params.size_y_m / cell_m));
  terrain::Grid2<char> seen(width, height, cell_m, terrain_params.origin_x_m, terrain_params.origin_y_m, 0);
  int ix = 0, iy = 0;
  for (const terrain::Point3& p : sweep) {
    if (seen.CellOf(p.x_m, p.y_m, &ix, &iy)) seen.At(ix, iy) = 1;
  }
  for (const terrain::Point3& p : *previous_sweep) {
    if (seen.CellOf(p.x_m, p.y_m, &ix, &iy) && seen.At(ix, iy) == 0) points.push_back(p);
  }
  return points;
}

bool Traversable(const terrain::TerrainMap& map, double x_m, double y_m) {
  int ix = 0, iy = 0;
  return map.cells.CellOf(x_m, y_m, &ix, &iy) && map.cells.At(ix, iy).state == terrain::CellState::kTraversable;
}

// Step 3's centring: the goal moved across the corridor to the middle of the traversable
// span through it (walked in quarter cells, up to half the map). Without it the vehicle keeps
// whatever offset it has -- the corridor line is fitted to its own positions -- and odometry
// drift carries it, plan by plan, toward a wall. A goal on a blocked or unknown cell stays,
// and so does one where either side stays free for reach_m: that is a junction or a room,
// and its middle may lie in a cross-cut (Mathies at 200 m).
Point2 CentreAcross(const terrain::TerrainMap& map, const Point2& goal, double corridor_yaw_rad, double reach_m) {
  if (!Traversable(map, goal.x_m, goal.y_m)) return goal;
  const double px = -std::sin(corridor_yaw_rad), py = std::cos(corridor_yaw_rad);  // to the left
  const double step_m = 0.25 * map.cells.cell_m();
  auto free_until = [&](double sign) {
    double d = 0.0;
    while (d + step_m <= reach_m && Traversable(map, goal.x_m + sign * (d + step_m) * px, goal.y_m + sign * (d + step_m) * py)) {
      d += step_m;
    }
    return d;
  };
  const double left_m = free_until(1.0), right_m = free_until(-1.0);
  if (left_m + step_m > reach_m || right_m + step_m > reach_m) return goal;
  const double shift_m = 0.5 * (left_m - right_m);
  return Point2{goal.x_m + shift_m * px, goal.y_m + shift_m * py};
}

NavPlan Fail(NavPlan plan, std::string why) {
  plan.ok = false;
  plan.why = std::move(why);
  return plan;
}

}  // namespace

bool NavigatorParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  std::string sub;
  if (!(goal_ahead_m > 0.0 && goal_ahead_m < 0.5 * std::min(terrain.size_x_m, terrain.size_y_m))) {
    return fail("goal_ahead_m must be > 0 and inside the terrain map (< half its size)");
  }
  if (!(centre_reach_m > 0.0 && centre_reach_m <= 10.0)) return fail("centre_reach_m must be in (0, 10]");
  if (!(start_tolerance_m >= 0.0 && start_tolerance_m <= 1.0)) return fail("start_tolerance_m must be in [0, 1]");
  if (!(squeeze_m >= 0.0 && squeeze_m <= 0.3)) return fail("squeeze_m must be in [0, 0.3]");
  if (!(smooth_half_window >= 0 && smooth_half_window <= 10)) return fail("smooth_half_window must be in [0, 10]");
  if (!(length_margin_m >= 0.0 && length_margin_m <= 5.0)) return fail("length_margin_m must be in [0, 5]");
  if (!(retract_plans >= 0 && retract_plans <= 100)) return fail("retract_plans must be in [0, 100]");
  if (!(retract_length_margin_m >= 0.0 && retract_length_margin_m <= length_margin_m)) {
    return fail("retract_length_margin_m must be in [0, length_margin_m]");
  }
  if (!(first_sweep_blind_m >= 0.0 && std::isfinite(first_sweep_blind_m))) return fail("first_sweep_blind_m must be >= 0");
  if (!lane.IsValid(&sub)) return fail("lane: " + sub);
  if (!terrain.IsValid(&sub)) return fail("terrain: " + sub);
  if (!footprint.IsValid(&sub)) return fail("footprint: " + sub);
  if (!astar.IsValid(&sub)) return fail("astar: " + sub);
  if (!corridor.IsValid(&sub)) return fail("corridor: " + sub);
  if (!follower.IsValid(&sub)) return fail("follower: " + sub);
  return true;
}

namespace {
// One plan with the footprint `length_margin_m` longer at each end.
NavPlan PlanWithMargin(const PlanRequest& request, const NavigatorParams& params, const VehicleParams& real_vehicle,
                       double length_margin_m, plan::AStarWorkspace* workspace, double squeeze_m = 0.0);

}  // namespace

namespace {

// Steps 1-4 in the request's own frame (its grid along that frame's axes).
NavPlan PlanAheadOnAxes(const PlanRequest& request, const NavigatorParams& params, const VehicleParams& real_vehicle,
                        plan::AStarWorkspace* workspace) {
  NavPlan plan = PlanWithMargin(request, params, real_vehicle, params.length_margin_m, workspace);
  // Step 3's retry: tracking error or a turn left the stand-off touching something while the
  // vehicle itself is clear. Plan with its own footprint (the reduced margin) rather than
  // call a clear vehicle blocked; the stand-off still shapes every plan that can have it.
  if (!plan.ok && plan.failure == plan::PlanFailure::kStartInCollision && params.length_margin_m > 0.0) {
    NavPlan reduced = PlanWithMargin(request, params, real_vehicle, 0.0, workspace);
    reduced.expansions += plan.expansions;
    reduced.searches += plan.searches;
    plan = std::move(reduced);
  }
  // Still "in collision" where the vehicle stands unharmed: the map and the pose disagree by
  // a cell or two (odometry, 0.1 m cells) -- in a 1.5 m passage that is all the slack there
  // is. Plan from the nearest start beside it, up to start_tolerance_m across the heading;
  // the path's first point is the vehicle itself, so the follower steers onto the plan.
  const double step_m = params.terrain.cell_m;
  for (double offset_m = step_m; !plan.ok && plan.failure == plan::PlanFailure::kStartInCollision &&
                                 offset_m <= params.start_tolerance_m + 1e-9;
       offset_m += step_m) {
    for (double sign : {1.0, -1.0}) {
      PlanRequest shifted = request;
      shifted.T_odom_base.x_m -= sign * offset_m * std::sin(request.T_odom_base.yaw_rad);
      shifted.T_odom_base.y_m += sign * offset_m * std::cos(request.T_odom_base.yaw_rad);
      NavPlan beside = PlanWithMargin(shifted, params, real_vehicle, 0.0, workspace);
      beside.expansions += plan.expansions;
      beside.searches += plan.searches;
      if (beside.ok) {
        beside.path.insert(beside.path.begin(), Point2{request.T_odom_base.x_m, request.T_odom_base.y_m});
        beside.start_offset_m = sign * offset_m;
        plan = std::move(beside);
        break;
      }
    }
  }
  // The squeeze, last: only where the laser measures a passage the narrower footprint is
  // for, and only when nothing with the whole footprint works.
  const bool fits = request.narrow_width_m && params.squeeze_m > 0.0 &&
                    *request.narrow_width_m >= real_vehicle.width_m + 2.0 * params.squeeze_m;
  if (!plan.ok && fits && plan.failure != plan::PlanFailure::kNone) {
    NavPlan squeezed = PlanWithMargin(request, params, real_vehicle, 0.0, workspace, params.squeeze_m);
    squeezed.expansions += plan.expansions;
    squeezed.searches += plan.searches;
    if (squeezed.ok) plan = std::move(squeezed);
  }
  return plan;
}

// Step 5: a rotation by -yaw about `pivot` takes odometry coordinates to the grid's.
struct GridFrame {
  double yaw_rad = 0.0;
  Point2 pivot;
  Point2 ToGrid(double x_m, double y_m) const { return Rotate(x_m - pivot.x_m, y_m - pivot.y_m, -yaw_rad, pivot); }
  Point2 ToOdom(const Point2& p) const { return Rotate(p.x_m - pivot.x_m, p.y_m - pivot.y_m, yaw_rad, pivot); }
  static Point2 Rotate(double dx_m, double dy_m, double yaw_rad, const Point2& pivot) {
    const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
    return Point2{pivot.x_m + c * dx_m - s * dy_m, pivot.y_m + s * dx_m + c * dy_m};
  }
  std::vector<terrain::Point3> ToGrid(const std::vector<terrain::Point3>& points) const {
    std::vector<terrain::Point3> out;
    out.reserve(points.size());
    for (const terrain::Point3& p : points) {
      const Point2 q = ToGrid(p.x_m, p.y_m);
      out.push_back(terrain::Point3{q.x_m, q.y_m, p.z_m});
    }
    return out;
  }
};

}  // namespace

NavPlan PlanAhead(const PlanRequest& request, const NavigatorParams& params, const VehicleParams& real_vehicle,
                  plan::AStarWorkspace* workspace) {
  if (!request.grid_yaw_rad || !std::isfinite(*request.grid_yaw_rad) || request.sweep == nullptr) {
    return PlanAheadOnAxes(request, params, real_vehicle, workspace);
  }
  const GridFrame frame{*request.grid_yaw_rad, Point2{request.T_odom_base.x_m, request.T_odom_base.y_m}};
  const std::vector<terrain::Point3> sweep = frame.ToGrid(*request.sweep);
  std::vector<terrain::Point3> previous;
  if (request.previous_sweep != nullptr) previous = frame.ToGrid(*request.previous_sweep);
  std::vector<std::vector<terrain::Point3>> older;
  older.reserve(request.older_sweeps.size());
  for (const std::vector<terrain::Point3>* points : request.older_sweeps) older.push_back(frame.ToGrid(*points));
  PlanRequest rotated = request;
  rotated.sweep = &sweep;
  rotated.previous_sweep = request.previous_sweep != nullptr ? &previous : nullptr;
  rotated.older_sweeps.clear();
  for (const std::vector<terrain::Point3>& points : older) rotated.older_sweeps.push_back(&points);
  rotated.T_odom_base.yaw_rad = request.T_odom_base.yaw_rad - frame.yaw_rad;  // position: the pivot
  rotated.corridor_yaw_rad = request.corridor_yaw_rad - frame.yaw_rad;
  if (request.goal_odom) rotated.goal_odom = frame.ToGrid(request.goal_odom->x_m, request.goal_odom->y_m);
  rotated.grid_yaw_rad.reset();
  NavPlan plan = PlanAheadOnAxes(rotated, params, real_vehicle, workspace);
  for (Point2& p : plan.path) p = frame.ToOdom(p);
  plan.goal = frame.ToOdom(plan.goal);
  return plan;
}

namespace {

NavPlan PlanWithMargin(const PlanRequest& request, const NavigatorParams& params, const VehicleParams& real_vehicle,
                       double length_margin_m, plan::AStarWorkspace* workspace, double squeeze_m) {
  NavPlan plan;
  plan.length_margin_m = length_margin_m;
  plan.squeeze_m = squeeze_m;
  VehicleParams vehicle = real_vehicle;  // step 3's footprint; the terrain keeps the real height
  vehicle.length_m += 2.0 * length_margin_m;
  vehicle.width_m -= 2.0 * squeeze_m;
  const Pose2& pose = request.T_odom_base;
  plan.goal = request.goal_odom.value_or(Point2{pose.x_m + params.goal_ahead_m * std::cos(request.corridor_yaw_rad),
                                                pose.y_m + params.goal_ahead_m * std::sin(request.corridor_yaw_rad)});

  // 1. Centre the map on the vehicle, corner on the cell grid (so cells of successive maps
  //    line up and a point never changes cell between plans).
  terrain::TerrainParams terrain_params = params.terrain;
  const double cell_m = terrain_params.cell_m;
  terrain_params.origin_x_m = std::floor((pose.x_m - 0.5 * terrain_params.size_x_m) / cell_m) * cell_m;
  terrain_params.origin_y_m = std::floor((pose.y_m - 0.5 * terrain_params.size_y_m) / cell_m) * cell_m;
  std::vector<terrain::Point3> points = MergeSweeps(*request.sweep, request.previous_sweep, terrain_params);
  for (const std::vector<terrain::Point3>* older : request.older_sweeps) {
    points = MergeSweeps(points, older, terrain_params);  // step 6: cells still without points
  }
  if (request.sweep->empty()) return Fail(plan, "the sweep has no points");
  Outcome<terrain::TerrainMap> map = terrain::BuildTerrainMap(points, terrain_params, real_vehicle);
  if (!map.ok()) return Fail(plan, "the sweep is unusable: " + map.error().message);
  plan.points = map.value().points_used;

  // 2. What the vehicle stands on.
  MarkKnownUnderVehicle(pose, request.previous_sweep == nullptr && !request.reversing, params, real_vehicle, vehicle, &map.value());
  plan.cells_unknown = map.value().cells_unknown;
  plan.cells_untraversable = map.value().cells_untraversable;

  // 3. Centre the goal across the corridor, then C-space and A*.
  if (params.centre_goal && !request.goal_odom) {
    plan.goal = CentreAcross(map.value(), plan.goal, request.corridor_yaw_rad, params.centre_reach_m);
  }
  Outcome<plan::CSpace> cspace = plan::BuildCSpace(terrain::CostGrid(map.value()), params.footprint, vehicle);
  if (!cspace.ok()) return Fail(plan, "C-space: " + cspace.error().message);
  if (!request.goal_odom) {
    plan.goal = CheapestLane(cspace.value(), params.astar, plan.goal, Point2{pose.x_m, pose.y_m},
                             request.corridor_yaw_rad, params.lane);
  }
  const double goal_yaw_rad = request.reversing ? WrapAngle(request.corridor_yaw_rad + M_PI) : request.corridor_yaw_rad;
  const plan::PlanResult result = plan::PlanPath(cspace.value(), pose, plan.goal, params.astar, workspace, goal_yaw_rad);
  plan.expansions = result.expansions;
  plan.searches = result.searches;
  plan.goal_radius_m = result.goal_radius_m;
  plan.cost = result.cost;
  plan.failure = result.failure;
  if (!result.ok) return Fail(plan, std::string(plan::PlanFailureName(result.failure)) + ": " + result.why);

  // The path from the vehicle's own position (A* starts at its cell's centre).
  plan.path.push_back(Point2{pose.x_m, pose.y_m});
  for (std::size_t i = 1; i < result.path.size(); ++i) {
    const Point2 next{result.path[i].x_m, result.path[i].y_m};
    plan.length_m += std::hypot(next.x_m - plan.path.back().x_m, next.y_m - plan.path.back().y_m);
    plan.path.push_back(next);
  }
  if (plan.path.size() < 2) return Fail(plan, "the path has no move: the goal region holds the start");
  plan.path = SmoothPath(plan.path, static_cast<int>(params.smooth_half_window));
  plan.ok = true;
  return plan;
}

}  // namespace
}  // namespace adit::nav
