// Tests of slam/loop_closure.h's local-map match on a synthetic revisit: two local maps of
// the same place in a room-and-pillar world (irregular pillars, so one place is not like
// another), built from exact ray-cast scans along two different paths, matched from a guess
// several metres off. The second visit's guess error in the simulator's bruceton log was
// 3.4-5.4 m (docs/notes-sim-slam.md); the loop matcher must find such a revisit. A revisit
// that overlaps the old visit only in part (its reference cropped) is accepted on the fit of
// its overlap, and a misaligned one is not.
#include "slam/loop_closure.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "scan_test_worlds.h"

namespace adit::slam {
namespace {

using adit::testing::AddBox;
using adit::testing::CastCloud;
using adit::testing::World;

World PillarWorld() {
  World world;
  AddBox(-14.0, -9.0, 16.0, 10.0, &world);
  AddBox(-9.0, -5.0, -6.5, -2.0, &world);
  AddBox(-3.0, -6.0, -1.0, -4.5, &world);
  AddBox(3.5, -5.5, 6.5, -3.0, &world);
  AddBox(10.0, -6.0, 11.5, -2.5, &world);
  AddBox(-10.0, 3.0, -7.0, 4.2, &world);
  AddBox(-2.5, 2.5, 0.5, 5.5, &world);
  AddBox(5.0, 4.0, 6.0, 7.5, &world);
  AddBox(11.0, 2.0, 13.5, 3.0, &world);
  return world;
}

// Key-scan points of the poses along a straight 5 m piece of path, in the first pose's frame.
LocalMap MakeLocalMap(const World& world, const Pose2& T_world_anchor) {
  LocalMap map;
  for (int i = 0; i <= 10; ++i) {
    const Pose2 T_anchor_pose{0.5 * i, 0.0, 0.02 * i};
    AppendTransformed(CastCloud(world, T_world_anchor * T_anchor_pose), T_anchor_pose, &map.cloud_anchor);
  }
  map.cloud_anchor = VoxelDownsample(map.cloud_anchor, 0.05, 4000);
  map.finished = true;
  return map;
}

struct Revisit {
  LocalMap old_map;
  LocalMap new_map;
  Pose2 T_old_new;  // the truth
};

Revisit MakeRevisit() {
  const World world = PillarWorld();
  const Pose2 anchor_old{-12.0, 0.2, 0.0};
  const Pose2 anchor_new{-11.0, -0.6, 0.15};
  return {MakeLocalMap(world, anchor_old), MakeLocalMap(world, anchor_new), Between(anchor_old, anchor_new)};
}

double Distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

TEST_CASE("loop closure: a revisit is found from a guess 4 m and 3 degrees off") {
  const Revisit r = MakeRevisit();
  const LoopClosureParams params;
  for (const Pose2& error : {Pose2{3.0, -2.7, 0.05}, Pose2{-2.2, 3.4, -0.05}, Pose2{4.2, 1.0, 0.03}}) {
    const Pose2 guess = r.T_old_new * error;
    REQUIRE(Distance(guess, r.T_old_new) > 4.0);
    const LoopMatch match = MatchLocalMaps(r.old_map.cloud_anchor, r.new_map, guess, params);
    INFO("error " << error.x_m << " " << error.y_m << ": " << match.reason << ", inliers " << match.inlier_fraction);
    CHECK(match.accepted);
    CHECK(Distance(match.T_old_new, r.T_old_new) < 0.03);
    CHECK(std::abs(WrapAngle(match.T_old_new.yaw_rad - r.T_old_new.yaw_rad)) < 0.005);
  }
}

TEST_CASE("loop closure: the former +-2.5 m window does not reach a 4 m error (so the test above means something)") {
  const Revisit r = MakeRevisit();
  LoopClosureParams params;
  params.matcher.correlative.window_xy_m = 2.5;
  const LoopMatch match = MatchLocalMaps(r.old_map.cloud_anchor, r.new_map, r.T_old_new * Pose2{3.0, -2.7, 0.05}, params);
  CHECK((!match.accepted || Distance(match.T_old_new, r.T_old_new) > 0.5));
}

TEST_CASE("loop closure: a different place is rejected, however wide the window") {
  const World world = PillarWorld();
  const LocalMap old_map = MakeLocalMap(world, Pose2{-12.0, 0.2, 0.0});
  const LocalMap new_map = MakeLocalMap(world, Pose2{2.0, -7.5, 0.0});  // along the bottom wall
  const LoopClosureParams params;
  const LoopMatch match = MatchLocalMaps(old_map.cloud_anchor, new_map, Between(Pose2{-12.0, 0.2, 0.0}, Pose2{-11.0, -0.6, 0.15}), params);
  CHECK_FALSE(match.accepted);
}

// The old visit saw only the room's part west of world x = crop_x_m (its points elsewhere are
// dropped): the new map's points east of it cannot fit at any alignment.
LocalMap CropWest(const LocalMap& map, const Pose2& T_world_anchor, double crop_x_m) {
  LocalMap cropped = map;
  cropped.cloud_anchor.points_m.clear();
  for (const Eigen::Vector2d& p : map.cloud_anchor.points_m) {
    const double x_world = T_world_anchor.x_m + std::cos(T_world_anchor.yaw_rad) * p.x() - std::sin(T_world_anchor.yaw_rad) * p.y();
    if (x_world < crop_x_m) cropped.cloud_anchor.points_m.push_back(p);
  }
  return cropped;
}

TEST_CASE("loop closure: a revisit overlapping the old visit in part is accepted on its overlap") {
  const Revisit r = MakeRevisit();
  const LocalMap old_part = CropWest(r.old_map, Pose2{-12.0, 0.2, 0.0}, -2.0);
  const Pose2 guess = r.T_old_new * Pose2{1.0, -0.8, 0.03};
  LoopClosureParams whole;
  whole.overlap_fraction_min = 2.0;  // the whole-map test only
  const LoopMatch before = MatchLocalMaps(old_part.cloud_anchor, r.new_map, guess, whole);
  const LoopMatch match = MatchLocalMaps(old_part.cloud_anchor, r.new_map, guess, LoopClosureParams{});
  INFO("whole map: " << before.reason << ", inliers " << before.inlier_fraction << "; overlap: " << match.reason
                     << ", overlap " << match.overlap_fraction << ", its inliers " << match.overlap_inlier_fraction);
  // The whole map's fraction is below the 0.6 gate: without the overlap test it is rejected.
  CHECK(before.inlier_fraction < 0.6);
  CHECK_FALSE(before.accepted);
  CHECK(match.accepted);
  CHECK(match.overlap_fraction >= 0.4);
  CHECK(match.overlap_inlier_fraction >= 0.85);
  CHECK(Distance(match.T_old_new, r.T_old_new) < 0.03);
  CHECK(std::abs(WrapAngle(match.T_old_new.yaw_rad - r.T_old_new.yaw_rad)) < 0.005);
}

TEST_CASE("loop closure: a misaligned partial match fails the overlap test") {
  // The same partial revisit, but ICP left in a wrong minimum (a 0.2 m search window from
  // guesses 1.2-1.4 m off): 0.32-0.34 of the map fits, and the overlap's points sit off the
  // walls. Measured: 0.42-1.12 m off the truth, the overlap's share fitting 0.61, 0.82 and 0.82
  // (a thin margin to the 0.85 gate in the last two).
  const Revisit r = MakeRevisit();
  const LocalMap old_part = CropWest(r.old_map, Pose2{-12.0, 0.2, 0.0}, -2.0);
  LoopClosureParams params;
  params.matcher.correlative.window_xy_m = 0.2;
  params.matcher.correlative.window_yaw_rad = 0.05;
  for (const Pose2& error : {Pose2{-1.0, -0.7, 0.0}, Pose2{-1.0, 0.5, 0.0}, Pose2{-1.0, 1.0, 0.0}}) {
    const LoopMatch match = MatchLocalMaps(old_part.cloud_anchor, r.new_map, r.T_old_new * error, params);
    INFO("error " << error.x_m << " " << error.y_m << ": " << match.reason << ", " << Distance(match.T_old_new, r.T_old_new)
                  << " m off, inliers " << match.inlier_fraction << ", overlap " << match.overlap_fraction
                  << ", its inliers " << match.overlap_inlier_fraction);
    CHECK(Distance(match.T_old_new, r.T_old_new) > 0.3);  // the setup: a wrong minimum...
    CHECK(match.overlap_fraction > 0.0);                  // ...that reached the overlap test
    CHECK_FALSE(match.accepted);
  }
}

}  // namespace
}  // namespace adit::slam
