// Tests of slam/scan_refinement.h on a synthetic two-pass run: a rectangular ring corridor
// (21 m x 15 m, 4 m wide, pillars on the walls so places differ) driven twice around in
// 0.1 m steps, with exact ray-cast scans (tests/slam/scan_test_worlds.h) plus +-1 cm
// deterministic range noise. The estimate handed to the refinement is the truth with the
// fault the refinement is for: inside every 5 m "local map" the heading bends by a fixed
// amount per step (the front end's drift), and each map starts at its true pose (its anchor
// is right). The bend has opposite signs on the two passes, so scans of the two passes at
// the same place disagree by centimetres. The tests check that the refinement brings the
// between-pass relative error below a bound the input misses, keeps the short relations,
// gives one pose per scan at its own stamp, the same bytes twice, and returns the input byte
// for byte when there is nothing to match (one pass, or every match rejected).
#include "slam/scan_refinement.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include <catch2/catch.hpp>

#include "scan_test_worlds.h"

namespace adit::slam {
namespace {

using adit::testing::AddBox;
using adit::testing::CastScan;
using adit::testing::OutAndBackCorridor;
using adit::testing::RingWorld;
using adit::testing::World;

// `laps` times around the ring in 0.1 m steps (straights and 1 m radius turns).
std::vector<Pose2> RingPath(int laps) {
  std::vector<Pose2> path{{-7.5, -5.0, 0.0}};
  auto straight = [&](double length_m) {
    for (int i = 0; i < static_cast<int>(std::lround(length_m / 0.1)); ++i) path.push_back(path.back() * Pose2{0.1, 0.0, 0.0});
  };
  auto turn_left = [&] {
    const int steps = 16;
    const double dyaw = (adit::testing::kPi / 2.0) / steps;
    const double chord = 2.0 * std::sin(dyaw / 2.0);
    for (int i = 0; i < steps; ++i) path.push_back(path.back() * Pose2{chord * std::cos(dyaw / 2.0), chord * std::sin(dyaw / 2.0), dyaw});
  };
  for (int lap = 0; lap < laps; ++lap) {
    for (double length_m : {15.0, 9.0, 15.0, 9.0}) {
      straight(length_m);
      turn_left();
    }
  }
  return path;
}

float Noise(int scan_index, int beam) {
  const std::uint32_t h = static_cast<std::uint32_t>(scan_index) * 2654435761u ^ static_cast<std::uint32_t>(beam) * 40503u;
  return (static_cast<float>((h >> 8) % 2000) / 1000.0f - 1.0f) * 0.01f;
}

// Every step of pass p (its half of the path) turns bend_rad * (+1, -1 on the second)
// more than the truth; every map_steps steps the estimate restarts at the true pose.
std::vector<StampedPose> BentEstimate(const std::vector<Pose2>& path, std::size_t lap_steps, double bend_rad,
                                      std::size_t map_steps = 50) {
  std::vector<StampedPose> estimate(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    estimate[i].time_us = 1'000'000 + static_cast<TimeUs>(i) * 200'000;
    if (i % map_steps == 0) {
      estimate[i].T_map_base = path[i];
      continue;
    }
    const double sign = i < lap_steps ? 1.0 : -1.0;
    Pose2 step = Between(path[i - 1], path[i]);
    step.yaw_rad += sign * bend_rad;
    estimate[i].T_map_base = estimate[i - 1].T_map_base * step;
  }
  return estimate;
}

struct Scans {
  std::vector<LaserScan> lasers;
  std::vector<RefinementScan> refs;
};

Scans CastAll(const std::vector<Pose2>& path, const World& world = RingWorld()) {
  Scans s;
  s.lasers.reserve(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    LaserScan scan = CastScan(world, path[i]);
    for (std::size_t b = 0; b < scan.ranges_m.size(); ++b) scan.ranges_m[b] += Noise(static_cast<int>(i), static_cast<int>(b));
    s.lasers.push_back(scan);
  }
  for (const LaserScan& l : s.lasers) s.refs.push_back({&l, MountPose{}});
  return s;
}

// Mean translation error of the relative pose between scan i of the second pass and scan
// i - lap_steps of the first (the same place), every 5th i: the "between passes" relations.
double BetweenPassError(const std::vector<StampedPose>& estimate, const std::vector<Pose2>& path, std::size_t lap_steps) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = lap_steps; i < path.size(); i += 5) {
    const std::size_t j = i - lap_steps;
    const Pose2 e = Between(Between(estimate[j].T_map_base, estimate[i].T_map_base), Between(path[j], path[i]));
    sum += std::hypot(e.x_m, e.y_m);
    ++count;
  }
  return sum / count;
}

// Mean translation error of the relative pose over 10 scans (1 m): the short relations.
double ShortError(const std::vector<StampedPose>& estimate, const std::vector<Pose2>& path) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 10; i < path.size(); i += 5) {
    const Pose2 e = Between(Between(estimate[i - 10].T_map_base, estimate[i].T_map_base), Between(path[i - 10], path[i]));
    sum += std::hypot(e.x_m, e.y_m);
    ++count;
  }
  return sum / count;
}

bool SameBytes(const std::vector<StampedPose>& a, const std::vector<StampedPose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].time_us != b[i].time_us || a[i].T_map_base.x_m != b[i].T_map_base.x_m ||
        a[i].T_map_base.y_m != b[i].T_map_base.y_m || a[i].T_map_base.yaw_rad != b[i].T_map_base.yaw_rad) {
      return false;
    }
  }
  return true;
}

TEST_CASE("scan_refinement: cross-pass edges remove an in-map heading bend between two passes") {
  const std::vector<Pose2> path = RingPath(2);
  const std::size_t lap_steps = path.size() / 2;
  const Scans scans = CastAll(path);
  // 0.0005 rad per 0.1 m step: 1.4 deg over a 5 m map, the Intel front end's drift.
  const std::vector<StampedPose> estimate = BentEstimate(path, lap_steps, 0.0005);
  const ScanRefinementResult refined = RefineScans(estimate, scans.refs, ScanRefinementParams{});
  const double before_m = BetweenPassError(estimate, path, lap_steps);
  const double after_m = BetweenPassError(refined.trajectory, path, lap_steps);
  INFO("between passes: " << before_m << " m -> " << after_m << " m; cross edges " << refined.stats.cross_edges
                          << ", kept " << refined.stats.cross_accepted);
  CHECK(refined.stats.applied);
  CHECK(refined.stats.cross_edges > 100);  // measured 134 (136 with covisibility_mode 0)
  CHECK(before_m > 0.03);  // the fault is there (measured 0.038 m)
  CHECK(after_m < 0.01);   // and the refinement takes most of it out (measured 0.0087 m; 0.0044 with covisibility_mode 0)
  CHECK(after_m < 0.5 * before_m);
  // The short relations: no worse than the input's by more than a few millimetres.
  const double short_before = ShortError(estimate, path);
  const double short_after = ShortError(refined.trajectory, path);
  INFO("short: " << short_before << " m -> " << short_after << " m");
  CHECK(short_after < short_before + 0.003);
  // One pose per scan at its own stamp.
  REQUIRE(refined.trajectory.size() == estimate.size());
  for (std::size_t i = 0; i < estimate.size(); ++i) CHECK(refined.trajectory[i].time_us == estimate[i].time_us);
}

// (helper-40) Out along the corridor of OutAndBackCorridor() to x = 22 m, a turn on the spot,
// and back to x = 0: the second pass sees every place looking the other way. `back_start` is
// the first scan of the way back.
std::vector<Pose2> OutAndBackPath(std::size_t* back_start) {
  std::vector<Pose2> path{{0.0, 0.0, 0.0}};
  for (int i = 0; i < 220; ++i) path.push_back(path.back() * Pose2{0.1, 0.0, 0.0});
  for (int i = 0; i < 16; ++i) path.push_back(path.back() * Pose2{0.0, 0.0, adit::testing::kPi / 16.0});
  *back_start = path.size();
  for (int i = 0; i < 220; ++i) path.push_back(path.back() * Pose2{0.1, 0.0, 0.0});
  return path;
}

// Mean translation error of the relative pose between each 5th scan i of the way back and the
// scan of the way out nearest to it (truth), over the stretch where both passes are more than
// 5 m of path from the turn (where they are other passes for the refinement).
double OutAndBackError(const std::vector<StampedPose>& estimate, const std::vector<Pose2>& path, std::size_t back_start) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = back_start + 60; i < path.size(); i += 5) {
    std::size_t j = 0;
    for (std::size_t k = 1; k < back_start; ++k) {
      if (std::abs(path[k].x_m - path[i].x_m) < std::abs(path[j].x_m - path[i].x_m)) j = k;
    }
    const Pose2 e = Between(Between(estimate[j].T_map_base, estimate[i].T_map_base), Between(path[j], path[i]));
    sum += std::hypot(e.x_m, e.y_m);
    ++count;
  }
  return sum / count;
}

TEST_CASE("scan_refinement: an out-and-back corridor: co-visible references link the passes looking opposite ways") {
  std::size_t back_start = 0;
  const std::vector<Pose2> path = OutAndBackPath(&back_start);
  const Scans scans = CastAll(path, OutAndBackCorridor());
  // The bend of the first test: +0.0005 rad a step on the way out, -0.0005 on the way back.
  const std::vector<StampedPose> estimate = BentEstimate(path, back_start, 0.0005);
  const double before_m = OutAndBackError(estimate, path, back_start);
  // Step 3a (the reference: the nearest earlier key scan's stack of 5 scans, which looked
  // the other way) accepts almost nothing.
  ScanRefinementParams nearby;
  nearby.covisibility_mode = 0;
  const ScanRefinementResult old_way = RefineScans(estimate, scans.refs, nearby);
  // Step 3b (the default): the earlier pass's key scan that saw most of what scan i sees.
  const ScanRefinementResult refined = RefineScans(estimate, scans.refs, ScanRefinementParams{});
  const double after_m = OutAndBackError(refined.trajectory, path, back_start);
  INFO("nearby: " << old_way.stats.candidates << " matched, " << old_way.stats.cross_edges << " edges; co-visible: "
                  << refined.stats.candidates << " matched, " << refined.stats.cross_edges << " edges ("
                  << refined.stats.cross_accepted << " kept); between passes " << before_m << " m -> " << after_m << " m");
  CHECK(old_way.stats.candidates > 30);  // it tried (measured 39)...
  CHECK(old_way.stats.cross_edges <= 1);  // ...and accepted 1
  CHECK(refined.stats.applied);
  CHECK(refined.stats.cross_edges > 30);  // measured 38
  CHECK(before_m > 0.025);                // the fault is there (measured 0.0277 m)
  // A small gain only (measured 0.0248 m, -10 %): the matches fix the heading and the lateral
  // offset but are unsure along the corridor (the wedges are all it has there), and many are
  // flagged degenerate. With twice the bend (0.001 rad a step) the refinement made it worse,
  // 0.0554 -> 0.0610 m, with 25 edges: docs/notes-slam-accuracy.md, session 12.
  CHECK(after_m < 0.95 * before_m);
  const double short_before = ShortError(estimate, path);
  const double short_after = ShortError(refined.trajectory, path);
  INFO("short: " << short_before << " m -> " << short_after << " m");
  CHECK(short_after < short_before + 0.003);
}

TEST_CASE("scan_refinement: two runs give the same bytes") {
  const std::vector<Pose2> path = RingPath(2);
  const Scans scans = CastAll(path);
  const std::vector<StampedPose> estimate = BentEstimate(path, path.size() / 2, 0.0005);
  const ScanRefinementResult a = RefineScans(estimate, scans.refs, ScanRefinementParams{});
  const ScanRefinementResult b = RefineScans(estimate, scans.refs, ScanRefinementParams{});
  CHECK(a.stats.applied);
  CHECK(SameBytes(a.trajectory, b.trajectory));
}

TEST_CASE("scan_refinement: one pass (no cross-pass pairs): the output is the input, byte for byte") {
  std::vector<Pose2> path = RingPath(1);
  path.resize(path.size() * 3 / 4);  // does not come back to the start
  const Scans scans = CastAll(path);
  const std::vector<StampedPose> estimate = BentEstimate(path, path.size(), 0.0005);
  const ScanRefinementResult refined = RefineScans(estimate, scans.refs, ScanRefinementParams{});
  CHECK(refined.stats.candidates == 0);
  CHECK_FALSE(refined.stats.applied);
  CHECK(SameBytes(refined.trajectory, estimate));
}

TEST_CASE("scan_refinement: every match rejected: the output is the input, byte for byte") {
  const std::vector<Pose2> path = RingPath(2);
  const Scans scans = CastAll(path);
  const std::vector<StampedPose> estimate = BentEstimate(path, path.size() / 2, 0.0005);
  ScanRefinementParams params;
  params.correction_m_max = 1e-9;  // no match is this close to the estimate
  params.correction_rad_max = 1e-12;
  const ScanRefinementResult refined = RefineScans(estimate, scans.refs, params);
  CHECK(refined.stats.candidates > 0);
  CHECK(refined.stats.cross_edges == 0);
  CHECK_FALSE(refined.stats.applied);
  CHECK(SameBytes(refined.trajectory, estimate));
}

TEST_CASE("scan_refinement: empty and single-scan inputs come back unchanged") {
  const ScanRefinementResult empty = RefineScans({}, {}, ScanRefinementParams{});
  CHECK(empty.trajectory.empty());
  CHECK_FALSE(empty.stats.applied);
  const std::vector<Pose2> path{{1.0, 2.0, 0.3}};
  const Scans scans = CastAll(path);
  const std::vector<StampedPose> one{{5, path[0]}};
  const ScanRefinementResult single = RefineScans(one, scans.refs, ScanRefinementParams{});
  CHECK(SameBytes(single.trajectory, one));
  CHECK_FALSE(single.stats.applied);
}

TEST_CASE("scan_refinement: params validation") {
  ScanRefinementParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.match_every = 0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("match_every") != std::string::npos);
  params = ScanRefinementParams{};
  params.sequential_sigma_m = 0.0;
  CHECK_FALSE(params.IsValid(&why));
}

}  // namespace
}  // namespace adit::slam
