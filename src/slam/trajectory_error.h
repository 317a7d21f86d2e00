// Absolute trajectory error (ATE) of a 2-D trajectory against ground truth, as in J. Sturm,
// N. Engelhard, F. Endres, W. Burgard, D. Cremers, "A benchmark for the evaluation of RGB-D
// SLAM systems", IROS 2012, sec. V-B, in the plane:
//
//   1. Association: each estimated pose is paired with the truth pose at the nearest stamp,
//      if it is within stamp_tolerance_us; an estimated pose with none is counted and the
//      first such stamp reported, never silently dropped. (A truth pose may serve two
//      estimates; with truth at 10 Hz and a tolerance of half its period it rarely does.)
//   2. Alignment: the rigid SE(2) transform T_truth_estimate minimising
//      sum |q_i - T p_i|^2 over the pairs' positions (p estimated, q truth), closed form
//      (B. K. P. Horn, "Closed-form solution of absolute orientation using unit quaternions",
//      JOSA A 4(4), 1987; S. Umeyama, PAMI 13(4), 1991, eq. (40)-(42) without scale): with
//      the centred positions p', q', yaw = atan2(sum p' x q', sum p' . q'), and the
//      translation takes p's centroid onto q's. In 2-D the rotation is an angle, so
//      Umeyama's reflection case cannot arise.
//   3. Errors: per pair, |q - T p| in metres and the wrapped heading difference; RMSE, mean,
//      median and max of the translational error, RMS of the heading error, and the error
//      of the last pair (the final pose).
//
// Three figures are given, differing only in T_truth_estimate: aligned (the least-squares
// fit of step 2: the SLAM frame's arbitrary choice removed, and some drift with it);
// anchored (T = truth(first) * estimate(first)^-1: the frames tied at the first pair, as a
// robot that knows its start pose would see its error); unaligned (T = identity, meaningful
// when both start at the same origin, e.g. the simulator's drift scenarios starting at
// (0, 0, 0); the simulator's truth is in the world frame, so a floor-plan start elsewhere
// makes this figure the start offset).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/pose2.h"
#include "base/time.h"
#include "io/map_writers.h"

namespace adit::slam {

struct TrajectoryErrorParams {
  // Nearest-stamp association window (step 1). 50 ms: half the simulator truth's 10 Hz
  // period, so every estimated pose inside the truth's time span finds one.
  TimeUs stamp_tolerance_us = 50'000;

  bool IsValid(std::string* why) const;
};

// One estimated pose and its truth (step 1).
struct PosePair {
  Pose2 T_map_base_estimated;
  Pose2 T_world_base_truth;
  TimeUs time_us = 0;          // the estimate's stamp
  TimeUs stamp_offset_us = 0;  // truth stamp - estimate stamp
};

struct AssociationResult {
  std::vector<PosePair> pairs;          // in the estimate's time order
  std::int64_t unmatched = 0;           // estimated poses without truth within tolerance
  TimeUs first_unmatched_time_us = 0;   // meaningful when unmatched > 0
  TimeUs stamp_offset_us_max = 0;       // largest |offset| among the pairs
};

// Step 1. Neither input need be sorted (sorted copies are used).
AssociationResult AssociateByStamp(const std::vector<StampedPose>& estimated,
                                   const std::vector<StampedPose>& truth,
                                   const TrajectoryErrorParams& params);

// Step 2: the transform taking estimated positions onto truth positions (identity for no
// pairs; for one pair, or all positions equal, a pure translation).
Pose2 AlignPositionsSe2(const std::vector<PosePair>& pairs);

// The transform that puts the first pair's estimated pose exactly on its truth pose
// (identity for no pairs).
Pose2 AnchorAtFirstPair(const std::vector<PosePair>& pairs);

// Step 3, for one choice of T_truth_estimate.
struct AbsoluteErrorFigures {
  double translation_rmse_m = 0.0;
  double translation_mean_m = 0.0;
  double translation_median_m = 0.0;  // mean of the two middle values for an even count
  double translation_max_m = 0.0;
  double heading_rms_deg = 0.0;
  double final_translation_m = 0.0;   // of the last pair
  double final_heading_deg = 0.0;     // signed, estimate - truth, wrapped
};

AbsoluteErrorFigures AbsoluteErrors(const std::vector<PosePair>& pairs, const Pose2& T_truth_estimate);

struct TrajectoryErrorResult {
  std::int64_t estimated_poses = 0;
  std::int64_t truth_poses = 0;
  AssociationResult association;
  Pose2 T_truth_estimate;           // step 2
  Pose2 T_truth_estimate_anchored;  // AnchorAtFirstPair
  AbsoluteErrorFigures aligned;     // with T_truth_estimate
  AbsoluteErrorFigures anchored;    // with T_truth_estimate_anchored
  AbsoluteErrorFigures unaligned;   // with the identity
};

// Steps 1-3.
TrajectoryErrorResult EvaluateTrajectory(const std::vector<StampedPose>& estimated,
                                         const std::vector<StampedPose>& truth,
                                         const TrajectoryErrorParams& params);

}  // namespace adit::slam
