// Loop closure between local maps (docs/slam2d.md, "Loop closure"): the simple, greedy form
// of the data association of the Groundhog papers, not their lazy tree search.
//   1. Candidates: earlier local maps whose optimised anchors lie within search_radius_m of
//      the newest finished map's anchor, at least index_gap_min maps back (neighbours are
//      already tied by consecutive edges), nearest first, at most candidates_max.
//   2. Match: the newest map's points against the candidate's and its neighbours' (maps
//      old - neighbor_maps .. old + neighbor_maps, placed in the candidate's anchor frame by
//      the graph: more overlap than one 5 m piece gives), from the graph's current relative
//      pose, with a correlative search over a wide window first (drift since the
//      last visit is larger than ICP's basin), then ICP (slam/scan_matcher.h).
//   3. Inlier test: the match must be ok() and fit at least inlier_fraction_min of the
//      newest map's points within the matcher's inlier distance. Or, where the two visits
//      overlap only in part (a route's end beside its start, a junction entered from another
//      corridor): the points with a reference point within overlap_distance_m are the
//      overlap; it must hold at least overlap_fraction_min of the map, and at least
//      overlap_inlier_fraction_min of it must fit. Points the other visit never saw cannot
//      fit at any alignment, so they are left out rather than counted against the match; a
//      misaligned match has its overlap's points off the walls, and fails the stricter share.
//   4. (In Slam2d) chi2 test: the edge is added, the graph re-optimised, and the edge kept
//      only if its chi2 at the optimum is at most chi2_max; otherwise the graph is restored.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/pose2.h"
#include "slam/local_map.h"
#include "slam/scan_matcher.h"

namespace adit::slam {

// The loop matcher's defaults: always search first, over +-6 m and +-0.4 rad (drift since
// the last visit: on the simulator's bruceton log the second pass's guesses were 3.4-5.4 m
// off, outside the former +-2.5 m), by branch and bound (the exhaustive answer, exactly);
// ICP up to 60 iterations (at 30, true revisits fitting 0.93-1.0 of their points failed
// "did not converge"). docs/notes-sim-slam.md, session 8.
ScanMatchParams DefaultLoopMatcherParams();

struct LoopClosureParams {
  bool enabled = true;                  // false: consecutive edges only
  double search_radius_m = 15.0;        // anchors this close may overlap (maps ~5 m long, laser 30 m; 10 m: bruceton 0.51 m ATE, 15 m: 0.37)
  // Skip the last few maps: consecutive edges tie them. 3 maps = 15 m of path at 5 m maps
  // (6 with 2.5 m maps: at 3, most of their closures were with their own recent past).
  std::int64_t index_gap_min = 3;
  // Matches tried per new local map: bounds the cost. 3 with 5 m maps (0.6 per metre of
  // path); with 2.5 m maps 2 (Intel 0.0370 m at 2, 0.0362 at 3, 11.1 vs 12.6 s CPU).
  std::int64_t candidates_max = 3;
  double inlier_fraction_min = 0.6;     // step 3; a wrong corridor fits ~0.3-0.5
  // Step 3's partial overlap (0 overlap_fraction_min > 1: off). On bruceton, the route's end
  // against its start fitted 0.50 of the map, 0.93 of its overlap (0.54 of the map).
  double overlap_distance_m = 0.5;
  double overlap_fraction_min = 0.4;
  double overlap_inlier_fraction_min = 0.85;
  double chi2_max = 16.27;              // step 4: chi2(3 dof) at 99.9 %
  double sigma_m = 0.05;                // loop edge: translation sigma per axis
  double sigma_rad = 0.01;              // loop edge: yaw sigma
  std::int64_t neighbor_maps = 1;       // step 2: maps either side of the candidate in its reference
  ScanMatchParams matcher = DefaultLoopMatcherParams();

  template <class V>
  void VisitFields(V& v) {
    v.Field("enabled", enabled, "", "search for loop closures at each new local map");
    v.Field("search_radius_m", search_radius_m, "m", "anchors closer than this are candidates");
    v.Field("index_gap_min", index_gap_min, "", "fewest local maps between the two of a candidate");
    v.Field("candidates_max", candidates_max, "", "candidates matched per new local map");
    v.Field("inlier_fraction_min", inlier_fraction_min, "", "fewest fitting points of an accepted match");
    v.Field("overlap_distance_m", overlap_distance_m, "m", "a point this close to the reference is in the overlap");
    v.Field("overlap_fraction_min", overlap_fraction_min, "", "smallest overlap (share of the map) judged on its own; > 1: off");
    v.Field("overlap_inlier_fraction_min", overlap_inlier_fraction_min, "", "fewest fitting points of the overlap");
    v.Field("chi2_max", chi2_max, "", "largest chi2 of a loop edge at the re-optimised graph");
    v.Field("sigma_m", sigma_m, "m", "translation sigma of a loop edge");
    v.Field("sigma_rad", sigma_rad, "rad", "yaw sigma of a loop edge");
    v.Field("neighbor_maps", neighbor_maps, "", "maps either side of a candidate joined to its reference");
    v.Group("matcher", matcher, "scan matcher used to align two local maps");
  }
  bool IsValid(std::string* why) const;
};

struct LoopCandidate {
  std::int64_t old_map = 0;  // the earlier local map (reference)
  std::int64_t new_map = 0;  // the newest finished local map
  double distance_m = 0.0;   // between their current anchors
};

// Step 1. T_map_anchor holds every local map's current anchor, by index.
std::vector<LoopCandidate> FindLoopCandidates(const std::vector<Pose2>& T_map_anchor, std::int64_t new_map,
                                              const LoopClosureParams& params);

struct LoopMatch {
  bool accepted = false;
  std::string reason;       // why not accepted (empty when accepted)
  Pose2 T_old_new;          // the measured relative pose of the two anchors
  double inlier_fraction = 0.0;
  double overlap_fraction = 0.0;          // share of the map in the overlap (when judged so)
  double overlap_inlier_fraction = 0.0;   // share of the overlap that fits
};

// Steps 2-3. `reference_old` holds the candidate's (and its neighbours') points in the
// candidate's anchor frame; T_old_new_guess comes from the current graph.
LoopMatch MatchLocalMaps(const PointCloud2& reference_old, const LocalMap& new_map, const Pose2& T_old_new_guess,
                         const LoopClosureParams& params);

}  // namespace adit::slam
