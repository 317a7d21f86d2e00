// The goal's lane across the corridor (nav/cheapest_lane.h): in a plain drift the goal stays
// in the middle; between rails it moves to the straddle lane on the vehicle's side; with
// nothing clear, or the choice off, it stays where it was.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include "nav/cheapest_lane.h"
#include "plan/cspace.h"
#include "terrain/terrain_map.h"

namespace adit::nav {
namespace {

// A 12 x 8 m drift along x at 0.1 m, walls (blocked) beyond |y| > 2 m; rails of 0.1 m
// ruggedness (cost 50, three cells wide as the terrain map's overlapping regions make them)
// at y = +-0.45 m when `rails`.
plan::CSpace Drift(bool rails) {
  const double cell_m = 0.1;
  terrain::Grid2<std::int32_t> cost(120, 80, cell_m, -6.0, -4.0, 0);
  for (int iy = 0; iy < cost.height(); ++iy) {
    const double y_m = cost.origin_y_m() + (iy + 0.5) * cell_m;
    for (int ix = 0; ix < cost.width(); ++ix) {
      if (std::abs(y_m) > 2.0) {
        cost.At(ix, iy) = terrain::kCostBlocked;
      } else if (rails && std::abs(std::abs(y_m) - 0.45) < 0.11) {
        cost.At(ix, iy) = 50;
      }
    }
  }
  Outcome<plan::CSpace> cs = plan::BuildCSpace(cost, plan::FootprintParams{}, VehicleParams{});
  REQUIRE(cs.ok());
  return std::move(cs.value());
}

TEST_CASE("in a plain drift the goal stays in the middle, wherever the vehicle is") {
  const plan::CSpace cs = Drift(false);
  for (double vehicle_y_m : {-0.8, 0.0, 0.3, 0.9}) {
    const Point2 goal = CheapestLane(cs, plan::AStarParams{}, Point2{2.0, 0.0}, Point2{-3.0, vehicle_y_m}, 0.0,
                                     LaneParams{});
    CHECK(goal.x_m == Approx(2.0));
    CHECK(std::abs(goal.y_m) <= 0.1 + 1e-9);
  }
}

TEST_CASE("between rails the goal moves to the straddle lane on the vehicle's side") {
  const plan::CSpace cs = Drift(true);
  // The middle puts both rails under the wheels; y = +-0.45 puts one between them.
  const Point2 left = CheapestLane(cs, plan::AStarParams{}, Point2{2.0, 0.0}, Point2{-3.0, 0.6}, 0.0, LaneParams{});
  CHECK(left.y_m == Approx(0.45).margin(0.1));
  const Point2 right = CheapestLane(cs, plan::AStarParams{}, Point2{2.0, 0.0}, Point2{-3.0, -0.3}, 0.0, LaneParams{});
  CHECK(right.y_m == Approx(-0.45).margin(0.1));
  // Off: the goal is left where it was.
  LaneParams off;
  off.reach_m = 0.0;
  CHECK(CheapestLane(cs, plan::AStarParams{}, Point2{2.0, 0.0}, Point2{-3.0, 0.6}, 0.0, off).y_m == 0.0);
}

TEST_CASE("a goal with no clear lane around it is left alone") {
  const plan::CSpace cs = Drift(false);
  // 3.5 m off the drift's axis every lane within 1 m lies in the wall.
  const Point2 goal = CheapestLane(cs, plan::AStarParams{}, Point2{2.0, 3.5}, Point2{-3.0, 0.0}, 0.0, LaneParams{});
  CHECK(goal.x_m == 2.0);
  CHECK(goal.y_m == 3.5);
}

TEST_CASE("lane parameters are checked") {
  std::string why;
  LaneParams p;
  CHECK(p.IsValid(&why));
  p.reach_m = -1.0;
  CHECK_FALSE(p.IsValid(&why));
  CHECK(why.find("lane.reach_m") != std::string::npos);
  p = LaneParams{};
  p.tie_ratio = std::nan("");
  CHECK_FALSE(p.IsValid(&why));
}

}  // namespace
}  // namespace adit::nav
