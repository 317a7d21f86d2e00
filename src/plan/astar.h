// A* over the (x, y, theta) lattice of a C-space (P. E. Hart, N. J. Nilsson, B. Raphael, "A
// formal basis for the heuristic determination of minimum cost paths", 1968), with the goal
// region grown on failure as on Groundhog (D. Ferguson et al., NIPS 2003, sec. 3).
//   1. Moves from heading k (LatticeMoves): forward and backward (the vehicle drives either
//      way) by step_m along yaw_k, and the same along yaw_k +- half a bin ending at heading
//      k +- 1 (a turn of one bin per step: curvature (2 pi / K) / step_m, 0.65 1/m at the
//      defaults, below Groundhog's 0.8). Offsets are rounded to cells; a move's length is its
//      rounded offset's Euclidean length.
//   2. A move is allowed when its end state is not in collision (C-space finite); its cost is
//      length_m * (1 + cost_weight * cost / cost_norm
//                    + clearance_weight * max(0, 1 - clearance / clearance_m)),
//      clearance being the end state's distance to collision at its heading (plan/cspace.h
//      step 5): a path pays for running within clearance_m of a wall, so it keeps to the
//      middle where there is room and lines up before a narrow mouth. Only end states are checked: a move
//      (0.3 m) is far shorter than the footprint (2 m), so consecutive footprints overlap.
//   3. Goal: a cell whose centre is within goal_radius_m of the goal point, at a heading
//      within goal_heading_tolerance_rad of the goal yaw (pi, the default: any heading;
//      explore asks for the corridor's direction, so a plan cannot end by turning the
//      vehicle sideways just to fit its centre into the goal disc before an obstacle).
//      Heuristic: a relaxed cost-to-go per cell, by a Dijkstra backward from the goal disc
//      over the plane: the lattice's offsets of every heading, entering a cell at the
//      smallest of its states' step 2 factors (over all headings, collision states left
//      out), a hair below (1e-9 relative and absolute, for round-off). Every lattice move
//      projects onto one of its edges at no more than its own cost, so h is admissible and
//      consistent; it counts the walls, the rail and the clearance the plain straight-line
//      distance ignored (45.8 k -> 1.7 k expansions on the plan benchmark, the same cost).
//      A cell the relaxation cannot connect to the goal (infinite h) is never opened: no
//      state there reaches the goal either.
//   4. Open set ordered by (f, h, state index), lazy deletion, at most expansions_max
//      expansions per search: a budget, never a clock.
//   5. If no path costs less than cost_ratio_max * |start - goal| (at least one step), grow
//      the goal radius by goal_growth_m up to goal_radius_m_max and search again.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/pose2.h"
#include "plan/cspace.h"

namespace adit::plan {

struct AStarParams {
  double step_m = 0.3;                  // step 1: 3 cells, turns of 11.25 deg per step stay under 0.8 1/m
  double cost_weight = 4.0;             // step 2: a footprint at full cost costs 5x a flat metre
  double clearance_m = 0.8;             // step 2: closer to collision than this costs extra
  double clearance_weight = 1.5;        // step 2: at the collision edge a metre costs 2.5x
  std::int64_t expansions_max = 400'000;  // step 4: per search; the 20 x 20 m, 32-heading lattice has 1.28 M states
  double goal_radius_m = 0.5;           // step 3: first goal region
  double goal_growth_m = 0.5;           // step 5
  double goal_radius_m_max = 3.0;       // step 5: beyond this the corridor is called unnavigable
  double cost_ratio_max = 3.0;          // step 5: a path may cost this many times the straight distance
  double goal_heading_tolerance_rad = 3.14159265358979323846;  // step 3: pi accepts any heading

  template <class V>
  void VisitFields(V& v) {
    v.Field("step_m", step_m, "m", "lattice move length");
    v.Field("cost_weight", cost_weight, "", "extra cost per metre of a footprint at full cost");
    v.Field("clearance_m", clearance_m, "m", "distance to collision below which a state costs extra");
    v.Field("clearance_weight", clearance_weight, "", "extra cost per metre at the collision edge");
    v.Field("expansions_max", expansions_max, "", "expansion budget of one search");
    v.Field("goal_radius_m", goal_radius_m, "m", "first goal region radius");
    v.Field("goal_growth_m", goal_growth_m, "m", "goal radius growth after a failed search");
    v.Field("goal_radius_m_max", goal_radius_m_max, "m", "largest goal radius tried");
    v.Field("cost_ratio_max", cost_ratio_max, "", "acceptable path cost over the straight distance");
    v.Field("goal_heading_tolerance_rad", goal_heading_tolerance_rad, "rad", "goal states' heading within this of the goal yaw (pi: any)");
  }
  bool IsValid(std::string* why) const;
};

struct LatticeMove {
  int dx = 0;
  int dy = 0;
  int dk = 0;  // heading change: -1, 0, +1
  double length_m = 0.0;
};

// The moves of heading k of K (step 1), in a fixed order.
std::vector<LatticeMove> LatticeMoves(std::int64_t heading, std::int64_t headings, double step_m, double cell_m);

// Step 2's cost of `move` ending at state (ix, iy, heading), which must not be in collision.
double MoveCost(const CSpace& cs, const AStarParams& params, const LatticeMove& move, std::int64_t heading, int ix,
                int iy);

enum class PlanFailure {
  kNone,
  kInvalidParams,
  kStartOutsideMap,
  kStartInCollision,
  kNoGoalReachable,    // every search emptied its open set: the corridor is unnavigable
  kBudgetSpent,        // no search found a path and at least one ran out of expansions
  kCostAboveThreshold, // paths exist but all cost more than the threshold (the cheapest is returned)
};
const char* PlanFailureName(PlanFailure failure);

struct PathState {
  int ix = 0;
  int iy = 0;
  std::int64_t heading = 0;
  double x_m = 0.0;  // cell centre, map frame
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct PlanResult {
  bool ok = false;
  PlanFailure failure = PlanFailure::kNone;
  std::string why;                  // a sentence naming the failure, empty when ok
  std::vector<PathState> path;      // start to goal
  double cost = 0.0;
  std::int64_t expansions = 0;      // over all searches
  std::int64_t searches = 0;
  double goal_radius_m = 0.0;       // the radius of the search that gave the path
};

// An entry of the open set (step 4).
struct OpenEntry {
  double f = 0.0;
  double h = 0.0;
  std::uint32_t index = 0;
};

// Scratch memory of the searches, kept by a caller that plans again and again so that a
// cycle neither allocates nor clears per-state arrays (on this machine's VM, page faults of
// fresh 20 MB arrays cost more than the search). A state's entries are valid only when its
// stamp belongs to the search's generation, so a new search starts by bumping the generation.
// It never changes a result: PlanPath with and without a workspace return the same.
struct AStarWorkspace {
  struct Slot {
    double g = 0.0;
    std::uint32_t parent = 0;
    std::uint32_t stamp = 0;  // 2 * generation: g and parent valid; 2 * generation + 1: expanded
  };
  std::vector<Slot> slots;            // per state: one cache line read per neighbour
  std::vector<OpenEntry> open;        // a binary heap
  std::vector<double> goal_distance_m;  // per cell, of the current search
  struct CellEntry {
    double cost = 0.0;
    std::uint32_t cell = 0;
  };
  std::vector<double> cost_to_go;       // per cell, step 3's relaxed cost to the goal region
  std::vector<CellEntry> cell_open;     // the relaxation's binary heap
  std::uint32_t generation = 0;
};

// Steps 1-5 from T_map_start (its nearest cell and heading) to the region around goal_map.
// `workspace` may be null (a fresh one is used).
// goal_yaw_rad matters only when params.goal_heading_tolerance_rad < pi.
PlanResult PlanPath(const CSpace& cspace, const Pose2& T_map_start, const Point2& goal_map, const AStarParams& params,
                    AStarWorkspace* workspace = nullptr, double goal_yaw_rad = 0.0);

}  // namespace adit::plan
