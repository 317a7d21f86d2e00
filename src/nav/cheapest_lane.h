// The lane across the corridor that the goal is moved to: the cheapest line to drive along,
// as the C-space prices it (navigator step 3, after the goal is centred).
//   1. Lanes are lines parallel to the corridor, one per cell_m across it, up to reach_m
//      either side of the (centred) goal. A lane's price is A*'s cost per metre (plan/astar.h
//      step 2: terrain under the footprint and clearance) at the corridor's heading bin,
//      averaged over the length_m of it that ends at the goal; a lane with any of those
//      cells in collision or off the map is not a lane (and with no lane the goal stays).
//      Up to the goal, not around it: the footprint with its stand-off is 4 m long, and past
//      the goal it reaches where the sweep ends. Strict, not "mostly clear": a lane priced
//      on its clear part only was cheapest beside the mouth of `narrow_passage` (its samples
//      inside the passage skipped, the rest in the wide drift), and aimed the vehicle at
//      the mouth's corner.
//   2. Lanes priced within tie_ratio of the cheapest (relatively) are equally cheap. They form runs of
//      neighbouring lanes; the run nearest the vehicle's own lane wins (least driving across;
//      a tie: the run on the right), and the goal moves to the run's middle. Nearest the
//      vehicle, not the centred goal: the two rails of `rails` make two equal straddle lanes
//      either side of the middle, and a tie broken by side sent the vehicle across a rail.
//      Why 25 %: the two straddle lanes' prices differ by up to 17 % from sweep to sweep
//      (the rails fall on the rotated grid's cells differently on each side), and at 3 %
//      and 15 % that noise sent the vehicle across a rail to the other lane; a lane with a
//      rail under a wheel costs 35-90 % more than a straddle, so it never ties with one.
//      A wall's clearance charge is symmetric, so a plain drift's run stays centred.
// Why: the goal disc is centred on the drift, and A* only reaches it -- it never asks where
// across the drift the vehicle should be. With rails down the middle of `rails` the middle
// puts both rails under the wheels (the worst lane), the straddle of one rail is the best,
// and the disc around the middle barely reaches it; A* then ended its paths at the disc's
// edge with a rail under a wheel. In a plain drift every lane with room to spare costs the
// same (no clearance charge), so the run is the whole free span and its middle is the
// centre: behaviour there is unchanged. The middle of a run, not its cheapest lane, because
// the follower wanders +-0.1-0.2 m and the middle leaves that much room on both sides.
#pragma once

#include <string>

#include "base/pose2.h"
#include "plan/astar.h"
#include "plan/cspace.h"

namespace adit::nav {

struct LaneParams {
  double reach_m = 1.0;      // step 1: lanes this far either side of the goal; 0 turns the choice off
  double length_m = 2.0;     // step 1: a lane's price is its mean over this length, ending at the goal
  double tie_ratio = 0.25;   // step 2: lanes within this fraction of the cheapest price count as equal

  template <class V>
  void VisitFields(V& v) {
    v.Field("reach_m", reach_m, "m", "goal lanes considered this far either side of the centred goal (0: off)");
    v.Field("length_m", length_m, "m", "each lane is priced over this length along the corridor, ending at the goal");
    v.Field("tie_ratio", tie_ratio, "", "lanes priced within this fraction of the cheapest are equally cheap");
  }
  bool IsValid(std::string* why) const;
};

// Steps 1-2: the goal moved across the corridor (corridor_yaw_rad, the C-space's frame) to
// the middle of the cheapest lanes; `goal` unchanged when no lane is clear or reach_m is 0.
// `vehicle` is the vehicle's position (its lane is the one through it).
Point2 CheapestLane(const plan::CSpace& cspace, const plan::AStarParams& astar, const Point2& goal,
                    const Point2& vehicle, double corridor_yaw_rad, const LaneParams& params);

}  // namespace adit::nav
