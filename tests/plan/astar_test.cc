// A* against a brute-force Dijkstra over the same lattice (same optimal cost on small
// C-spaces with costs and obstacles; paths are not compared, the minimiser need not be
// unique), the path's own cost adds up, the goal region grows when the goal is blocked,
// and failures name their reason: budget spent, start in collision, start off the map, a
// wall across the corridor (no goal reachable).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <vector>

#include "base/params.h"
#include "plan/astar.h"
#include "terrain/terrain_map.h"

namespace adit::plan {
namespace {

using terrain::Grid2;
using terrain::kCostBlocked;

// A small vehicle (0.6 x 0.4 m, a 7 x 5 cell kernel) so that a 4 x 3 m map has room.
VehicleParams SmallVehicle() {
  VehicleParams vehicle;
  vehicle.length_m = 0.6;
  vehicle.width_m = 0.4;
  return vehicle;
}

FootprintParams SmallFootprint() {
  FootprintParams params;
  params.wheel_width_m = 0.1;
  return params;
}

CSpace Build(const Grid2<std::int32_t>& grid) {
  Outcome<CSpace> cspace = BuildCSpace(grid, SmallFootprint(), SmallVehicle());
  REQUIRE(cspace.ok());
  return std::move(cspace).value();
}

// A 4 x 3 m grid with patterned costs; every `wall_every`-th hash a blocked cell.
Grid2<std::int32_t> PatternGrid(std::uint32_t seed, std::uint32_t wall_every) {
  Grid2<std::int32_t> grid(40, 30, 0.1, 0.0, 0.0, 0);
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      const std::uint32_t hash = (static_cast<std::uint32_t>(ix) * 73856093u) ^
                                 (static_cast<std::uint32_t>(iy) * 19349663u) ^ (seed * 83492791u);
      grid.At(ix, iy) = static_cast<std::int32_t>(hash % 60);
      // Walls, but none within 0.6 m of the start (0.55, 0.55) or the goal (3.4, 2.3).
      const double x = 0.1 * ix + 0.05, y = 0.1 * iy + 0.05;
      const bool clear = std::hypot(x - 0.55, y - 0.55) < 0.6 || std::hypot(x - 3.4, y - 2.3) < 0.6;
      if (wall_every > 0 && hash % wall_every == 0 && !clear) grid.At(ix, iy) = kCostBlocked;
    }
  }
  return grid;
}


// The header's step 2, written out again: the search's own MoveCost is not used here, so a
// wrong formula there shows as a cost difference.
double MoveCost(const CSpace& cs, const LatticeMove& move, std::int64_t k, int ix, int iy, const AStarParams& params) {
  const std::size_t i = (static_cast<std::size_t>(k % (cs.headings / 2)) * cs.height + iy) * cs.width + ix;
  const double clearance_m = cs.clearance[i] * cs.cell_m / 3.0;
  return move.length_m * (1.0 + params.cost_weight * static_cast<double>(cs.cost[i]) / cs.cost_norm +
                          params.clearance_weight * std::max(0.0, 1.0 - clearance_m / params.clearance_m));
}

// Brute force: Dijkstra from (sx, sy, sk) over every state, then the cheapest goal state.
double DijkstraCost(const CSpace& cs, int sx, int sy, std::int64_t sk, const Point2& goal, double radius_m,
                    const AStarParams& params, double goal_yaw_rad = 0.0) {
  const std::int64_t w = cs.width, h = cs.height, k_n = cs.headings;
  std::vector<double> dist(static_cast<std::size_t>(w * h * k_n), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, std::int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  const std::int64_t start = (sk * h + sy) * w + sx;
  dist[start] = 0.0;
  queue.push({0.0, start});
  while (!queue.empty()) {
    const auto [d, s] = queue.top();
    queue.pop();
    if (d > dist[s]) continue;
    const std::int64_t k = s / (w * h), y = (s % (w * h)) / w, x = s % w;
    for (const LatticeMove& move : LatticeMoves(k, k_n, params.step_m, cs.cell_m)) {
      const int nx = static_cast<int>(x) + move.dx, ny = static_cast<int>(y) + move.dy;
      const std::int64_t nk = (k + move.dk + k_n) % k_n;
      if (!cs.Contains(nx, ny) || cs.At(nk, nx, ny) == kInfinite) continue;
      const std::int64_t next = (nk * h + ny) * w + nx;
      const double nd = d + MoveCost(cs, move, nk, nx, ny, params);
      if (nd < dist[next]) {
        dist[next] = nd;
        queue.push({nd, next});
      }
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::int64_t s = 0; s < w * h * k_n; ++s) {
    const double cx = cs.origin_x_m + (s % w + 0.5) * cs.cell_m;
    const double cy = cs.origin_y_m + ((s % (w * h)) / w + 0.5) * cs.cell_m;
    const double yaw = 2.0 * M_PI * static_cast<double>(s / (w * h)) / static_cast<double>(k_n);
    const double off_rad = std::abs(std::remainder(yaw - goal_yaw_rad, 2.0 * M_PI));
    if (off_rad > params.goal_heading_tolerance_rad + 1e-12) continue;
    if (std::hypot(cx - goal.x_m, cy - goal.y_m) <= radius_m) best = std::min(best, dist[s]);
  }
  return best;
}

AStarParams OneRadius(double radius_m) {
  AStarParams params;
  params.goal_radius_m = radius_m;
  params.goal_radius_m_max = radius_m;
  params.cost_ratio_max = 1000.0;
  return params;
}

// Each step of the path is one lattice move whose costs add up to the result's cost.
double PathCost(const CSpace& cs, const PlanResult& result, const AStarParams& params) {
  double cost = 0.0;
  for (std::size_t i = 1; i < result.path.size(); ++i) {
    const PathState& a = result.path[i - 1];
    const PathState& b = result.path[i];
    bool matched = false;
    for (const LatticeMove& move : LatticeMoves(a.heading, cs.headings, params.step_m, cs.cell_m)) {
      if (a.ix + move.dx == b.ix && a.iy + move.dy == b.iy && (a.heading + move.dk + cs.headings) % cs.headings == b.heading) {
        cost += MoveCost(cs, move, b.heading, b.ix, b.iy, params);
        matched = true;
        break;
      }
    }
    if (!matched) return -1.0;
  }
  return cost;
}

}  // namespace

TEST_CASE("A* finds the same optimal cost as brute-force Dijkstra on small C-spaces") {
  int compared = 0;
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    const CSpace cs = Build(PatternGrid(seed, seed % 2 == 0 ? 61 : 0));
    const AStarParams params = OneRadius(0.3);
    const Point2 goal{3.4, 2.3};
    const int sx = 5, sy = 5;
    const PlanResult result = PlanPath(cs, Pose2{0.55, 0.55, 0.0}, goal, params);
    const double oracle = DijkstraCost(cs, sx, sy, 0, goal, 0.3, params);
    INFO("seed " << seed << ": " << result.why);
    if (!std::isfinite(oracle)) {  // both must agree there is no path
      CHECK(result.failure == PlanFailure::kNoGoalReachable);
      continue;
    }
    REQUIRE(result.ok);
    CHECK(result.cost == Approx(oracle).epsilon(1e-12));
    CHECK(PathCost(cs, result, params) == Approx(result.cost).epsilon(1e-12));
    CHECK(result.path.front().ix == sx);
    CHECK(std::hypot(result.path.back().x_m - goal.x_m, result.path.back().y_m - goal.y_m) <= 0.3);
    ++compared;
  }
  CHECK(compared >= 6);  // at least two with walls
}

TEST_CASE("A* matches brute force with a goal heading, a wide goal and a strong clearance cost") {
  // The heuristic relaxes the headings (plan/astar.h step 3): a goal that admits few headings
  // and a clearance cost that differs much between headings are where it is least tight.
  int compared = 0;
  for (std::uint32_t seed = 11; seed <= 16; ++seed) {
    const CSpace cs = Build(PatternGrid(seed, seed % 2 == 0 ? 47 : 97));
    AStarParams params = OneRadius(seed <= 13 ? 0.3 : 0.6);
    params.goal_heading_tolerance_rad = 0.3;
    params.clearance_weight = 6.0;
    params.clearance_m = 0.4;
    const Point2 goal{3.4, 2.3};
    const double goal_yaw_rad = seed % 3 == 0 ? 0.0 : 1.6;
    const PlanResult result = PlanPath(cs, Pose2{0.55, 0.55, 0.0}, goal, params, nullptr, goal_yaw_rad);
    const double oracle = DijkstraCost(cs, 5, 5, 0, goal, params.goal_radius_m, params, goal_yaw_rad);
    INFO("seed " << seed << ": " << result.why);
    if (!std::isfinite(oracle)) {
      CHECK(result.failure == PlanFailure::kNoGoalReachable);
      continue;
    }
    REQUIRE(result.ok);
    CHECK(result.cost == Approx(oracle).epsilon(1e-12));
    CHECK(PathCost(cs, result, params) == Approx(result.cost).epsilon(1e-12));
    ++compared;
  }
  CHECK(compared >= 4);
}

TEST_CASE("paths keep off the walls where the corridor has room, and only when asked") {
  // A 6 x 1.6 m corridor (walls along its long sides); start 0.35 m from the lower wall.
  Grid2<std::int32_t> grid(60, 16, 0.1, 0.0, 0.0, 0);
  for (int ix = 0; ix < 60; ++ix) grid.At(ix, 0) = grid.At(ix, 15) = kCostBlocked;
  const CSpace cs = Build(grid);
  AStarParams params = OneRadius(0.3);
  params.clearance_m = 0.5;
  const Pose2 start{0.55, 0.45, 0.0};
  const Point2 goal{5.45, 0.45};  // also 0.35 m from the lower wall
  auto largest_offset_m = [&](const AStarParams& p) {
    const PlanResult result = PlanPath(cs, start, goal, p);
    INFO(result.why);
    REQUIRE(result.ok);
    double offset_m = 0.0;  // furthest the path gets from the wall-hugging line y = 0.45
    for (const PathState& s : result.path) offset_m = std::max(offset_m, s.y_m - 0.45);
    return offset_m;
  };
  params.clearance_weight = 0.0;
  CHECK(largest_offset_m(params) < 0.05);  // the straight line along the wall is cheapest
  params.clearance_weight = 2.0;
  CHECK(largest_offset_m(params) > 0.2);  // now it pays to move toward the middle (y 0.8)
}

TEST_CASE("a goal blocked at radius r is found after the region grows") {
  Grid2<std::int32_t> grid(40, 30, 0.1, 0.0, 0.0, 0);
  for (int iy = 10; iy < 20; ++iy) {
    for (int ix = 26; ix < 36; ++ix) grid.At(ix, iy) = kCostBlocked;  // a 1 x 1 m block round the goal
  }
  const CSpace cs = Build(grid);
  AStarParams params;
  params.goal_radius_m = 0.2;
  params.goal_growth_m = 0.2;
  params.goal_radius_m_max = 2.0;
  const PlanResult result = PlanPath(cs, Pose2{0.55, 1.55, 0.0}, Point2{3.1, 1.5}, params);
  INFO(result.why);
  REQUIRE(result.ok);
  CHECK(result.searches > 1);
  CHECK(result.goal_radius_m > 0.2);
  // Growing stopped at the first radius that reached a free state: the one before failed.
  AStarParams smaller = params;
  smaller.goal_radius_m_max = result.goal_radius_m - 0.1;
  CHECK(PlanPath(cs, Pose2{0.55, 1.55, 0.0}, Point2{3.1, 1.5}, smaller).failure == PlanFailure::kNoGoalReachable);
}

TEST_CASE("a path dearer than the threshold grows the goal, and is returned flagged if none is cheaper") {
  const CSpace cs = Build(PatternGrid(3, 0));
  AStarParams params = OneRadius(0.3);
  params.cost_ratio_max = 1.0;  // no lattice path over costly cells is as cheap as the straight line
  const PlanResult result = PlanPath(cs, Pose2{0.55, 0.55, 0.0}, Point2{3.4, 2.3}, params);
  CHECK_FALSE(result.ok);
  CHECK(result.failure == PlanFailure::kCostAboveThreshold);
  CHECK_FALSE(result.path.empty());
}

TEST_CASE("failed plans say why") {
  const CSpace open = Build(Grid2<std::int32_t>(40, 30, 0.1, 0.0, 0.0, 0));
  SECTION("budget spent") {
    AStarParams params = OneRadius(0.2);
    params.expansions_max = 10;
    const PlanResult result = PlanPath(open, Pose2{0.55, 0.55, 0.0}, Point2{3.4, 2.3}, params);
    CHECK(result.failure == PlanFailure::kBudgetSpent);
    CHECK(result.expansions == 10);
    CHECK(result.why.find("budget") != std::string::npos);
  }
  SECTION("start in collision") {
    const PlanResult result = PlanPath(open, Pose2{0.15, 0.55, 0.0}, Point2{3.4, 2.3}, AStarParams{});
    CHECK(result.failure == PlanFailure::kStartInCollision);  // the rear overhangs the map
    CHECK(result.why.find("start") != std::string::npos);
    CHECK(result.expansions == 0);
  }
  SECTION("start outside the map") {
    const PlanResult result = PlanPath(open, Pose2{-1.0, 0.55, 0.0}, Point2{3.4, 2.3}, AStarParams{});
    CHECK(result.failure == PlanFailure::kStartOutsideMap);
  }
  SECTION("a wall across the corridor: no goal reachable, the corridor is unnavigable") {
    Grid2<std::int32_t> grid(40, 30, 0.1, 0.0, 0.0, 0);
    for (int iy = 0; iy < 30; ++iy) grid.At(20, iy) = kCostBlocked;
    AStarParams params;
    params.goal_radius_m_max = 1.5;  // a larger region would reach this side of the wall
    const PlanResult result = PlanPath(Build(grid), Pose2{0.55, 1.55, 0.0}, Point2{3.4, 1.5}, params);
    CHECK(result.failure == PlanFailure::kNoGoalReachable);
    CHECK(result.searches == 3);  // radii 0.5, 1.0, 1.5
    CHECK(std::string(PlanFailureName(result.failure)) == "no_goal_reachable");
  }
  SECTION("the same plan twice gives the same path") {
    const PlanResult a = PlanPath(open, Pose2{0.55, 0.55, 0.0}, Point2{3.4, 2.3}, AStarParams{});
    const PlanResult b = PlanPath(open, Pose2{0.55, 0.55, 0.0}, Point2{3.4, 2.3}, AStarParams{});
    REQUIRE(a.ok);
    CHECK(a.cost == b.cost);
    CHECK(a.path.size() == b.path.size());
    CHECK(a.expansions == b.expansions);
  }
}

}  // namespace adit::plan

namespace adit::plan {

TEST_CASE("plan params: defaults are valid, every field is described, bad values say why") {
  AStarParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  const ParamGroup group = DescribeParams(params, "astar");
  CHECK(group.fields.size() == 10);
  FootprintParams footprint;
  CHECK(DescribeParams(footprint, "footprint").fields.size() == 4);
  params.goal_radius_m_max = 0.1;  // below goal_radius_m
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("goal_radius_m_max") != std::string::npos);
  params = AStarParams{};
  params.expansions_max = 0;
  CHECK_FALSE(params.IsValid(&why));
  const CSpace open = Build(Grid2<std::int32_t>(40, 30, 0.1, 0.0, 0.0, 0));
  const PlanResult bad = PlanPath(open, Pose2{0.55, 0.55, 0.0}, Point2{0.0, 0.0}, params);
  CHECK(bad.failure == PlanFailure::kInvalidParams);
  const PlanResult nan_goal = PlanPath(open, Pose2{0.55, 0.55, 0.0}, Point2{std::nan(""), 0.0}, AStarParams{});
  CHECK(nan_goal.failure == PlanFailure::kInvalidParams);
}

}  // namespace adit::plan
