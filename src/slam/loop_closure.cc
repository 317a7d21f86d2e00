#include "slam/loop_closure.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "slam/point_kdtree.h"

namespace adit::slam {

ScanMatchParams DefaultLoopMatcherParams() {
  ScanMatchParams params;
  params.correlative_always = true;
  params.correlative.window_xy_m = 6.0;
  params.correlative.window_yaw_rad = 0.4;
  params.correlative.branch_and_bound = true;
  params.correlative.points_max = 150;   // a local map has thousands of points
  params.correspondence_m_max = 0.3;     // after the search ICP starts within half a cell
  params.iterations_max = 60;            // two large clouds: 30 stopped true revisits short
  return params;
}

bool LoopClosureParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(search_radius_m > 0.0)) return fail("loop_closure.search_radius_m must be > 0");
  if (index_gap_min < 1) return fail("loop_closure.index_gap_min must be >= 1");
  if (candidates_max < 0 || candidates_max > 1000) return fail("loop_closure.candidates_max must be in 0..1000");
  if (!(inlier_fraction_min >= 0.0 && inlier_fraction_min <= 1.0)) return fail("loop_closure.inlier_fraction_min must be in [0, 1]");
  if (!(overlap_distance_m > 0.0) || !(overlap_fraction_min >= 0.0) ||
      !(overlap_inlier_fraction_min >= 0.0 && overlap_inlier_fraction_min <= 1.0)) {
    return fail("loop_closure: overlap_distance_m > 0, overlap_fraction_min >= 0, overlap_inlier_fraction_min in [0, 1]");
  }
  if (!(chi2_max > 0.0)) return fail("loop_closure.chi2_max must be > 0");
  if (!(sigma_m > 0.0) || !(sigma_rad > 0.0)) return fail("loop_closure sigmas must be > 0");
  if (neighbor_maps < 0 || neighbor_maps > 10) return fail("loop_closure.neighbor_maps must be in 0..10");
  return matcher.IsValid(why);
}

std::vector<LoopCandidate> FindLoopCandidates(const std::vector<Pose2>& T_map_anchor, std::int64_t new_map,
                                              const LoopClosureParams& params) {
  std::vector<LoopCandidate> candidates;
  if (!params.enabled) return candidates;
  const Pose2& anchor_new = T_map_anchor[new_map];
  for (std::int64_t j = 0; j + params.index_gap_min <= new_map; ++j) {
    const double distance_m = std::hypot(T_map_anchor[j].x_m - anchor_new.x_m, T_map_anchor[j].y_m - anchor_new.y_m);
    if (distance_m <= params.search_radius_m) candidates.push_back({j, new_map, distance_m});
  }
  // Nearest first; ties by index, so the order is total.
  std::sort(candidates.begin(), candidates.end(), [](const LoopCandidate& a, const LoopCandidate& b) {
    return std::tie(a.distance_m, a.old_map) < std::tie(b.distance_m, b.old_map);
  });
  if (static_cast<std::int64_t>(candidates.size()) > params.candidates_max) candidates.resize(params.candidates_max);
  return candidates;
}

namespace {

// Step 3's partial overlap: of the new map's points placed by T_old_new, those within
// overlap_distance_m of a reference point (the overlap), and those of them within the
// matcher's inlier distance. True if the overlap is large enough and fits well enough.
bool OverlapFits(const PointCloud2& reference_old, const PointCloud2& new_points, const Pose2& T_old_new,
                 const LoopClosureParams& params, LoopMatch* match) {
  if (params.overlap_fraction_min > 1.0) return false;  // off
  const PointKdTree tree(reference_old.points_m);
  const double c = std::cos(T_old_new.yaw_rad);
  const double s = std::sin(T_old_new.yaw_rad);
  const double overlap2_m2 = params.overlap_distance_m * params.overlap_distance_m;
  const double inlier2_m2 = params.matcher.inlier_distance_m * params.matcher.inlier_distance_m;
  std::int64_t overlap = 0;
  std::int64_t inliers = 0;
  for (const Eigen::Vector2d& p : new_points.points_m) {
    const Eigen::Vector2d q(c * p.x() - s * p.y() + T_old_new.x_m, s * p.x() + c * p.y() + T_old_new.y_m);
    const PointNeighbor nn = tree.Nearest(q, overlap2_m2);
    if (nn.index < 0) continue;
    ++overlap;
    if (nn.distance2_m2 <= inlier2_m2) ++inliers;
  }
  const std::int64_t n = static_cast<std::int64_t>(new_points.points_m.size());
  match->overlap_fraction = n > 0 ? static_cast<double>(overlap) / static_cast<double>(n) : 0.0;
  match->overlap_inlier_fraction = overlap > 0 ? static_cast<double>(inliers) / static_cast<double>(overlap) : 0.0;
  return match->overlap_fraction >= params.overlap_fraction_min &&
         match->overlap_inlier_fraction >= params.overlap_inlier_fraction_min;
}

}  // namespace

LoopMatch MatchLocalMaps(const PointCloud2& reference_old, const LocalMap& new_map, const Pose2& T_old_new_guess,
                         const LoopClosureParams& params) {
  LoopMatch match;
  const ScanMatchResult result = MatchScans(reference_old, new_map.cloud_anchor, T_old_new_guess, params.matcher);
  match.T_old_new = result.T_ref_scan;
  match.inlier_fraction = result.inlier_fraction;
  if (!result.ok()) {
    match.reason = "match failed: " + result.failure;
  } else if (result.inlier_fraction < params.inlier_fraction_min &&
             !OverlapFits(reference_old, new_map.cloud_anchor, result.T_ref_scan, params, &match)) {
    match.reason = "too few inliers";
  } else if (result.degenerate) {
    // A corridor seen from both visits fits anywhere along its axis: no loop constraint.
    match.reason = "degenerate";
  } else {
    match.accepted = true;
  }
  return match;
}

}  // namespace adit::slam
