// Tests of the correlative search's branch and bound (slam/correlative_search.h,
// branch_and_bound): on ray-cast scans of the test worlds, from many guesses and windows,
// it returns exactly the exhaustive search's pose and score (it is meant to be exact, not
// an approximation), and on a wide window it scores far fewer offsets.
#include "slam/correlative_search.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "scan_test_worlds.h"

namespace adit {
namespace {

using testing::CastCloud;

void RequireSame(const CorrelativeSearchResult& a, const CorrelativeSearchResult& b) {
  REQUIRE(a.found == b.found);
  REQUIRE(a.score == b.score);
  REQUIRE(a.T_ref_scan.x_m == b.T_ref_scan.x_m);
  REQUIRE(a.T_ref_scan.y_m == b.T_ref_scan.y_m);
  REQUIRE(a.T_ref_scan.yaw_rad == b.T_ref_scan.yaw_rad);
  REQUIRE(a.failure == b.failure);
}

TEST_CASE("correlative search: branch and bound gives the exhaustive answer, bit for bit") {
  const std::vector<testing::World> worlds{testing::Room(), testing::LCorridor(), testing::StraightCorridor()};
  int cases = 0;
  std::int64_t scored_exhaustive = 0;
  std::int64_t scored_bnb = 0;
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    const PointCloud2 reference = CastCloud(worlds[w], Pose2{0.0, 0.0, 0.0});
    for (int i = 0; i < 6; ++i) {
      const Pose2 truth{-0.7 + 0.31 * i, 0.45 - 0.17 * i, -0.2 + 0.09 * i};
      const PointCloud2 scan = CastCloud(worlds[w], truth);
      for (double window_m : {0.0, 0.35, 1.0, 2.5}) {
        CorrelativeSearchParams params;
        params.window_xy_m = window_m;
        params.window_yaw_rad = 0.3;
        const Pose2 guess = truth * Pose2{0.3 - 0.1 * i, -0.25 + 0.08 * i, 0.05 - 0.02 * i};
        const CorrelativeSearchResult exhaustive = CorrelativeSearch(reference, scan, guess, params);
        params.branch_and_bound = true;
        const CorrelativeSearchResult bnb = CorrelativeSearch(reference, scan, guess, params);
        RequireSame(exhaustive, bnb);
        scored_exhaustive += exhaustive.offsets_scored;
        scored_bnb += bnb.offsets_scored;
        ++cases;
      }
    }
  }
  CHECK(cases == 72);
  // Ties (the straight corridor fits anywhere along its axis) must go the same way too;
  // and the bound saves work overall.
  CHECK(scored_bnb < scored_exhaustive);
}

TEST_CASE("correlative search: branch and bound on a 6 m window: exact, and a small share of the offsets") {
  const testing::World world = testing::Room();
  const PointCloud2 reference = CastCloud(world, Pose2{0.0, 0.0, 0.0});
  const Pose2 truth{0.9, -0.6, 0.12};
  const PointCloud2 scan = CastCloud(world, truth);
  CorrelativeSearchParams params;
  params.window_xy_m = 6.0;
  params.window_yaw_rad = 0.4;
  const Pose2 guess = truth * Pose2{3.1, 2.6, -0.05};  // 4 m off
  const CorrelativeSearchResult exhaustive = CorrelativeSearch(reference, scan, guess, params);
  params.branch_and_bound = true;
  const CorrelativeSearchResult bnb = CorrelativeSearch(reference, scan, guess, params);
  RequireSame(exhaustive, bnb);
  REQUIRE(bnb.found);
  CHECK(std::hypot(bnb.T_ref_scan.x_m - truth.x_m, bnb.T_ref_scan.y_m - truth.y_m) <= 1.5 * params.resolution_m);
  CHECK(std::abs(bnb.T_ref_scan.yaw_rad - truth.yaw_rad) <= 1.01 * params.yaw_step_rad);
  CHECK(exhaustive.offsets_scored == 121 * 121 * 33);
  CHECK(bnb.offsets_scored * 10 < exhaustive.offsets_scored);
}

TEST_CASE("correlative search: branch and bound with no overlap keeps the guess, as the exhaustive one") {
  PointCloud2 reference;
  reference.points_m.push_back({0.0, 0.0});
  PointCloud2 scan;
  scan.points_m.push_back({50.0, 50.0});
  CorrelativeSearchParams params;
  params.branch_and_bound = true;
  const Pose2 guess{0.1, 0.2, 0.3};
  const CorrelativeSearchResult r = CorrelativeSearch(reference, scan, guess, params);
  CHECK_FALSE(r.found);
  CHECK(r.T_ref_scan.x_m == guess.x_m);
  params.branch_and_bound = false;
  RequireSame(r, CorrelativeSearch(reference, scan, guess, params));
}

}  // namespace
}  // namespace adit
