// Tests of the scan matcher's edges (slam/scan_matcher.h) and its helpers: empty, all
// max-range, NaN-filled and too-few-point scans give a failure value (never a crash) that
// keeps the guess; the laser-to-points conversion (slam/point_cloud2.h) through a shifted
// and an upside-down mount; the k-d tree (slam/point_kdtree.h) against brute force with
// ties; the correlative search alone; parameter validation.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "base/params.h"
#include "scan_test_worlds.h"
#include "slam/point_kdtree.h"
#include "slam/scan_matcher.h"

namespace adit {
namespace {

using testing::CastCloud;
using testing::CastScan;

void RequireFailure(const ScanMatchResult& r, const Pose2& guess) {
  REQUIRE_FALSE(r.ok());
  REQUIRE_FALSE(r.converged);
  REQUIRE(r.T_ref_scan.x_m == guess.x_m);
  REQUIRE(r.T_ref_scan.y_m == guess.y_m);
  REQUIRE(r.T_ref_scan.yaw_rad == guess.yaw_rad);
  REQUIRE(r.information.isZero(0.0));
}

TEST_CASE("Empty, all-max-range, NaN-filled and too-few-point scans fail without a crash") {
  const testing::World world = testing::Room();
  const PointCloud2 good = CastCloud(world, Pose2{});
  const Pose2 guess{0.1, -0.2, 0.05};
  const ScanMatchParams params;

  LaserScan all_max = CastScan(world, Pose2{});
  for (float& r : all_max.ranges_m) r = all_max.range_max_m;
  LaserScan all_nan = all_max;
  for (float& r : all_nan.ranges_m) r = std::numeric_limits<float>::quiet_NaN();
  LaserScan all_zero = all_max;
  for (float& r : all_zero.ranges_m) r = 0.0f;
  LaserScan few = CastScan(world, Pose2{});
  for (std::size_t i = 10; i < few.ranges_m.size(); ++i) few.ranges_m[i] = 0.0f;

  for (const LaserScan& bad : {all_max, all_nan, all_zero, few}) {
    const PointCloud2 cloud = ScanToPointCloud(bad, MountPose{});
    CHECK(cloud.size() <= 10);
    RequireFailure(MatchScans(good, cloud, guess, params), guess);  // as the scan
    RequireFailure(MatchScans(cloud, good, guess, params), guess);  // as the reference
  }
  RequireFailure(MatchScans(PointCloud2{}, PointCloud2{}, guess, params), guess);
  CHECK(MatchScans(good, PointCloud2{}, guess, params).failure.find("too few points") == 0);
}

TEST_CASE("NaN points in a cloud are dropped, a NaN guess fails, a far guess fails") {
  const testing::World world = testing::Room();
  const PointCloud2 a = CastCloud(world, Pose2{});
  PointCloud2 b = CastCloud(world, Pose2{0.1, 0.0, 0.02});
  const ScanMatchParams params;
  for (int i = 0; i < b.size(); i += 3) b.points_m[i].x() = std::numeric_limits<double>::quiet_NaN();
  const ScanMatchResult r = MatchScans(a, b, Pose2{}, params);
  REQUIRE(r.ok());
  CHECK(std::abs(r.T_ref_scan.x_m - 0.1) < 0.01);

  const Pose2 nan_guess{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  const ScanMatchResult n = MatchScans(a, b, nan_guess, params);
  CHECK_FALSE(n.ok());
  CHECK(n.information.isZero(0.0));

  // 50 m away nothing overlaps, even for the correlative search: a failure, not a guess.
  RequireFailure(MatchScans(a, CastCloud(world, Pose2{}), Pose2{50.0, 0.0, 0.0}, params),
                 Pose2{50.0, 0.0, 0.0});
}

TEST_CASE("Scan points go through the mount: shifted, and upside down (mirrored)") {
  LaserScan scan;
  scan.angle_min_rad = -testing::kPi / 2.0;
  scan.angle_increment_rad = testing::kPi / 2.0;  // beams at -90, 0, +90 degrees
  scan.range_max_m = 10.0f;
  scan.ranges_m = {1.0f, 2.0f, 10.0f};  // the last is "nothing within range"
  MountPose mount;
  mount.x_m = 0.5;
  mount.z_m = 0.3;
  const PointCloud2 shifted = ScanToPointCloud(scan, mount);
  REQUIRE(shifted.size() == 2);
  CHECK(shifted.points_m[0].x() == Approx(0.5).margin(1e-12));
  CHECK(shifted.points_m[0].y() == Approx(-1.0));
  CHECK(shifted.points_m[1].x() == Approx(2.5));
  mount.roll_rad = testing::kPi;
  const PointCloud2 flipped = ScanToPointCloud(scan, mount);
  REQUIRE(flipped.size() == 2);
  CHECK(flipped.points_m[0].y() == Approx(1.0));  // right becomes left

  PointCloud2 stacked;
  AppendTransformed(shifted, Pose2{1.0, 0.0, testing::kPi / 2.0}, &stacked);
  REQUIRE(stacked.size() == 2);
  CHECK(stacked.points_m[1].x() == Approx(1.0));
  CHECK(stacked.points_m[1].y() == Approx(2.5));
}

TEST_CASE("The k-d tree answers as brute force does, ties to the smaller index") {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 23; ++i) {
    for (int j = 0; j < 17; ++j) points.emplace_back(0.25 * i, 0.25 * j);  // ties everywhere
  }
  points.push_back(points[40]);  // a duplicate: index 391 must lose to 40
  const PointKdTree tree(points);
  for (int q = 0; q < 400; ++q) {
    const Eigen::Vector2d query(0.0625 * (q % 97) - 0.3, 0.05 * (q % 89) - 0.2);
    for (int k : {1, 5}) {
      std::vector<std::pair<double, int>> brute;
      for (int i = 0; i < static_cast<int>(points.size()); ++i)
        brute.emplace_back((points[i] - query).squaredNorm(), i);
      std::sort(brute.begin(), brute.end());
      PointNeighbor out[PointKdTree::kMaxK];
      REQUIRE(tree.KNearest(query, k, 1e9, out) == k);
      for (int i = 0; i < k; ++i) {
        REQUIRE(out[i].index == brute[i].second);
        REQUIRE(out[i].distance2_m2 == brute[i].first);
      }
    }
  }
  CHECK(tree.Nearest(points[40], 0.0).index == 40);
  CHECK(tree.Nearest(Eigen::Vector2d(100.0, 100.0), 1.0).index == -1);
}

TEST_CASE("The k-d tree's Nearest with a bound and any hint answers as brute force does") {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 19; ++i) {
    for (int j = 0; j < 13; ++j) points.emplace_back(0.25 * i, 0.25 * j);  // ties everywhere
  }
  points.push_back(points[40]);  // a duplicate: the smaller index must win from either hint
  const PointKdTree tree(points);
  const int n = static_cast<int>(points.size());
  int found = 0;
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector2d query(0.0625 * (q % 83) - 0.3, 0.05 * (q % 71) - 0.2);
    for (double bound2_m2 : {0.0, 0.015625, 0.02, 0.3, 1e9}) {
      PointNeighbor brute;
      for (int i = 0; i < n; ++i) {
        const double d2 = (points[i] - query).squaredNorm();
        if (d2 <= bound2_m2 && (brute.index < 0 || d2 < brute.distance2_m2)) brute = PointNeighbor{i, d2};
      }
      // No hint, the answer itself, a far point, the duplicate, an out-of-range index.
      for (int hint : {-1, brute.index, (q * 37) % n, 40, n - 1, n + 5}) {
        const PointNeighbor nn = tree.Nearest(query, bound2_m2, hint);
        REQUIRE(nn.index == brute.index);
        if (brute.index >= 0) REQUIRE(nn.distance2_m2 == brute.distance2_m2);
      }
      found += brute.index >= 0 ? 1 : 0;
    }
  }
  CHECK(found > 300);  // the bounds both find and miss
  CHECK(found < 1500);
  CHECK(tree.Nearest(points[40], 0.0, n - 1).index == 40);
}

TEST_CASE("The correlative kernel's table gives lround(255 exp(-x)), at rounding boundaries too") {
  int mismatches = 0;
  int checked = 0;
  auto check = [&](double x) {
    ++checked;
    if (CorrelativeKernelLevel(x) != static_cast<std::uint16_t>(std::lround(255.0 * std::exp(-x)))) ++mismatches;
  };
  for (int i = 0; i <= 800000; ++i) check(i * 1e-5);  // 0..8, past the zero level
  for (int level = 1; level <= 255; ++level) {
    // The x where the value steps from level to level - 1, and the doubles around it.
    const double boundary = -std::log((level - 0.5) / 255.0);
    double x = boundary;
    for (int j = 0; j < 50; ++j) x = std::nextafter(x, 0.0);
    for (int j = 0; j < 100; ++j, x = std::nextafter(x, 10.0)) check(x);
  }
  check(0.0);
  check(1e300);
  CHECK(checked > 800000);
  CHECK(mismatches == 0);
  CHECK(CorrelativeKernelLevel(0.0) == 255);
  CHECK(CorrelativeKernelLevel(7.0) == 0);
}

TEST_CASE("The correlative search alone lands within a cell of a known offset") {
  const testing::World world = testing::Room();
  const Pose2 T_a_b{-0.42, 0.37, 0.3};
  const PointCloud2 a = CastCloud(world, Pose2{});
  const PointCloud2 b = CastCloud(world, T_a_b);
  const CorrelativeSearchParams params;
  const CorrelativeSearchResult r = CorrelativeSearch(a, b, Pose2{}, params);
  REQUIRE(r.found);
  CHECK(std::abs(r.T_ref_scan.x_m - T_a_b.x_m) <= params.resolution_m);
  CHECK(std::abs(r.T_ref_scan.y_m - T_a_b.y_m) <= params.resolution_m);
  CHECK(std::abs(r.T_ref_scan.yaw_rad - T_a_b.yaw_rad) <= params.yaw_step_rad);
  CHECK(r.score > 0.5);
  CHECK_FALSE(CorrelativeSearch(a, PointCloud2{}, Pose2{}, params).found);
}

TEST_CASE("Parameters: defaults valid, every field described, bad values named") {
  ScanMatchParams params;
  std::string why;
  REQUIRE(params.IsValid(&why));
  const ParamGroup tree = DescribeParams(params, "scan_matcher");
  CHECK(tree.fields.size() == 22);  // 22 with line_noise_m (session 9)
  REQUIRE(tree.groups.size() == 1);
  CHECK(tree.groups[0].fields.size() == 8);
  params.points_min = 2;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("points_min") == 0);
  params = ScanMatchParams{};
  params.dither_step_m = -1e-3;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("dither_step_m") == 0);
  params = ScanMatchParams{};
  params.line_noise_m = -0.01;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("line_noise_m") == 0);
  params = ScanMatchParams{};
  params.correlative.yaw_step_rad = 0.0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("correlative.yaw_step_rad") == 0);
}

}  // namespace
}  // namespace adit
