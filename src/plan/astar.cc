#include "plan/astar.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adit::plan {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInfiniteCost = std::numeric_limits<double>::infinity();
// Relative and absolute: far above the round-off of sums of a few hundred moves, far below
// any difference between two paths' costs that matters.
constexpr double kHeuristicMargin = 1e-9;

// Step 2's factor of a state with C-space cost `cost` and clearance `clearance` (thirds of a
// cell): a move's cost is its length times this. MoveCost and the heuristic (CostToGo) share
// it, so the heuristic's factors are never above a move's, not even by round-off.
double CostFactor(std::uint32_t cost, std::uint8_t clearance, const CSpace& cs, const AStarParams& params) {
  const double c = static_cast<double>(cost) / cs.cost_norm;
  const double near = std::max(0.0, 1.0 - clearance * (cs.cell_m / 3.0) / params.clearance_m);
  return 1.0 + params.cost_weight * c + params.clearance_weight * near;
}

// Step 4: true when a comes after b, so the heap's top is the smallest (f, h, index). A type,
// not a function pointer, so that the heap operations inline it.
struct After {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.h != b.h) return a.h > b.h;
    return a.index > b.index;
  }
};

struct Search {
  bool found = false;
  bool budget_spent = false;
  double cost = 0.0;
  std::int64_t expansions = 0;
  std::vector<std::uint32_t> path;  // state indices, start to goal
};

struct Lattice {
  const CSpace* cspace = nullptr;
  std::vector<std::vector<LatticeMove>> moves;  // per heading
  std::vector<LatticeMove> offsets;             // every heading's (dx, dy) once, sorted

  // (y, x, heading) order: a move changes x and y by a few cells and the heading by one, so
  // the states it touches lie close together in memory.
  std::uint32_t Index(int ix, int iy, std::int64_t k) const {
    return static_cast<std::uint32_t>((static_cast<std::int64_t>(iy) * cspace->width + ix) * cspace->headings + k);
  }
  void Decode(std::uint32_t index, int* ix, int* iy, std::int64_t* k) const {
    const std::uint32_t cell = index / static_cast<std::uint32_t>(cspace->headings);
    *k = index % static_cast<std::uint32_t>(cspace->headings);
    *iy = static_cast<int>(cell / static_cast<std::uint32_t>(cspace->width));
    *ix = static_cast<int>(cell % static_cast<std::uint32_t>(cspace->width));
  }
  double DistanceToGoal(int ix, int iy, const Point2& goal) const {
    const double x = cspace->origin_x_m + (ix + 0.5) * cspace->cell_m;
    const double y = cspace->origin_y_m + (iy + 0.5) * cspace->cell_m;
    return std::sqrt((x - goal.x_m) * (x - goal.x_m) + (y - goal.y_m) * (y - goal.y_m));
  }
};

std::vector<std::uint32_t> TracePath(const std::vector<AStarWorkspace::Slot>& slots, std::uint32_t start,
                                     std::uint32_t goal) {
  std::vector<std::uint32_t> path{goal};
  while (path.back() != start) path.push_back(slots[path.back()].parent);
  std::reverse(path.begin(), path.end());
  return path;
}

// A new generation for `states` states: every entry of the workspace becomes stale.
void NewSearch(std::size_t states, AStarWorkspace* ws) {
  if (ws->slots.size() != states || ws->generation >= (1u << 31) - 1) {
    ws->slots.assign(states, AStarWorkspace::Slot{});
    ws->generation = 0;
  }
  ++ws->generation;
  ws->open.clear();
}

// Step 3's relaxed cost-to-go per cell, by a Dijkstra backward from the goal disc over the
// lattice's offsets (all headings' moves, projected onto the plane). Entering cell c costs a
// move's length times c's smallest cost factor over all headings (CostFactor), and c can be
// entered when any heading there is free. Each lattice move projects onto one of these edges
// with a cost no larger than its own, so the result is admissible and consistent, and
// infinite where no state of the cell can reach the goal. Computed once per search: it only
// depends on the goal region, the C-space and the params.
void CostToGo(const CSpace& cs, const std::vector<LatticeMove>& offsets, double radius_m, const AStarParams& params,
              AStarWorkspace* ws) {
  const std::size_t cells = static_cast<std::size_t>(cs.width) * cs.height;
  std::vector<double>& cost_to_go = ws->cost_to_go;
  cost_to_go.assign(cells, kInfiniteCost);
  std::vector<AStarWorkspace::CellEntry>& heap = ws->cell_open;
  heap.clear();
  auto after = [](const AStarWorkspace::CellEntry& a, const AStarWorkspace::CellEntry& b) {
    if (a.cost != b.cost) return a.cost > b.cost;
    return a.cell > b.cell;
  };
  for (std::size_t c = 0; c < cells; ++c) {
    if (ws->goal_distance_m[c] <= radius_m) {
      cost_to_go[c] = 0.0;
      heap.push_back({0.0, static_cast<std::uint32_t>(c)});
    }
  }
  std::make_heap(heap.begin(), heap.end(), after);
  const std::size_t layer_cells = cells;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), after);
    const AStarWorkspace::CellEntry top = heap.back();
    heap.pop_back();
    if (top.cost > cost_to_go[top.cell]) continue;  // stale
    // The smallest factor of the cell over its layers (heading k and k + K/2 share one).
    double factor = kInfiniteCost;
    for (std::int64_t layer = 0; layer < cs.layers(); ++layer) {
      const std::size_t i = static_cast<std::size_t>(layer) * layer_cells + top.cell;
      if (cs.cost[i] == kInfinite) continue;
      factor = std::min(factor, CostFactor(cs.cost[i], cs.clearance[i], cs, params));
    }
    if (factor == kInfiniteCost) continue;  // no state of this cell can be entered
    const int x = static_cast<int>(top.cell % static_cast<std::uint32_t>(cs.width));
    const int y = static_cast<int>(top.cell / static_cast<std::uint32_t>(cs.width));
    for (const LatticeMove& offset : offsets) {
      const int px = x - offset.dx, py = y - offset.dy;  // the move's start cell
      if (!cs.Contains(px, py)) continue;
      const std::size_t p = static_cast<std::size_t>(py) * cs.width + px;
      const double candidate = top.cost + offset.length_m * factor;
      if (candidate < cost_to_go[p]) {
        cost_to_go[p] = candidate;
        heap.push_back({candidate, static_cast<std::uint32_t>(p)});
        std::push_heap(heap.begin(), heap.end(), after);
      }
    }
  }
}

// Steps 2-4: one A* search to the disc of radius_m around goal.
Search RunSearch(const Lattice& lattice, std::uint32_t start, const Point2& goal, double radius_m,
                 const std::vector<bool>& goal_heading, const AStarParams& params, AStarWorkspace* ws) {
  const CSpace& cs = *lattice.cspace;
  NewSearch(static_cast<std::size_t>(cs.headings) * cs.width * cs.height, ws);
  const std::uint32_t seen = 2 * ws->generation;
  const std::uint32_t closed = seen + 1;
  std::vector<AStarWorkspace::Slot>& slots = ws->slots;
  // Distances to the goal per cell, once per search: the goal test reads them.
  ws->goal_distance_m.resize(static_cast<std::size_t>(cs.width) * cs.height);
  for (int y = 0; y < cs.height; ++y) {
    for (int x = 0; x < cs.width; ++x) ws->goal_distance_m[static_cast<std::size_t>(y) * cs.width + x] = lattice.DistanceToGoal(x, y, goal);
  }
  CostToGo(cs, lattice.offsets, radius_m, params, ws);
  auto distance = [&](int x, int y) { return ws->goal_distance_m[static_cast<std::size_t>(y) * cs.width + x]; };
  // Step 3's heuristic, a hair below the relaxed cost-to-go so that round-off in its sums
  // (added in another order than g's) can never make it overestimate.
  auto heuristic = [&](int x, int y) {
    const double to_go = ws->cost_to_go[static_cast<std::size_t>(y) * cs.width + x];
    return std::max(0.0, to_go * (1.0 - kHeuristicMargin) - kHeuristicMargin);
  };
  auto reachable = [&](int x, int y) { return ws->cost_to_go[static_cast<std::size_t>(y) * cs.width + x] != kInfiniteCost; };
  auto push = [&](const OpenEntry& entry) {
    ws->open.push_back(entry);
    std::push_heap(ws->open.begin(), ws->open.end(), After{});
  };
  int ix = 0, iy = 0;
  std::int64_t k = 0;
  lattice.Decode(start, &ix, &iy, &k);
  Search search;
  if (!reachable(ix, iy)) return search;  // not even the relaxation reaches the goal
  slots[start] = {0.0, start, seen};
  push({heuristic(ix, iy), heuristic(ix, iy), start});
  while (!ws->open.empty()) {
    std::pop_heap(ws->open.begin(), ws->open.end(), After{});
    const OpenEntry top = ws->open.back();
    ws->open.pop_back();
    if (slots[top.index].stamp == closed) continue;  // a stale entry (lazy deletion)
    lattice.Decode(top.index, &ix, &iy, &k);
    if (distance(ix, iy) <= radius_m && goal_heading[static_cast<std::size_t>(k)]) {
      search.found = true;
      search.cost = slots[top.index].g;
      search.path = TracePath(slots, start, top.index);
      return search;
    }
    if (search.expansions == params.expansions_max) {
      search.budget_spent = true;
      return search;
    }
    ++search.expansions;
    slots[top.index].stamp = closed;
    const double g_top = slots[top.index].g;
    for (const LatticeMove& move : lattice.moves[k]) {
      const int nx = ix + move.dx, ny = iy + move.dy;
      const std::int64_t nk = (k + move.dk + cs.headings) % cs.headings;
      if (!cs.Contains(nx, ny)) continue;
      if (cs.At(nk, nx, ny) == kInfinite) continue;
      if (!reachable(nx, ny)) continue;  // no path to the goal from there
      const std::uint32_t next = lattice.Index(nx, ny, nk);
      AStarWorkspace::Slot& slot = slots[next];
      if (slot.stamp == closed) continue;
      const double g_next = g_top + MoveCost(cs, params, move, nk, nx, ny);
      if (slot.stamp == seen && !(g_next < slot.g)) continue;
      slot = {g_next, top.index, seen};
      const double h = heuristic(nx, ny);
      push({g_next + h, h, next});
    }
  }
  return search;
}

std::vector<PathState> ToPathStates(const Lattice& lattice, const std::vector<std::uint32_t>& indices) {
  const CSpace& cs = *lattice.cspace;
  std::vector<PathState> path;
  for (std::uint32_t index : indices) {
    PathState state;
    lattice.Decode(index, &state.ix, &state.iy, &state.heading);
    state.x_m = cs.origin_x_m + (state.ix + 0.5) * cs.cell_m;
    state.y_m = cs.origin_y_m + (state.iy + 0.5) * cs.cell_m;
    state.yaw_rad = WrapAngle(2.0 * kPi * static_cast<double>(state.heading) / static_cast<double>(cs.headings));
    path.push_back(state);
  }
  return path;
}

PlanResult Fail(PlanResult result, PlanFailure failure, const std::string& why) {
  result.ok = false;
  result.failure = failure;
  result.why = why;
  return result;
}

}  // namespace

double MoveCost(const CSpace& cs, const AStarParams& params, const LatticeMove& move, std::int64_t heading, int ix,
                int iy) {
  const std::size_t i = (static_cast<std::size_t>(heading % cs.layers()) * cs.height + iy) * cs.width + ix;
  return move.length_m * CostFactor(cs.cost[i], cs.clearance[i], cs, params);
}

bool AStarParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(step_m > 0 && step_m <= 10)) return fail("astar.step_m must be in (0, 10]");
  if (!(cost_weight >= 0 && cost_weight <= 1000)) return fail("astar.cost_weight must be in [0, 1000]");
  if (!(clearance_m > 0 && clearance_m <= 10)) return fail("astar.clearance_m must be in (0, 10]");
  if (!(clearance_weight >= 0 && clearance_weight <= 1000)) return fail("astar.clearance_weight must be in [0, 1000]");
  if (!(expansions_max >= 1 && expansions_max <= 100'000'000)) return fail("astar.expansions_max must be in [1, 1e8]");
  if (!(goal_radius_m >= 0 && goal_radius_m <= 100)) return fail("astar.goal_radius_m must be in [0, 100]");
  if (!(goal_growth_m > 0 && goal_growth_m <= 100)) return fail("astar.goal_growth_m must be in (0, 100]");
  if (!(goal_radius_m_max >= goal_radius_m && goal_radius_m_max <= 100)) {
    return fail("astar.goal_radius_m_max must be in [goal_radius_m, 100]");
  }
  if (!(cost_ratio_max >= 1 && cost_ratio_max <= 1000)) return fail("astar.cost_ratio_max must be in [1, 1000]");
  if (!(goal_heading_tolerance_rad >= 0 && goal_heading_tolerance_rad <= kPi)) {
    return fail("astar.goal_heading_tolerance_rad must be in [0, pi]");
  }
  return true;
}

const char* PlanFailureName(PlanFailure failure) {
  switch (failure) {
    case PlanFailure::kNone: return "none";
    case PlanFailure::kInvalidParams: return "invalid_params";
    case PlanFailure::kStartOutsideMap: return "start_outside_map";
    case PlanFailure::kStartInCollision: return "start_in_collision";
    case PlanFailure::kNoGoalReachable: return "no_goal_reachable";
    case PlanFailure::kBudgetSpent: return "budget_spent";
    case PlanFailure::kCostAboveThreshold: return "cost_above_threshold";
  }
  return "unknown";
}

std::vector<LatticeMove> LatticeMoves(std::int64_t heading, std::int64_t headings, double step_m, double cell_m) {
  std::vector<LatticeMove> moves;
  const double bin_rad = 2.0 * kPi / static_cast<double>(headings);
  const double yaw = 2.0 * kPi * static_cast<double>(heading) / static_cast<double>(headings);
  for (int dk : {0, -1, 1}) {
    const double along = yaw + 0.5 * bin_rad * dk;
    const int dx = static_cast<int>(std::lround(step_m / cell_m * std::cos(along)));
    const int dy = static_cast<int>(std::lround(step_m / cell_m * std::sin(along)));
    const double length_m = std::hypot(dx, dy) * cell_m;
    if (dx == 0 && dy == 0) continue;  // a step shorter than half a cell goes nowhere
    moves.push_back({dx, dy, dk, length_m});    // forward
    moves.push_back({-dx, -dy, dk, length_m});  // backward: the vehicle drives either way
  }
  return moves;
}

PlanResult PlanPath(const CSpace& cspace, const Pose2& T_map_start, const Point2& goal_map, const AStarParams& params,
                    AStarWorkspace* workspace, double goal_yaw_rad) {
  AStarWorkspace local;
  if (workspace == nullptr) workspace = &local;
  PlanResult result;
  std::string why;
  if (!params.IsValid(&why)) return Fail(result, PlanFailure::kInvalidParams, "plan: " + why);
  if (!std::isfinite(goal_map.x_m) || !std::isfinite(goal_map.y_m)) {
    return Fail(result, PlanFailure::kInvalidParams, "plan: the goal is not finite");
  }
  // State indices are 32-bit (and the workspace 16 B per state): bound the lattice.
  if (static_cast<double>(cspace.headings) * cspace.width * cspace.height > 2e9) {
    return Fail(result, PlanFailure::kInvalidParams, "plan: the C-space has more than 2e9 states");
  }
  Lattice lattice;
  lattice.cspace = &cspace;
  for (std::int64_t k = 0; k < cspace.headings; ++k) {
    lattice.moves.push_back(LatticeMoves(k, cspace.headings, params.step_m, cspace.cell_m));
    for (const LatticeMove& move : lattice.moves.back()) lattice.offsets.push_back({move.dx, move.dy, 0, move.length_m});
  }
  std::sort(lattice.offsets.begin(), lattice.offsets.end(), [](const LatticeMove& a, const LatticeMove& b) {
    return a.dy != b.dy ? a.dy < b.dy : a.dx < b.dx;
  });
  lattice.offsets.erase(std::unique(lattice.offsets.begin(), lattice.offsets.end(),
                                    [](const LatticeMove& a, const LatticeMove& b) { return a.dx == b.dx && a.dy == b.dy; }),
                        lattice.offsets.end());
  const int sx = static_cast<int>(std::floor((T_map_start.x_m - cspace.origin_x_m) / cspace.cell_m));
  const int sy = static_cast<int>(std::floor((T_map_start.y_m - cspace.origin_y_m) / cspace.cell_m));
  if (!std::isfinite(T_map_start.x_m) || !std::isfinite(T_map_start.y_m) || !cspace.Contains(sx, sy)) {
    return Fail(result, PlanFailure::kStartOutsideMap, "plan: the start lies outside the map");
  }
  const double turns = WrapAngle(T_map_start.yaw_rad) / (2.0 * kPi) * static_cast<double>(cspace.headings);
  const std::int64_t sk = (static_cast<std::int64_t>(std::lround(turns)) + cspace.headings) % cspace.headings;
  if (cspace.At(sk, sx, sy) == kInfinite) {
    return Fail(result, PlanFailure::kStartInCollision,
                "plan: the start footprint covers an unknown or untraversable cell");
  }
  const std::uint32_t start = lattice.Index(sx, sy, sk);
  // Step 3's heading test per heading (pi: all pass, without trigonometry on the yaw).
  std::vector<bool> goal_heading(static_cast<std::size_t>(cspace.headings), true);
  if (params.goal_heading_tolerance_rad < kPi) {
    for (std::int64_t k = 0; k < cspace.headings; ++k) {
      const double yaw = 2.0 * kPi * static_cast<double>(k) / static_cast<double>(cspace.headings);
      goal_heading[static_cast<std::size_t>(k)] =
          std::abs(WrapAngle(yaw - goal_yaw_rad)) <= params.goal_heading_tolerance_rad + 1e-12;
    }
  }
  const double threshold = params.cost_ratio_max *
      std::max(params.step_m, std::hypot(goal_map.x_m - T_map_start.x_m, goal_map.y_m - T_map_start.y_m));
  bool any_budget_spent = false;
  Search best;
  double best_radius = 0.0;
  // Step 5: grow the goal region until a path is cheap enough. Counting steps keeps the
  // radii exact multiples (no accumulated rounding).
  for (std::int64_t step = 0;; ++step) {
    const double radius_m = params.goal_radius_m + static_cast<double>(step) * params.goal_growth_m;
    if (radius_m > params.goal_radius_m_max + 1e-9) break;
    Search search = RunSearch(lattice, start, goal_map, radius_m, goal_heading, params, workspace);
    result.expansions += search.expansions;
    ++result.searches;
    any_budget_spent = any_budget_spent || search.budget_spent;
    if (search.found && (!best.found || search.cost < best.cost)) {
      best = std::move(search);
      best_radius = radius_m;
    }
    if (best.found && best.cost < threshold) break;
  }
  if (best.found) {
    result.cost = best.cost;
    result.goal_radius_m = best_radius;
    result.path = ToPathStates(lattice, best.path);
    if (best.cost < threshold) {
      result.ok = true;
      return result;
    }
    return Fail(result, PlanFailure::kCostAboveThreshold, "plan: the cheapest path costs more than the threshold");
  }
  if (any_budget_spent) {
    return Fail(result, PlanFailure::kBudgetSpent,
                "plan: the expansion budget was spent before any goal region was reached");
  }
  return Fail(result, PlanFailure::kNoGoalReachable,
              "plan: no goal cell is reachable up to goal_radius_m_max: the corridor is unnavigable");
}

}  // namespace adit::plan
