// Tests of the scan matcher (slam/scan_matcher.h) on exact ray-cast scans of small worlds
// (scan_test_worlds.h): the laws Match(a, a) = identity and Match(a, b) = Match(b, a)^-1,
// recovery of known offsets with a guess and from none (correlative search), degeneracy of a
// featureless corridor (right direction, no motion along it, inflated covariance there), and
// an information matrix that is symmetric positive semi-definite.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "scan_test_worlds.h"
#include "slam/scan_matcher.h"

namespace adit {
namespace {

using testing::CastCloud;

// The pose error of `estimate` against `truth`: translation in metres, yaw in radians.
struct PoseError {
  double translation_m;
  double yaw_rad;
};
PoseError ErrorOf(const Pose2& estimate, const Pose2& truth) {
  const Pose2 d = Between(truth, estimate);
  return {std::hypot(d.x_m, d.y_m), std::abs(d.yaw_rad)};
}

void RequirePsd(const Eigen::Matrix3d& information) {
  REQUIRE((information - information.transpose()).cwiseAbs().maxCoeff() == 0.0);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(information);
  REQUIRE(eigen.info() == Eigen::Success);
  REQUIRE(eigen.eigenvalues().maxCoeff() > 0.0);
  REQUIRE(eigen.eigenvalues().minCoeff() >= -1e-9 * eigen.eigenvalues().maxCoeff());
}

// The same bytes from two ways of preparing one reference.
void CheckSameMatch(const ScanMatchResult& a, const ScanMatchResult& b) {
  CHECK(a.T_ref_scan.x_m == b.T_ref_scan.x_m);
  CHECK(a.T_ref_scan.y_m == b.T_ref_scan.y_m);
  CHECK(a.T_ref_scan.yaw_rad == b.T_ref_scan.yaw_rad);
  CHECK(a.iterations == b.iterations);
  CHECK(a.information == b.information);
}

TEST_CASE("Matching a scan to itself gives the identity, converged") {
  const ScanMatchParams params;
  for (const testing::World& world : {testing::Room(), testing::LCorridor()}) {
    const PointCloud2 a = CastCloud(world, Pose2{0.5, -0.2, 0.3});
    const ScanMatchResult r = MatchScans(a, a, Pose2{}, params);
    REQUIRE(r.ok());
    REQUIRE(r.converged);
    REQUIRE(r.iterations <= 2);
    CHECK(std::abs(r.T_ref_scan.x_m) < 1e-9);
    CHECK(std::abs(r.T_ref_scan.y_m) < 1e-9);
    CHECK(std::abs(r.T_ref_scan.yaw_rad) < 1e-9);
    CHECK(r.rms_m < 1e-6);
    CHECK_FALSE(r.degenerate);
  }
}

TEST_CASE("A known offset is recovered from a guess that is off by 15 cm and 2 degrees") {
  const Pose2 T_world_a{0.0, 0.0, 0.1};
  const Pose2 T_a_b{0.35, -0.2, 0.12};
  for (const testing::World& world : {testing::Room(), testing::LCorridor()}) {
    const PointCloud2 a = CastCloud(world, T_world_a);
    const PointCloud2 b = CastCloud(world, T_world_a * T_a_b);
    ScanMatchParams params;
    params.correlative_on_poor_fit = false;  // ICP alone must do it
    const ScanMatchResult r = MatchScans(a, b, T_a_b * Pose2{-0.1, 0.11, -0.035}, params);
    REQUIRE(r.ok());
    CHECK(r.converged);
    CHECK_FALSE(r.used_correlative_search);
    const PoseError e = ErrorOf(r.T_ref_scan, T_a_b);
    CHECK(e.translation_m < 0.01);
    CHECK(e.yaw_rad < 0.003);
    CHECK(r.inlier_fraction > 0.7);
  }
}

TEST_CASE("With no guess, the correlative search finds an offset ICP alone misses") {
  const testing::World world = testing::LCorridor();
  const Pose2 T_world_a{0.0, 0.0, 0.0};
  const Pose2 T_a_b{0.55, -0.5, -0.45};  // found by probing: ICP from identity fails here
  const PointCloud2 a = CastCloud(world, T_world_a);
  const PointCloud2 b = CastCloud(world, T_world_a * T_a_b);
  ScanMatchParams icp_only;
  icp_only.correlative_on_poor_fit = false;
  const ScanMatchResult plain = MatchScans(a, b, Pose2{}, icp_only);
  const bool plain_recovered = plain.ok() && ErrorOf(plain.T_ref_scan, T_a_b).translation_m < 0.01;
  CHECK_FALSE(plain_recovered);  // else this case would not show the search's worth

  ScanMatchParams always;
  always.correlative_always = true;
  ScanMatchParams on_poor_fit;  // the default: searched because the fit from identity is poor
  for (const ScanMatchParams& params : {always, on_poor_fit}) {
    const ScanMatchResult r = MatchScans(a, b, Pose2{}, params);
    REQUIRE(r.ok());
    CHECK(r.converged);
    CHECK(r.used_correlative_search);
    const PoseError e = ErrorOf(r.T_ref_scan, T_a_b);
    CHECK(e.translation_m < 0.01);
    CHECK(e.yaw_rad < 0.003);
  }
}

TEST_CASE("Match(a, b) is the inverse of Match(b, a)") {
  const ScanMatchParams params;
  const Pose2 T_world_a{0.2, 0.1, -0.2};
  const Pose2 T_a_b{0.3, 0.15, -0.08};
  for (const testing::World& world : {testing::Room(), testing::LCorridor()}) {
    const PointCloud2 a = CastCloud(world, T_world_a);
    const PointCloud2 b = CastCloud(world, T_world_a * T_a_b);
    const ScanMatchResult ab = MatchScans(a, b, Pose2{}, params);
    const ScanMatchResult ba = MatchScans(b, a, Pose2{}, params);
    REQUIRE(ab.ok());
    REQUIRE(ba.ok());
    const PoseError loop = ErrorOf(ab.T_ref_scan * ba.T_ref_scan, Pose2{});
    CHECK(loop.translation_m < 0.005);
    CHECK(loop.yaw_rad < 0.002);
    CHECK(ErrorOf(ab.T_ref_scan, T_a_b).translation_m < 0.01);
  }
}

TEST_CASE("A featureless corridor is degenerate along its axis, and the match does not move there") {
  const testing::World world = testing::StraightCorridor();
  const Pose2 T_world_a{0.0, 0.3, 0.05};
  const Pose2 T_a_b{0.5, -0.2, 0.06};
  const PointCloud2 a = CastCloud(world, T_world_a);
  const PointCloud2 b = CastCloud(world, T_world_a * T_a_b);
  const Pose2 guess = T_a_b * Pose2{0.4, 0.1, 0.03};
  const ScanMatchParams params;
  const ScanMatchResult r = MatchScans(a, b, guess, params);
  REQUIRE(r.ok());
  REQUIRE(r.degenerate);
  CHECK(r.degenerate_count == 1);
  // The corridor axis, world x, in the reference frame a; then in the scan frame b.
  const double axis_in_a_rad = -T_world_a.yaw_rad;
  const double axis_in_b_rad = axis_in_a_rad - r.T_ref_scan.yaw_rad;
  const Eigen::Vector3d axis_b(std::cos(axis_in_b_rad), std::sin(axis_in_b_rad), 0.0);
  CHECK(std::abs(r.degenerate_direction.dot(axis_b)) > 0.999);
  // No motion along the axis: the estimate keeps the guess's position along it...
  const Eigen::Vector2d axis_a(std::cos(axis_in_a_rad), std::sin(axis_in_a_rad));
  const Eigen::Vector2d moved(r.T_ref_scan.x_m - guess.x_m, r.T_ref_scan.y_m - guess.y_m);
  CHECK(std::abs(moved.dot(axis_a)) < 1e-3);
  // ...and corrects the two constrained directions: across the corridor, and yaw.
  const Eigen::Vector2d error(r.T_ref_scan.x_m - T_a_b.x_m, r.T_ref_scan.y_m - T_a_b.y_m);
  const Eigen::Vector2d across_a(-axis_a.y(), axis_a.x());
  CHECK(std::abs(error.dot(across_a)) < 0.005);
  CHECK(std::abs(WrapAngle(r.T_ref_scan.yaw_rad - T_a_b.yaw_rad)) < 0.003);
  // The covariance is inflated along the axis: information there is 1 / degenerate_sigma^2.
  const Eigen::Vector3d axis_unscaled(axis_b.x(), axis_b.y(), 0.0);
  const double along = axis_unscaled.dot(r.information * axis_unscaled);
  const double across = Eigen::Vector3d(-axis_b.y(), axis_b.x(), 0.0).dot(
      r.information * Eigen::Vector3d(-axis_b.y(), axis_b.x(), 0.0));
  CHECK(along <= 1.01 / (params.degenerate_sigma_m * params.degenerate_sigma_m));
  CHECK(across > 1e4);
  RequirePsd(r.information);
}

TEST_CASE("The room and the L-corridor are not degenerate; information is symmetric PSD") {
  const Pose2 T_a_b{0.2, 0.1, 0.05};
  for (const testing::World& world : {testing::Room(), testing::LCorridor()}) {
    const PointCloud2 a = CastCloud(world, Pose2{});
    const PointCloud2 b = CastCloud(world, T_a_b);
    const ScanMatchResult r = MatchScans(a, b, Pose2{}, ScanMatchParams{});
    REQUIRE(r.ok());
    CHECK_FALSE(r.degenerate);
    CHECK(r.eigenvalues_per_row.minCoeff() > ScanMatchParams{}.degeneracy_eigen_min);
    RequirePsd(r.information);
    // Exact scans leave the residual below the floor: sigma is range_sigma_m.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(r.information);
    CHECK(eigen.eigenvalues().minCoeff() > 100.0);
  }
}

}  // namespace
}  // namespace adit

namespace adit {
namespace {

// MatchScansWithPrior (odometry as the matcher's prior). A prior pulls the estimate towards
// the guess in proportion to its information against the scan's: a weak one leaves a
// well-constrained match where the scan puts it; a strong one holds it near the guess; in a
// featureless corridor the axis follows the guess whatever the strength.
TEST_CASE("A pose prior: weak leaves the scan's answer, strong holds the guess") {
  const ScanMatchParams params;
  const Pose2 truth{0.12, -0.08, 0.03};
  const Pose2 guess{0.0, 0.0, 0.0};
  const PointCloud2 reference = CastCloud(testing::Room(), Pose2{0.5, -0.2, 0.3});
  const PointCloud2 scan = CastCloud(testing::Room(), Pose2{0.5, -0.2, 0.3} * truth);
  const Eigen::Matrix3d weak = Eigen::Vector3d(1.0, 1.0, 1.0).asDiagonal();      // sigma 1 m, 1 rad
  const Eigen::Matrix3d strong = Eigen::Vector3d(1e8, 1e8, 1e8).asDiagonal();    // sigma 0.1 mm
  const ScanMatchResult free = MatchScansWithPrior(reference, scan, guess, weak, params);
  REQUIRE(free.ok());
  CHECK(ErrorOf(free.T_ref_scan, truth).translation_m < 0.01);
  CHECK(ErrorOf(free.T_ref_scan, truth).yaw_rad < 0.003);
  const ScanMatchResult held = MatchScansWithPrior(reference, scan, guess, strong, params);
  CHECK(ErrorOf(held.T_ref_scan, guess).translation_m < 0.01);
  CHECK(ErrorOf(held.T_ref_scan, guess).yaw_rad < 0.003);
  // A zero prior is MatchScans.
  const ScanMatchResult none = MatchScansWithPrior(reference, scan, guess, Eigen::Matrix3d::Zero(), params);
  const ScanMatchResult plain = MatchScans(reference, scan, guess, params);
  CHECK(none.T_ref_scan.x_m == plain.T_ref_scan.x_m);
  CHECK(none.T_ref_scan.yaw_rad == plain.T_ref_scan.yaw_rad);
}

// ScanReference: one prepared reference matched against several scans gives exactly what
// matching each scan against the cloud gives (no state kept between matches; NaN points in
// the reference dropped alike).
TEST_CASE("A prepared reference matches as the cloud does, scan after scan") {
  ScanMatchParams params;
  params.correlative_always = false;
  PointCloud2 reference = CastCloud(testing::LCorridor(), Pose2{0.5, -0.2, 0.3});
  reference.points_m.insert(reference.points_m.begin() + 3, Eigen::Vector2d(std::nan(""), 1.0));
  const ScanReference prepared(reference, params);
  const Eigen::Matrix3d prior = Eigen::Vector3d(1e2, 1e2, 1e3).asDiagonal();
  for (int i = 0; i < 4; ++i) {
    const Pose2 truth{0.05 * i, -0.03 * i, 0.01 * i};
    const PointCloud2 scan = CastCloud(testing::LCorridor(), Pose2{0.5, -0.2, 0.3} * truth);
    const Pose2 guess{0.04 * i, 0.0, 0.0};
    const Eigen::Matrix3d p = (i % 2 == 0) ? prior : Eigen::Matrix3d::Zero().eval();
    const ScanMatchResult a = MatchScansWithPrior(prepared, scan, guess, p, params);
    const ScanMatchResult b = MatchScansWithPrior(reference, scan, guess, p, params);
    REQUIRE(a.ok());
    CHECK(ErrorOf(a.T_ref_scan, truth).translation_m < 0.01);
    CheckSameMatch(a, b);
  }
}

TEST_CASE("A pose prior in a featureless corridor: the axis follows the guess, the walls fix the rest") {
  const ScanMatchParams params;
  const PointCloud2 reference = CastCloud(testing::StraightCorridor(), Pose2{0.0, 0.3, 0.0});
  const PointCloud2 scan = CastCloud(testing::StraightCorridor(), Pose2{0.4, 0.3, 0.0});
  // The guess says 0.55 m along the axis (odometry over-reading), 4 cm off sideways.
  const Pose2 guess{0.55, 0.04, 0.0};
  // Firm along the axis (1 cm), loose across it and in yaw (10 cm, 0.03 rad): there the
  // walls must win.
  const Eigen::Matrix3d prior = Eigen::Vector3d(1e4, 1e2, 1e3).asDiagonal();
  const ScanMatchResult r = MatchScansWithPrior(reference, scan, guess, prior, params);
  REQUIRE(r.ok());
  CHECK(r.degenerate);
  CHECK(std::abs(r.T_ref_scan.x_m - guess.x_m) < 0.001);  // the axis is the guess's
  CHECK(std::abs(r.T_ref_scan.y_m) < 0.005);               // the walls win across it
  CHECK(std::abs(r.T_ref_scan.yaw_rad) < 0.002);
}

}  // namespace
}  // namespace adit

namespace adit {
namespace {

// A 360-beam scan with +-1 cm deterministic range noise (a hash of scan and beam, not a
// generator), as a cloud.
PointCloud2 NoisyCloud(const testing::World& world, const Pose2& T_world_sensor, int scan_index, int beams = 360) {
  LaserScan scan = testing::CastScan(world, T_world_sensor, beams);
  for (std::size_t b = 0; b < scan.ranges_m.size(); ++b) {
    const std::uint32_t h = static_cast<std::uint32_t>(scan_index) * 2654435761u ^ static_cast<std::uint32_t>(b) * 40503u;
    scan.ranges_m[b] += (static_cast<float>((h >> 8) % 2000) / 1000.0f - 1.0f) * 0.01f;
  }
  return ScanToPointCloud(scan, MountPose{});
}

TEST_CASE("On a dense noisy reference ICP dithers; a run settled below dither_step_m is accepted") {
  // fr079's case: 360 beams, the last 5 key scans stacked, so the closest points wander
  // among neighbours and the pose moves by ~0.1 mm per iteration forever. Walk 40 steps of
  // 0.1 m through the room; each scan is matched to the five before it.
  const testing::World world = testing::Room();
  std::vector<Pose2> path{{-1.0, -0.5, 0.2}};
  for (int i = 0; i < 40; ++i) path.push_back(path.back() * Pose2{0.1, 0.0, i % 10 < 5 ? 0.03 : -0.03});
  ScanMatchParams dither_on;
  ScanMatchParams dither_off;
  dither_off.dither_step_m = 0.0;
  int failed_on = 0, failed_off = 0;
  double error_m_max = 0.0, error_rad_max = 0.0;
  for (std::size_t i = 5; i < path.size(); ++i) {
    PointCloud2 reference;
    for (std::size_t k = i - 5; k < i; ++k) AppendTransformed(NoisyCloud(world, path[k], static_cast<int>(k)), Between(path[i - 1], path[k]), &reference);
    const PointCloud2 scan = NoisyCloud(world, path[i], static_cast<int>(i));
    const Pose2 truth = Between(path[i - 1], path[i]);
    const Pose2 guess = truth * Pose2{0.03, -0.02, 0.01};
    const ScanMatchResult on = MatchScans(reference, scan, guess, dither_on);
    const ScanMatchResult off = MatchScans(reference, scan, guess, dither_off);
    failed_off += off.ok() ? 0 : 1;
    failed_on += on.ok() ? 0 : 1;
    if (on.ok()) {
      error_m_max = std::max(error_m_max, ErrorOf(on.T_ref_scan, truth).translation_m);
      error_rad_max = std::max(error_rad_max, ErrorOf(on.T_ref_scan, truth).yaw_rad);
    }
  }
  INFO("failed: dither rule off " << failed_off << ", on " << failed_on << " of 36; error max " << error_m_max
                                  << " m, " << error_rad_max << " rad");
  CHECK(failed_off > 0);   // the phenomenon is there
  CHECK(failed_on == 0);   // and the rule accepts those runs
  CHECK(error_m_max < 0.01);
  CHECK(error_rad_max < 0.005);
}

TEST_CASE("A stack of one scan's own lines at the identity matches as the cloud does") {
  ScanMatchParams params;
  PointCloud2 reference = NoisyCloud(testing::LCorridor(), Pose2{0.5, -0.2, 0.3}, 7);
  reference.points_m.insert(reference.points_m.begin() + 3, Eigen::Vector2d(std::nan(""), 1.0));
  const ScanLines lines = FitScanLines(reference, params);
  REQUIRE(lines.cloud.size() == reference.size() - 1);  // the NaN is dropped
  const ScanReference from_parts(std::vector<PlacedScanLines>{{&lines, Pose2{}}}, params);
  const ScanReference from_cloud(reference, params);
  const Eigen::Matrix3d prior = Eigen::Vector3d(1e2, 1e2, 1e3).asDiagonal();
  for (int i = 0; i < 4; ++i) {
    const Pose2 truth{0.05 * i, -0.03 * i, 0.01 * i};
    const PointCloud2 scan = NoisyCloud(testing::LCorridor(), Pose2{0.5, -0.2, 0.3} * truth, 20 + i);
    const Pose2 guess{0.04 * i, 0.0, 0.0};
    const Eigen::Matrix3d p = (i % 2 == 0) ? prior : Eigen::Matrix3d::Zero().eval();
    const ScanMatchResult a = MatchScansWithPrior(from_parts, scan, guess, p, params);
    const ScanMatchResult b = MatchScansWithPrior(from_cloud, scan, guess, p, params);
    REQUIRE(a.ok());
    CheckSameMatch(a, b);
  }
}

// The front end's sampling bias (docs/notes-sim-slam.md, sessions 9-10): five noisy key scans
// 2 cm apart in a featureless corridor, stacked. On the stack a wall point's 5 nearest are
// the other scans' samples of nearly the same beams, within a few centimetres, and the 1 cm
// range noise makes many fail the line test (point-to-point rows, which pull a scan onto the
// samples); fitted on each scan's own beams, most of the walls are lines. Measured: 180
// beams 8345 / 4957 lines of 8890 points, 360 beams 15897 / 8270 of 17703. (What this does
// not show: matched without a prior, the scan is pulled back along the axis by either
// reference, per scan -4.7 / -30 mm and stacked -6.4 / -5.5 mm at 180 / 360 beams, mean of
// 10; the tilt of the noisy normals couples the axis in. Slam2d's gain is with its odometry
// prior: slam2d_test's corridor.)
TEST_CASE("Key scans stacked: normals fitted per scan see the corridor's walls as lines") {
  const testing::World world = testing::StraightCorridor();
  const ScanMatchParams params;
  for (int beams : {180, 360}) {
    int lines_stack = 0, lines_parts = 0, points = 0, matched = 0;
    for (int c = 0; c < 10; ++c) {
      std::vector<Pose2> keys;
      for (int k = 0; k < 5; ++k) keys.push_back(Pose2{0.02 * k + 0.003 * c, 0.3, 0.0});
      std::vector<ScanLines> lines;
      PointCloud2 stack;
      for (int k = 0; k < 5; ++k) {
        const PointCloud2 cloud = NoisyCloud(world, keys[k], 100 * c + k, beams);
        lines.push_back(FitScanLines(cloud, params));
        AppendTransformed(cloud, Between(keys.back(), keys[k]), &stack);
      }
      for (const ScanLines& l : lines) {
        for (const Eigen::Vector2d& n : l.normals) lines_parts += n.isZero(0.0) ? 0 : 1;
        points += l.cloud.size();
      }
      const ScanLines stack_lines = FitScanLines(stack, params);
      for (const Eigen::Vector2d& n : stack_lines.normals) lines_stack += n.isZero(0.0) ? 0 : 1;
      // The stacked reference of parts matches: across the corridor and in yaw it is right.
      std::vector<PlacedScanLines> parts;
      for (int k = 0; k < 5; ++k) parts.push_back({&lines[k], Between(keys.back(), keys[k])});
      const ScanReference from_parts(parts, params);
      const Pose2 truth{0.015, 0.0, 0.0};
      const PointCloud2 scan = NoisyCloud(world, keys.back() * truth, 100 * c + 50, beams);
      const ScanMatchResult r = MatchScansWithPrior(from_parts, scan, Pose2{0.015, 0.02, 0.01}, Eigen::Matrix3d::Zero(), params);
      if (r.ok() && std::abs(r.T_ref_scan.y_m) < 0.003 && std::abs(r.T_ref_scan.yaw_rad) < 0.002) ++matched;
    }
    INFO(beams << " beams: line normals per scan " << lines_parts << ", on the stack " << lines_stack << " of " << points
               << "; matched across and in yaw " << matched << " of 10");
    CHECK(lines_parts > 0.85 * points);
    CHECK(lines_stack < 0.6 * points);
    CHECK(matched == 10);
  }
}

// FitScanLines' span_m_min: on a 360-beam scan the 5 nearest beams near the laser span ~4 cm,
// the 1 cm noise tilts their normal by up to ~0.2 rad, the tilt couples the corridor's axis
// into the rows, and the match (no prior) is pulled back along it: -30 mm mean over 10 cases
// with 5 neighbours. Grown to span 0.2 m: -6.5 mm, and the axis flagged degenerate in 7 of 10
// (0 before). Measured 0.05 m: -35 mm, 0.1 m: -12 mm. (In Slam2d it cost fr079 and the
// no_odometry log: docs/notes-sim-slam.md, session 10, so it is off there.)
TEST_CASE("Per-scan normals over a longer span: a dense scan's corridor is less pulled along its axis") {
  const testing::World world = testing::StraightCorridor();
  const ScanMatchParams params;
  double along_m[2] = {0.0, 0.0};
  int degenerate[2] = {0, 0};
  const double spans_m[2] = {0.0, 0.2};
  for (int v = 0; v < 2; ++v) {
    for (int c = 0; c < 10; ++c) {
      std::vector<Pose2> keys;
      for (int k = 0; k < 5; ++k) keys.push_back(Pose2{0.02 * k + 0.003 * c, 0.3, 0.0});
      std::vector<ScanLines> lines;
      for (int k = 0; k < 5; ++k) lines.push_back(FitScanLines(NoisyCloud(world, keys[k], 100 * c + k, 360), params, spans_m[v]));
      std::vector<PlacedScanLines> parts;
      for (int k = 0; k < 5; ++k) parts.push_back({&lines[k], Between(keys.back(), keys[k])});
      const ScanReference reference(parts, params);
      const Pose2 truth{0.015, 0.0, 0.0};
      const PointCloud2 scan = NoisyCloud(world, keys.back() * truth, 100 * c + 50, 360);
      const ScanMatchResult r = MatchScansWithPrior(reference, scan, truth, Eigen::Matrix3d::Zero(), params);
      REQUIRE(r.ok());
      along_m[v] += (r.T_ref_scan.x_m - truth.x_m) / 10.0;
      degenerate[v] += r.degenerate ? 1 : 0;
    }
  }
  INFO("mean along-axis error: 5 neighbours " << along_m[0] << " m (degenerate " << degenerate[0]
                                              << " of 10), span 0.2 m " << along_m[1] << " m (" << degenerate[1] << ")");
  CHECK(along_m[0] < -0.02);
  CHECK(std::abs(along_m[1]) < 0.01);
  CHECK(degenerate[1] > degenerate[0]);
}

}  // namespace
}  // namespace adit
