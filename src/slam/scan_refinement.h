// Scan-level refinement after Slam2d::Finish (offline, opt-in: `adit map --refine-scans`):
// every key scan's pose is refined in a pose graph of scans, with constraints between scans
// of different passes at the same place. docs/slam2d.md, "Scan-level refinement";
// docs/notes-slam-accuracy.md, session 11.
//
// Why: Slam2d's pose of a scan is its local map's optimised anchor times the front end's pose
// in that map, so the front end's heading drift inside one map (~1.5 deg over 5 m on Intel)
// goes straight into every relation between two passes, and edges between map anchors cannot
// remove it. Cartographer optimises every scan node against the submaps; this is the same idea
// on scans (as in F. Lu, E. Milios, "Globally consistent range scan alignment for environment
// mapping", Autonomous Robots 1997: a network of scan poses with scan-to-scan constraints).
//
// Steps (numbers cited in the code):
//   1. Nodes: the key scans of the finished trajectory (the first scan, then every scan that
//      moved key_distance_m or turned key_yaw_rad from the last key scan), at their poses.
//   2. Sequential edges between consecutive key scans: the current estimate's relative pose,
//      with a sigma model growing with the step (constant + per metre + per radian).
//      2b. Each key scan's input pose as a weak prior (an edge from an extra fixed vertex at
//      the world origin): the local-map graph's loop closures and odometry edges shaped the
//      input globally, and where no cross-pass edge says otherwise that shape is kept
//      (without, bruceton's ATE went 0.344 -> 0.424 m: the loose chain bends far from the
//      edges).
//   3. Cross-pass edges: every match_every-th key scan i is matched against key scans j < i
//      of earlier passes (path length between them >= pass_path_m_min), chosen by
//      3a (covisibility_mode 0; session 11): within pair_distance_m_max and
//      pair_yaw_rad_max, ranked by distance plus pair_yaw_weight_m_per_rad times the
//      heading difference, the reference j's stack j-n..j+n; or
//      3b (covisibility_mode 1, the default; session 12): among the earlier passes' key scans
//      within covisibility_radius_m (every covisibility_stride-th), those that saw the most
//      of 64 of scan i's points (a point is seen by m when m's range profile at its bearing
//      is within covisibility_tolerance_m of its range), at least covisible_fraction_min, at
//      any heading: a pass the other way saw i's walls from metres ahead. The reference is
//      that scan j, grown greedily by scans of its pass that see more of the samples (up to
//      reference_scans_max; 1 by default: a reference of several scans of the other pass
//      placed by the estimate carries its drift into the edge). Mode 2: 3b only where 3a
//      gave no edge.
//      Then, placed with the current estimate, the guess the current relative pose, ICP
//      without a correlative search. Accepted when converged, the inlier fraction is at least
//      inlier_fraction_min and the correction at most correction_m_max / correction_rad_max;
//      its information is the matcher's (degenerate directions stay weak) times
//      information_scale. At most edges_per_scan_max edges per scan, to distinct passes
//      (candidates of one pass: within pass_path_m_min of path from an already tried one;
//      at most candidates_per_scan_max tried).
//      3c (off by default): an edge between headings more than opposite_yaw_rad_min apart
//      gets opposite_along_scale times its information along scan i's heading.
//   4. Optimise with slam/robust_optimizer.h (DCS on the cross-pass edges and the priors; the
//      sequential edges are its odometry edges, |to - from| == 1), the origin (or, without
//      priors, key scan 0) held fixed. `rounds` > 1 repeats 3-4 from the refined estimate.
//   5. Every scan's output pose: its nearest preceding key scan's refined pose times its
//      original offset from that key scan.
// No cross-pass edge accepted (or no key scans, or a failed optimisation): the output is the
// input, byte for byte. Deterministic: ordered containers, fixed bounds, no clocks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/frame.h"
#include "io/map_writers.h"
#include "slam/point_cloud2.h"
#include "slam/pose_graph_optimizer.h"
#include "slam/robust_optimizer.h"
#include "slam/scan_matcher.h"

namespace adit::slam {

struct ScanRefinementParams {
  double key_distance_m = 0.1;            // step 1: motion that makes a key scan...
  double key_yaw_rad = 0.05;              // ...or this rotation
  // Step 2's sigmas per key step of d metres and a radians: sigma = c + k d + r a.
  double sequential_sigma_m = 0.002;
  double sequential_sigma_m_per_m = 0.02;
  double sequential_sigma_rad = 0.0005;
  double sequential_sigma_rad_per_m = 0.005;
  double sequential_sigma_rad_per_rad = 0.01;
  // Step 2b: every key scan's input pose as a prior of these sigmas (0 m: none).
  // 0.3 m / 0.03 rad: bruceton's ATE stays 0.344 m (0.424 m without priors), Intel's
  // relations as without (0.1 m / 0.01 rad holds the between-pass corrections back: 0.0340 m).
  double prior_sigma_m = 0.3;
  double prior_sigma_rad = 0.03;
  // Step 3: every k-th key scan is matched. 3 with the wide heading gate below (Intel 0.0315 m,
  // ~3,300 matches) against 2 (0.0307 m, ~5,000 matches: Intel's CPU bound of 13.5 s).
  std::int64_t match_every = 3;
  double pass_path_m_min = 10.0;          // path length that makes another pass
  double pair_distance_m_max = 2.0;       // candidate pair: this close...
  // ...at any heading difference: Intel's worst relations are between scans 70 deg apart;
  // 1.2 rad: 0.0326 m, pi with the ranking below and 0.55 inliers: 0.0307 m (every 2nd scan).
  double pair_yaw_rad_max = 3.15;
  double pair_yaw_weight_m_per_rad = 1.0; // candidates ranked by distance + this x heading difference
  std::int64_t reference_neighbors = 2;   // j-n..j+n in the reference stack
  // Step 3b: candidates and references by co-visibility: earlier-pass key scans within
  // covisibility_radius_m that saw the surfaces scan i sees, at any heading. Mode 0: off
  // (step 3a only); 1: instead of step 3a; 2: after step 3a's, when those gave no edge.
  // Mode 1, 4 m, the pivot alone, stride 2: Intel 0.0315 -> 0.0298 m, fr079 0.0694 -> 0.0681,
  // mit-csail 0.0364 -> 0.0369 (docs/notes-slam-accuracy.md, session 12); mode 2: Intel 0.0306;
  // radius 6 / 8 m: 0.0299.
  std::int64_t covisibility_mode = 1;
  double covisibility_radius_m = 4.0;
  std::int64_t covisibility_stride = 2;   // every k-th key scan is a candidate (1: Intel 0.0298, the same)
  double covisibility_tolerance_m = 0.3;  // a sample is seen when m's range at its bearing is this close
  double covisible_fraction_min = 0.3;    // pivot j: at least this fraction of i's 64 samples seen
  std::int64_t reference_scans_max = 1;   // scans of j's pass in the reference at most (5: Intel 0.0324)
  double reference_path_m_max = 10.0;     // ...within this path length of j
  std::int64_t reference_gain_min = 3;    // a scan joins the reference when it covers this many more samples
  std::int64_t edges_per_scan_max = 2;    // cross-pass edges per matched scan
  std::int64_t candidates_per_scan_max = 4;  // matches tried per scan at most
  double inlier_fraction_min = 0.55;     // a crossing at a large heading difference overlaps less
  double correction_m_max = 0.2;          // the estimate is already good to ~5 cm
  double correction_rad_max = 0.05;
  double information_scale = 1.0;         // multiple of the matcher's information
  // Step 3c: an edge between scans more than opposite_yaw_rad_min apart in heading gets this
  // multiple of its information along scan i's heading (1: off).
  double opposite_along_scale = 1.0;
  double opposite_yaw_rad_min = 2.0;
  std::int64_t rounds = 1;                // steps 3-4 again from the refined estimate
  bool robust = true;                     // step 4 with DCS, else plain LM
  ScanMatchParams matcher;                // correlative search off (see the constructor)
  OptimizerParams optimizer;
  RobustParams robust_params;

  ScanRefinementParams();
  template <class V>
  void VisitFields(V& v);
  bool IsValid(std::string* why) const;
};

// One scan of the log: its laser data (not owned; must outlive RefineScans) and mount.
struct RefinementScan {
  const LaserScan* scan = nullptr;
  MountPose T_base_sensor;
};

struct ScanRefinementStats {
  std::int64_t key_scans = 0;
  std::int64_t sequential_edges = 0;
  std::int64_t candidates = 0;           // pairs matched
  std::int64_t cross_edges = 0;          // matches accepted as edges
  std::int64_t cross_accepted = 0;       // edges the robust optimiser kept (chi2 gate)
  std::int64_t rejected_match = 0;       // failed or not converged
  std::int64_t rejected_inliers = 0;
  std::int64_t rejected_correction = 0;
  std::int64_t optimizer_iterations = 0;  // LM solves of the last LM run of each round
  std::int64_t reweightings = 0;          // DCS reweightings, all rounds
  double chi2_initial = 0.0;
  double chi2_final = 0.0;
  double mean_correction_m = 0.0;        // mean key-scan translation change
  double mean_correction_rad = 0.0;      // mean |heading change|
  std::int64_t cloud_points = 0;         // points held (memory: 16 bytes each plus normals)
  std::int64_t rounds = 0;               // rounds that optimised
  bool applied = false;                  // false: output = input
  std::string failure;                   // why not applied, when it tried
};

// One cross-pass edge of the last round: the two scans (by their stamps) and the match.
struct CrossEdgeRecord {
  TimeUs from_us = 0;       // the earlier pass's scan j
  TimeUs to_us = 0;         // scan i
  double correction_m = 0;  // |translation| of the match's change of the estimate
  double correction_rad = 0;
  double inlier_fraction = 0;
  bool degenerate = false;
};

struct ScanRefinementResult {
  std::vector<StampedPose> trajectory;  // one pose per input scan
  std::vector<CrossEdgeRecord> cross_edges;
  ScanRefinementStats stats;
};

// `trajectory[i]` is scans[i]'s pose (Slam2d::Trajectory()); the sizes must match (checked).
// params must be valid (checked).
ScanRefinementResult RefineScans(const std::vector<StampedPose>& trajectory, const std::vector<RefinementScan>& scans,
                                 const ScanRefinementParams& params);

template <class V>
void ScanRefinementParams::VisitFields(V& v) {
  v.Field("key_distance_m", key_distance_m, "m", "motion from the last key scan that makes a key scan");
  v.Field("key_yaw_rad", key_yaw_rad, "rad", "rotation from the last key scan that makes a key scan");
  v.Field("sequential_sigma_m", sequential_sigma_m, "m", "sequential edge translation sigma, constant part");
  v.Field("sequential_sigma_m_per_m", sequential_sigma_m_per_m, "m/m", "sequential edge translation sigma per metre");
  v.Field("sequential_sigma_rad", sequential_sigma_rad, "rad", "sequential edge yaw sigma, constant part");
  v.Field("sequential_sigma_rad_per_m", sequential_sigma_rad_per_m, "rad/m", "sequential edge yaw sigma per metre");
  v.Field("sequential_sigma_rad_per_rad", sequential_sigma_rad_per_rad, "rad/rad", "sequential edge yaw sigma per radian");
  v.Field("prior_sigma_m", prior_sigma_m, "m", "sigma of each key scan's prior on its input pose; 0 = no priors");
  v.Field("prior_sigma_rad", prior_sigma_rad, "rad", "yaw sigma of each key scan's prior on its input pose");
  v.Field("match_every", match_every, "", "every k-th key scan is matched across passes");
  v.Field("pass_path_m_min", pass_path_m_min, "m", "path length between two scans of different passes");
  v.Field("pair_distance_m_max", pair_distance_m_max, "m", "farthest cross-pass candidate");
  v.Field("pair_yaw_rad_max", pair_yaw_rad_max, "rad", "largest heading difference of a candidate");
  v.Field("pair_yaw_weight_m_per_rad", pair_yaw_weight_m_per_rad, "m/rad", "rank of a candidate: distance plus this times the heading difference");
  v.Field("reference_neighbors", reference_neighbors, "", "key scans either side of j in the reference stack");
  v.Field("covisibility_mode", covisibility_mode, "", "co-visibility candidates: 0 off, 1 instead of distance and heading, 2 when those gave no edge");
  v.Field("covisibility_radius_m", covisibility_radius_m, "m", "co-visibility candidates: earlier-pass key scans within this radius");
  v.Field("covisibility_stride", covisibility_stride, "", "co-visibility candidates: every k-th key scan");
  v.Field("covisibility_tolerance_m", covisibility_tolerance_m, "m", "range difference within which a sample counts as seen by an earlier scan");
  v.Field("covisible_fraction_min", covisible_fraction_min, "", "fewest of scan i's samples an earlier pivot scan must have seen");
  v.Field("reference_scans_max", reference_scans_max, "", "co-visibility reference: scans of the pivot's pass at most");
  v.Field("reference_path_m_max", reference_path_m_max, "m", "co-visibility reference: scans within this path length of the pivot");
  v.Field("reference_gain_min", reference_gain_min, "", "co-visibility reference: newly covered samples for a scan to join");
  v.Field("edges_per_scan_max", edges_per_scan_max, "", "cross-pass edges per matched scan at most");
  v.Field("candidates_per_scan_max", candidates_per_scan_max, "", "cross-pass matches tried per scan at most");
  v.Field("inlier_fraction_min", inlier_fraction_min, "", "fewest fitting points of an accepted match");
  v.Field("correction_m_max", correction_m_max, "m", "largest translation correction of an accepted match");
  v.Field("correction_rad_max", correction_rad_max, "rad", "largest heading correction of an accepted match");
  v.Field("information_scale", information_scale, "", "multiple of the matcher's information on a cross-pass edge");
  v.Field("opposite_along_scale", opposite_along_scale, "", "information along the heading of an edge between opposite headings, multiple");
  v.Field("opposite_yaw_rad_min", opposite_yaw_rad_min, "rad", "heading difference above which opposite_along_scale applies");
  v.Field("rounds", rounds, "", "rounds of matching and optimisation (each from the last's estimate)");
  v.Field("robust", robust, "", "optimise with DCS on the cross-pass edges");
  v.Group("matcher", matcher, "cross-pass scan matcher (slam/scan_matcher.h)");
  v.Group("optimizer", optimizer, "pose graph optimiser (slam/pose_graph_optimizer.h)");
  v.Group("robust_params", robust_params, "robust optimiser (slam/robust_optimizer.h)");
}

}  // namespace adit::slam
