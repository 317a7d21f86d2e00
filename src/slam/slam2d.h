// 2-D SLAM from a horizontal laser and (optionally) wheel odometry: scan-to-recent-scans
// matching, local maps every local_map_distance_m of motion as the vertices of a pose graph,
// loop closure between local maps, and pose graph optimisation at fixed points. A pure class:
// no clock, file, thread or randomness; every loop bounded by its params; the same calls give
// the same numbers. docs/slam2d.md has the model; the sources are the Groundhog papers
// (Thrun et al., ICRA 2003, sec. II-A: scan matching against recent scans; local maps and
// consistency constraints between them, solved as a Gaussian pose graph, eq. (1)-(2)).
//
// Per scan (AddScan):
//   1. Guess: the odometry increment since the previous scan; without odometry, the
//      median of the last three scans' increments (constant velocity).
//   2. Match the scan against the last recent_scans key scans stacked in the newest key
//      scan's frame. A failed match falls back on the guess and is flagged. Without
//      odometry a failed or poor match is first searched again, wide in yaw, around the
//      newest key scan, and a failed scan never becomes a key scan -- except, from the
//      second failure in a row on, one placed by a match against the previous scan alone.
//   3. Key scan: when the scan moved key_distance_m or turned key_yaw_rad from the last key
//      scan it joins the recent scans and the current local map's points.
//   4. Local map: when the current map spans local_map_distance_m of path (or holds
//      local_map_key_scans_max key scans), the scan anchors a new one; a vertex and a
//      consecutive edge join the graph.
//   5. Loop closure for the map just finished (slam/loop_closure.h); each accepted closure
//      re-optimises the graph (Levenberg-Marquardt, CHOLMOD), never in the background.
// At the end of a log (Finish): the open local map is finished like the others, its loop
// candidates are tried, and the graph is optimised once more. Without it a route that ends
// where it began is never closed: the map holding its end is never finished.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "base/frame.h"
#include "base/pose2.h"
#include "base/time.h"
#include "io/map_writers.h"
#include "slam/local_map.h"
#include "slam/loop_closure.h"
#include "slam/pose_graph.h"
#include "slam/pose_graph_optimizer.h"
#include "slam/scan_matcher.h"

namespace adit::slam {

struct Slam2dParams {
  bool use_odometry = true;                // false: ignore AddOdometry (must work without)
  std::int64_t recent_scans = 5;           // key scans stacked as the matching reference
  // Each key scan's line normals fitted on its own points (FitScanLines), then stacked; off:
  // fitted on the stack, whose dense, noisy neighbourhoods fail the line test and pull each
  // scan back onto the older key scans' samples (docs/notes-sim-slam.md, session 10).
  bool reference_normals_per_scan = false;
  // With reference_normals_per_scan: a key scan's normal neighbourhood grows until it spans
  // this much (FitScanLines' span_m_min); 0: normal_neighbors points, however close.
  double reference_normal_span_m = 0.0;
  // Scan-to-local-map matching (Cartographer's scan-to-submap idea; session 12, off by
  // default): the key scans that left the recent_scans window, up to reference_map_scans of
  // them, stay in the reference as one voxel grid in the front end's frame, one point per
  // voxel of edge reference_map_voxel_m at the mean of the points in it (the range noise
  // of walls seen from several poses averages out, and the neighbours a normal is fitted on
  // span the wall, not a blob of samples). Only voxels within reference_map_range_m of the
  // newest key scan join; the grid's points and normals are refreshed every
  // reference_map_every key scans (the recent key scans stay exact at every key scan).
  // 0 scans: off (the reference is the recent key scans alone).
  std::int64_t reference_map_scans = 0;
  double reference_map_voxel_m = 0.05;
  double reference_map_range_m = 15.0;
  std::int64_t reference_map_every = 5;
  // The map's means and the recent key scans in one cloud whose normals are fitted together
  // (one neighbour search per point, not three), instead of each part's lines fitted on its
  // own; only with reference_map_every 1 and stacked normals.
  bool reference_map_joint_normals = false;
  double key_distance_m = 0.1;             // motion that makes a new key scan...
  double key_yaw_rad = 0.05;               // ...or this rotation (~3 degrees)
  double guess_speed_mps_max = 2.0;        // without odometry: the constant-velocity guess's bound
  // Without odometry, the constant-velocity guess is the per-component median of the last
  // guess_median_scans increments, not the last one alone: one glitch scan (Intel: a scan
  // 30-45 degrees off between two on course) or one wrong match is not repeated. 1: the last.
  std::int64_t guess_median_scans = 3;
  // Without odometry, a failed or poor match (inlier share below the matcher's
  // poor_fit_inlier_fraction) is retried once from a correlative search centred on
  // the newest key scan (zero motion from it), over +-relocalize_yaw_rad and
  // +-relocalize_xy_m: the constant-velocity guess is wrong exactly when the motion changed
  // (a turn reversing, a stop), and repeating a failed guess scan after scan runs away
  // (fr-clinic, Intel: docs/notes-slam-accuracy.md, session 11). 0: no retry.
  double relocalize_yaw_rad = 1.5;
  double relocalize_xy_m = 0.6;
  // Without odometry, a scan whose match failed joins neither the matching reference nor the
  // local map: its pose is only the guess, and as a key scan it would misplace the reference
  // every later scan is matched against.
  bool skip_failed_key_scans = true;
  // Without odometry, a match still fitting poorly (inlier share below
  // matcher.poor_fit_inlier_fraction) that lands farther than poor_jump_m from the guess
  // counts as failed: the guess is used instead. 0: off.
  double poor_jump_m = 0.3;
  // Without odometry, from the scan_to_scan_streak_min-th failed match in a row on, the scan
  // is matched against the previous scan alone (a correlative search over the re-search's
  // window around the guess, then ICP, counting inliers within scan_to_scan_inlier_distance_m);
  // if that fits at least scan_to_scan_inliers_min of its points, is not degenerate and is no
  // faster than guess_speed_mps_max, the scan's pose is the previous pose times that step
  // instead of the guess, and (scan_to_scan_key_scans) it may become a key scan, so the
  // reference follows the robot through the streak. A streak's guess is the median of
  // increments that are themselves guesses: it freezes the last motion, and a turn begun or
  // ended inside the streak is lost (fr-clinic: docs/notes-slam-accuracy.md, session 12).
  // A streak of one is left alone: a lone failed scan (Intel's glitch scans, the simulator's)
  // is better placed by the guess than chained on.
  bool scan_to_scan_fallback = true;
  std::int64_t scan_to_scan_streak_min = 2;
  double scan_to_scan_inliers_min = 0.4;
  double scan_to_scan_inlier_distance_m = 0.2;  // 0: the matcher's inlier_distance_m
  bool scan_to_scan_key_scans = true;
  // Without odometry, a degenerate match whose weakest direction turns (|yaw component| of the
  // unit eigenvector, scaled coordinates, >= degenerate_turn_share) is redone from the guess
  // without its turn, and kept if its inlier share is within degenerate_turn_inliers_slack.
  // 0: off.
  double degenerate_turn_share = 0.0;
  double degenerate_turn_inliers_slack = 0.02;
  // Path length of one local map: the (and the paper's) 5 m. Shorter maps measured
  // better on the real logs (session 10, with the loop and odometry-edge settings of
  // fixtures/params/slam-2.5m-maps.yaml: Intel 0.0455 -> 0.0370 m, fr079 0.0704 -> 0.0666,
  // bruceton ATE 0.344 -> 0.285), but fr-clinic turns chaotic with the length (0.13 m at 2.5,
  // 0.88 at 2.75): `adit map --params` selects them (docs/notes-slam-accuracy.md, session 10).
  double local_map_distance_m = 5.0;
  std::int64_t local_map_key_scans_max = 200;  // bounds a map's points when turning on the spot
  double local_map_voxel_m = 0.05;         // thinning of a finished map's points
  std::int64_t local_map_points_max = 4000;   // points kept per local map: memory per km bounded
  double local_map_range_m_max = 30.0;     // farther returns are too sparse to align maps
  double edge_sigma_m = 0.02;              // consecutive edge: translation sigma at 0 m ...
  double edge_sigma_m_per_m = 0.01;        // ... growing 1 % of the map's path length
  double edge_sigma_rad = 0.005;           // consecutive edge: yaw sigma at 0 m ...
  double edge_sigma_rad_per_m = 0.002;     // ... growing with path length
  // Odometry as the matcher's prior (MatchScansWithPrior): the increment since the previous
  // scan with these sigmas, so along a direction the scan does not fix (a corridor's axis)
  // the motion is odometry's, and elsewhere the two are weighed.
  bool odometry_prior = true;
  double odometry_sigma_m = 0.005;         // per scan, constant part (per axis)
  double odometry_sigma_m_per_m = 0.05;    // ... plus 5 % of the step's length
  double odometry_sigma_rad = 0.002;       // per scan, constant part
  // Heading: held by odometry at rest, free within centimetres of motion (0.5 rad at 5 cm).
  // The Intel log's odometry heading is poor: a firm heading prior (0.02 rad/m) gave 5.9 m
  // there, translation only 0.045 m (docs/notes-slam-accuracy.md).
  double odometry_sigma_rad_per_m = 10.0;  // ... plus this per metre of the step
  double odometry_sigma_rad_per_rad = 0.05;  // ... plus 5 % of the step's turn
  // Odometry calibrated online: how well the odometry agrees with the scan's own answer on
  // well-constrained scans decides how much its prior weighs. The odometry of the four
  // benchmark logs differs by an order of magnitude (heading per scan: fr-clinic ~2 mrad,
  // Intel and fr079 ~20 mrad), so one fixed noise model cannot fit them all.
  // Off by default: measured (docs/notes-slam-accuracy.md, session 4) it gave Intel 0.043 m
  // (0.048 off) but fr079 0.111 (0.071 off), mit-csail and fr-clinic unchanged, and on the
  // synthetic ring 13 cm instead of 5.
  bool odometry_calibration = false;
  std::int64_t calibration_scans = 100;      // window of well-constrained scans compared
  std::int64_t calibration_scans_min = 25;   // fewer: the loose model above is used
  double calibration_eigen_min = 0.05;       // weakest per-row eigenvalue of a usable scan
  double calibration_inliers_min = 0.8;      // inlier fraction of a usable scan
  double calibrated_sigma_rad_per_m = 0.02;  // firm heading model the scale multiplies
  // Not below 1 by default: fr-clinic's odometry errs ~1.5 mrad a 0.3 m step, a quarter of
  // the firm model, and a floor of 0.2 gave fr-clinic 1.06 m (2.08 at 1), but mit-csail
  // 0.064 (0.038) and on the synthetic ring a prior firmer than the exact scans broke the
  // trajectory bound (0.26 m): the scan's weight against the prior (prior_row_sigma_m) is a
  // fudge, so a prior firmer than the firm model is not to be trusted.
  double calibration_scale_min = 1.0;        // smallest sigma multiple
  double calibration_scale_max = 500.0;      // largest sigma multiple (500 x 0.02 = 10 rad/m)
  // Odometry's heading bias (unequal wheels: a turn per metre driven, Borenstein's UMBmark)
  // is estimated too, as the median disagreement per metre of the window's moving scans, and
  // taken out of the guess: a bias is not noise, and a firm prior would pass it on.
  bool calibrate_heading_bias = true;
  double calibration_step_m_min = 0.02;      // a moving scan, for the bias per metre
  // Odometry as its own consecutive edge between local maps (docs/slam2d.md, "Odometry
  // edges"), alongside the scan chain's: its measurement is odometry's increment between the
  // two anchor scans, its covariance the log's own, estimated online as the robust spread
  // of odometry's disagreement with the scan chain over the links so far (per metre of
  // path: sigma^2 = q L). The disagreement holds both sides' errors, so it bounds odometry's
  // from above: good odometry (fr-clinic: ~1 mrad/m) holds the heading the scan chain lets
  // drift, poor odometry (Intel, fr079) is weak. The new vertex starts at the fusion of the
  // two edges (the optimum of the chain), so the graph follows it without an optimisation.
  bool odometry_edges = true;
  std::int64_t odometry_edge_links_min = 5;   // measured links before odometry edges are added
  std::int64_t odometry_edge_window = 50;     // newest links in the spread estimate
  double odometry_edge_length_m_min = 1.0;    // path length floor of the per-metre normalisation
  double odometry_edge_sigma_m = 0.01;        // constant part (per axis), added in quadrature
  double odometry_edge_sigma_rad = 0.002;     // constant part, added in quadrature
  // Below 1: the disagreement holds the scan chain's error too, so odometry's own is
  // smaller; 0.35 gives it ~1/8 of the disagreement's variance. Measured (one run each,
  // docs/notes-slam-accuracy.md, session 9): fr-clinic 1.53 / 0.77 / 0.67 / 0.64 m at
  // 1 / 0.5 / 0.35 / 0.25, the other three logs within 2 % of no odometry edges at 0.35.
  // With 2.5 m maps (session 10) more, shorter links pass more of the chain's heading error
  // on: fr-clinic 0.649 / 0.394 m at 0.35 / 0.25 (3 candidates), 0.133 / 0.153 / 0.153 m at
  // 0.22 / 0.18 / 0.15 (2 candidates);
  // the floor does not bind on Intel, fr079, mit-csail (identical outputs at 0.18 and 0.35).
  double odometry_edge_scale = 0.35;          // sigma multiple of the measured spread (0.22 with 2.5 m maps)
  // Heading only by default: odometry's translation error between two anchors is mostly its
  // heading error carried along the path (lateral, correlated with the heading), which a
  // diagonal covariance cannot say; on the synthetic ring with a 0.03 rad/m heading bias the
  // translation part moved the trajectory 5 -> 26 cm. Off, the edge's translation sigma is
  // odometry_edge_loose_sigma_m.
  bool odometry_edge_translation = false;
  // Experiment (session 9, off): the front end's heading prior per scan from the same
  // measured spread (per-metre variance after the chain's share, floored as above) instead of
  // odometry_sigma_rad_per_m, once the odometry edges have their links.
  bool odometry_prior_from_links = false;
  double odometry_edge_loose_sigma_m = 1000.0;
  ScanMatchParams matcher;                 // scan-to-recent-scans matching
  LoopClosureParams loop_closure;
  OptimizerParams optimizer;

  template <class V>
  void VisitFields(V& v) {
    v.Field("use_odometry", use_odometry, "", "use wheel odometry as the matching guess");
    v.Field("recent_scans", recent_scans, "", "key scans stacked as the matching reference");
    v.Field("reference_normals_per_scan", reference_normals_per_scan, "", "fit each key scan's line normals on its own points before stacking");
    v.Field("reference_normal_span_m", reference_normal_span_m, "m", "per-scan normals: smallest span of a normal's neighbourhood; 0 = normal_neighbors points");
    v.Field("reference_map_scans", reference_map_scans, "", "older key scans kept in the reference as a voxel-mean map; 0 = off");
    v.Field("reference_map_voxel_m", reference_map_voxel_m, "m", "voxel edge of the reference map (one mean point per voxel)");
    v.Field("reference_map_range_m", reference_map_range_m, "m", "reference map points kept within this of the newest key scan");
    v.Field("reference_map_every", reference_map_every, "", "key scans between refreshes of the reference map's points and normals");
    v.Field("reference_map_joint_normals", reference_map_joint_normals, "", "reference map: normals fitted on the map's means and the recent key scans together (every 1 only)");
    v.Field("guess_speed_mps_max", guess_speed_mps_max, "m/s", "bound of the constant-velocity guess (no odometry); 0 = none");
    v.Field("guess_median_scans", guess_median_scans, "", "no odometry: the guess is the median of this many last increments");
    v.Field("relocalize_yaw_rad", relocalize_yaw_rad, "rad", "no odometry: yaw half-window of the re-search after a failed or poor match; 0 = none");
    v.Field("relocalize_xy_m", relocalize_xy_m, "m", "no odometry: x-y half-window of the re-search after a failed or poor match");
    v.Field("poor_jump_m", poor_jump_m, "m", "no odometry: a poor match farther than this from the guess fails; 0 = never");
    v.Field("scan_to_scan_fallback", scan_to_scan_fallback, "", "no odometry: deep in a failure streak, match the previous scan alone");
    v.Field("scan_to_scan_streak_min", scan_to_scan_streak_min, "", "no odometry: the previous-scan match from this many failed matches in a row");
    v.Field("scan_to_scan_inliers_min", scan_to_scan_inliers_min, "", "no odometry: inlier share the previous-scan match needs");
    v.Field("scan_to_scan_inlier_distance_m", scan_to_scan_inlier_distance_m, "m", "no odometry: inlier distance of the previous-scan match; 0 = the matcher's");
    v.Field("scan_to_scan_key_scans", scan_to_scan_key_scans, "", "no odometry: a scan placed by the previous scan may become a key scan");
    v.Field("degenerate_turn_share", degenerate_turn_share, "", "no odometry: a degenerate match turning this much along its weak direction is redone without the guess's turn; 0 = off");
    v.Field("degenerate_turn_inliers_slack", degenerate_turn_inliers_slack, "", "no odometry: inlier share the turn-free redo may lose");
    v.Field("skip_failed_key_scans", skip_failed_key_scans, "", "no odometry: a failed match never becomes a key scan");
    v.Field("key_distance_m", key_distance_m, "m", "motion from the last key scan that makes a key scan");
    v.Field("key_yaw_rad", key_yaw_rad, "rad", "rotation from the last key scan that makes a key scan");
    v.Field("local_map_distance_m", local_map_distance_m, "m", "path length of one local map");
    v.Field("local_map_key_scans_max", local_map_key_scans_max, "", "key scans per local map at most");
    v.Field("local_map_voxel_m", local_map_voxel_m, "m", "voxel thinning a finished local map");
    v.Field("local_map_points_max", local_map_points_max, "", "points kept per local map");
    v.Field("local_map_range_m_max", local_map_range_m_max, "m", "farthest return kept in a local map");
    v.Field("edge_sigma_m", edge_sigma_m, "m", "consecutive edge translation sigma, constant part");
    v.Field("edge_sigma_m_per_m", edge_sigma_m_per_m, "m/m", "consecutive edge translation sigma per metre");
    v.Field("edge_sigma_rad", edge_sigma_rad, "rad", "consecutive edge yaw sigma, constant part");
    v.Field("edge_sigma_rad_per_m", edge_sigma_rad_per_m, "rad/m", "consecutive edge yaw sigma per metre");
    v.Field("odometry_prior", odometry_prior, "", "odometry's increment is the matcher's prior");
    v.Field("odometry_sigma_m", odometry_sigma_m, "m", "odometry increment translation sigma, constant part");
    v.Field("odometry_sigma_m_per_m", odometry_sigma_m_per_m, "m/m", "odometry translation sigma per metre of step");
    v.Field("odometry_sigma_rad", odometry_sigma_rad, "rad", "odometry increment yaw sigma, constant part");
    v.Field("odometry_sigma_rad_per_m", odometry_sigma_rad_per_m, "rad/m", "odometry yaw sigma per metre of step");
    v.Field("odometry_sigma_rad_per_rad", odometry_sigma_rad_per_rad, "rad/rad", "odometry yaw sigma per radian of turn");
    v.Field("odometry_calibration", odometry_calibration, "", "scale the odometry prior by its agreement with good scans");
    v.Field("calibration_scans", calibration_scans, "", "well-constrained scans in the calibration window");
    v.Field("calibration_scans_min", calibration_scans_min, "", "scans needed before the calibration is used");
    v.Field("calibration_eigen_min", calibration_eigen_min, "", "weakest per-row eigenvalue of a calibration scan");
    v.Field("calibration_inliers_min", calibration_inliers_min, "", "inlier fraction of a calibration scan");
    v.Field("calibrated_sigma_rad_per_m", calibrated_sigma_rad_per_m, "rad/m", "heading sigma per metre that the calibrated scale multiplies");
    v.Field("calibration_scale_min", calibration_scale_min, "", "smallest multiple of the firm odometry sigmas");
    v.Field("calibration_scale_max", calibration_scale_max, "", "largest multiple of the firm odometry sigmas");
    v.Field("calibrate_heading_bias", calibrate_heading_bias, "", "estimate odometry's heading bias per metre and remove it");
    v.Field("calibration_step_m_min", calibration_step_m_min, "m", "shortest step used for the heading bias");
    v.Field("odometry_edges", odometry_edges, "", "odometry's increment as a second consecutive edge between local maps");
    v.Field("odometry_edge_links_min", odometry_edge_links_min, "", "links measured before odometry edges are added");
    v.Field("odometry_edge_window", odometry_edge_window, "", "newest links in odometry's spread estimate");
    v.Field("odometry_edge_length_m_min", odometry_edge_length_m_min, "m", "path length floor of the per-metre spread");
    v.Field("odometry_edge_sigma_m", odometry_edge_sigma_m, "m", "odometry edge translation sigma, constant part");
    v.Field("odometry_edge_sigma_rad", odometry_edge_sigma_rad, "rad", "odometry edge yaw sigma, constant part");
    v.Field("odometry_edge_scale", odometry_edge_scale, "", "odometry edge sigma multiple of the measured spread");
    v.Field("odometry_edge_translation", odometry_edge_translation, "", "odometry edges constrain translation too (else heading only)");
    v.Field("odometry_prior_from_links", odometry_prior_from_links, "", "front-end heading prior from the odometry edges' measured spread");
    v.Field("odometry_edge_loose_sigma_m", odometry_edge_loose_sigma_m, "m", "translation sigma of a heading-only odometry edge");
    v.Group("matcher", matcher, "scan-to-recent-scans matcher (slam/scan_matcher.h)");
    v.Group("loop_closure", loop_closure, "loop closure between local maps (slam/loop_closure.h)");
    v.Group("optimizer", optimizer, "pose graph optimiser (slam/pose_graph_optimizer.h)");
  }
  bool IsValid(std::string* why) const;
};

// What one AddScan did.
struct Slam2dUpdate {
  Pose2 T_map_base;                 // the scan's pose, corrected by the graph as it stands
  bool matched = false;             // the scan matcher's result was used
  bool odometry_fallback = false;   // matching failed: the guess (odometry or velocity) was used
  bool degenerate = false;          // the match left a direction unconstrained
  bool new_local_map = false;       // this scan anchors a new local map
  std::int64_t loop_closures = 0;   // loop edges accepted at this scan
  bool optimized = false;           // the graph was re-optimised at this scan
};

struct LoopClosureEvent {
  TimeUs time_us = 0;
  std::int64_t old_map = 0;
  std::int64_t new_map = 0;
  double inlier_fraction = 0.0;
  double chi2 = 0.0;        // the edge's chi2 at the re-optimised graph
  bool accepted = false;
  std::string reason;       // why rejected
};

struct Slam2dStats {
  std::int64_t scans = 0;
  std::int64_t matched = 0;
  std::int64_t fallbacks = 0;
  std::int64_t relocalizations = 0;  // no odometry: failed or poor matches searched again (relocalize_*)
  std::int64_t relocalized = 0;      // ... of which the wide search matched
  std::int64_t scan_to_scan = 0;     // no odometry: failed scans placed by the previous scan (scan_to_scan_*)
  std::int64_t degenerate = 0;
  std::int64_t local_maps = 0;
  std::int64_t loop_candidates = 0;
  std::int64_t loop_closures = 0;
  std::int64_t optimizations = 0;
  double heading_scale = 0.0;      // latest calibrated heading sigma multiple (0: not yet)
  double heading_bias_rad_per_m = 0.0;  // latest odometry heading bias (subtracted from the guess)
  double translation_scale = 0.0;  // latest calibrated translation sigma multiple
  std::int64_t odometry_edges = 0;           // odometry edges in the graph
  double odometry_edge_sigma_rad_per_sqrt_m = 0.0;  // latest heading spread (sqrt q)
  double odometry_edge_sigma_m_per_sqrt_m = 0.0;    // latest translation spread per axis
};

class Slam2d {
 public:
  explicit Slam2d(const Slam2dParams& params);  // params must be valid (checked)

  // Wheel odometry T_odom_base; only differences matter. Times must not decrease.
  void AddOdometry(TimeUs time_us, const Odometry& odometry);

  // One horizontal laser scan with its mount. Times must not decrease.
  Slam2dUpdate AddScan(TimeUs time_us, const LaserScan& scan, const MountPose& T_base_sensor);

  // The end of the log: finishes the open local map (thinned like any other), matches its loop
  // candidates (step 5) and optimises the graph once more. Trajectory() then moves the last
  // map's scans with their optimised anchor, like every other map's. Returns the loop edges
  // accepted. AddScan after Finish is a checked error; a second Finish does nothing.
  std::int64_t Finish();
  bool finished() const { return finished_; }

  // The latest pose T_map_base (identity before the first scan).
  Pose2 T_map_base() const;

  // Every scan's time and pose = optimised anchor of its local map * its pose in the anchor.
  std::vector<StampedPose> Trajectory() const;

  // The graph of local maps (vertex i = local map i, ids 0..n-1), at the latest optimum.
  const PoseGraph& graph() const { return graph_; }
  const std::vector<LocalMap>& local_maps() const { return maps_; }
  const std::vector<LoopClosureEvent>& loop_closure_events() const { return loop_events_; }
  const Slam2dStats& stats() const { return stats_; }
  const Slam2dParams& params() const { return params_; }

 private:
  struct KeyScan {
    Pose2 T_front_base;
    PointCloud2 cloud_base;
    ScanLines lines_base;  // its own line normals (reference_normals_per_scan), else empty
  };
  struct ScanRecord {
    TimeUs time_us = 0;
    std::int64_t map = 0;
    Pose2 T_anchor_base;
  };

  Pose2 GuessIncrement(TimeUs time_us) const;
  bool GuessFromOdometry() const { return odom_latest_ && odom_at_previous_scan_; }
  Matrix3 OdometryInformation(const Pose2& increment) const;
  void Calibrate(const Pose2& odometry_increment, const Pose2& scan_increment, const ScanMatchResult& match);
  double FirmSigmaM(const Pose2& increment) const;
  double FirmSigmaRad(const Pose2& increment) const;
  void RebuildReference();
  void AddToReferenceMap(const KeyScan& key, double sign);
  void RefreshReferenceMap();
  bool IsKeyScan(const Pose2& T_front_base) const;
  void AddKeyScan(const Pose2& T_front_base, const PointCloud2& cloud_base);
  void StartLocalMap(TimeUs time_us, const Pose2& T_front_base);
  void FinishLocalMap(LocalMap* map) const;
  std::int64_t CloseLoops(TimeUs time_us, std::int64_t new_map, bool* optimized);
  PointCloud2 LoopReference(std::int64_t old_map, std::int64_t new_map) const;
  bool TryLoopEdge(const GraphEdge& edge, LoopClosureEvent* event);
  GraphEdge ConsecutiveEdge(const LocalMap& from, const LocalMap& to) const;
  Pose2 AnchorPose(std::int64_t map) const;
  Pose2 AddOdometryEdge(const GraphEdge& scan_edge, double length_m);

  Slam2dParams params_;
  // Odometry: the latest reading, and the one in force at the previous scan.
  std::optional<Pose2> odom_latest_;
  std::optional<Pose2> odom_at_previous_scan_;
  // Front end (scan matching), in its own uncorrected frame.
  std::optional<Pose2> T_front_previous_;
  Pose2 increment_previous_;       // T_prev_scan, for the constant-velocity guess
  std::deque<Pose2> increments_recent_;  // the last guess_median_scans increments (no odometry)
  std::int64_t failed_streak_ = 0;  // consecutive scans whose match failed (or was a poor jump)
  PointCloud2 cloud_previous_;      // the previous scan's points (no odometry, scan_to_scan_fallback)
  std::deque<KeyScan> key_scans_;  // newest at the back, at most recent_scans
  PointCloud2 reference_;          // key scans in the newest key scan's frame
  // reference_ prepared for matching (tree, normals): it changes only at key scans, and
  // most scans are not key scans.
  std::optional<ScanReference> reference_model_;
  // Reference map (reference_map_scans > 0): the key scans older than the recent window,
  // oldest first, and the voxel sums of their points in the front end's frame (an ordered
  // map: iteration order is the voxels' integer order, never a hash's); the lines fitted on
  // the voxel means at the last refresh, in the front end's frame.
  struct VoxelSum {
    Eigen::Vector2d sum_m = Eigen::Vector2d::Zero();
    std::int64_t count = 0;
  };
  std::deque<KeyScan> map_key_scans_;
  std::map<std::pair<std::int64_t, std::int64_t>, VoxelSum> map_voxels_;
  ScanLines map_lines_front_;
  PointCloud2 map_means_front_;  // reference_map_joint_normals: the means, without lines
  std::int64_t key_scans_since_map_refresh_ = 0;
  // Back end.
  std::vector<LocalMap> maps_;
  PoseGraph graph_;
  std::vector<ScanRecord> scans_;
  std::vector<LoopClosureEvent> loop_events_;
  Slam2dStats stats_;
  bool finished_ = false;  // Finish was called
  // Calibration (odometry_calibration): squared normalised disagreements of odometry with
  // the scan's own answer, per axis group, over the last calibration_scans usable scans
  // (ring buffers, oldest overwritten).
  std::vector<double> heading_z2_;
  std::vector<double> translation_z2_;
  std::vector<double> heading_bias_rad_per_m_;  // disagreement per metre of moving scans
  std::size_t bias_next_ = 0;
  std::size_t calibration_next_ = 0;
  // Odometry edges: odometry at each local map's anchor scan (by map index; nullopt when
  // none yet), and the links' squared disagreements per metre (ring buffers).
  std::vector<std::optional<Pose2>> odom_at_anchor_;
  std::vector<double> link_heading_q_;
  std::vector<double> link_translation_q_;
  std::size_t link_next_ = 0;
  double odometry_heading_variance_per_m_ = 0.0;  // odometry's share per metre (0: not yet)
};

}  // namespace adit::slam
