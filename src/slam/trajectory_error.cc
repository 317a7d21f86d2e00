#include "slam/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace adit::slam {
namespace {

constexpr double kDegPerRad = 57.29577951308232;

std::vector<StampedPose> SortedByTime(const std::vector<StampedPose>& poses) {
  std::vector<StampedPose> sorted = poses;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.time_us < b.time_us; });
  return sorted;
}

// The truth pose nearest `time_us` (the earlier one on a tie), or nullptr past the tolerance.
const StampedPose* Nearest(const std::vector<StampedPose>& sorted, TimeUs time_us, TimeUs tolerance_us) {
  auto it = std::lower_bound(sorted.begin(), sorted.end(), time_us,
                             [](const StampedPose& p, TimeUs t) { return p.time_us < t; });
  const StampedPose* best = nullptr;
  if (it != sorted.end()) best = &*it;
  if (it != sorted.begin()) {
    const StampedPose* before = &*(it - 1);
    if (best == nullptr || time_us - before->time_us <= best->time_us - time_us) best = before;
  }
  if (best == nullptr || std::llabs(best->time_us - time_us) > tolerance_us) return nullptr;
  return best;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

bool TrajectoryErrorParams::IsValid(std::string* why) const {
  if (stamp_tolerance_us < 0) {
    if (why != nullptr) *why = "stamp_tolerance_us must be >= 0";
    return false;
  }
  return true;
}

AssociationResult AssociateByStamp(const std::vector<StampedPose>& estimated,
                                   const std::vector<StampedPose>& truth,
                                   const TrajectoryErrorParams& params) {
  const std::vector<StampedPose> estimated_sorted = SortedByTime(estimated);
  const std::vector<StampedPose> truth_sorted = SortedByTime(truth);
  AssociationResult result;
  for (const StampedPose& pose : estimated_sorted) {
    const StampedPose* match = Nearest(truth_sorted, pose.time_us, params.stamp_tolerance_us);
    if (match == nullptr) {
      if (result.unmatched == 0) result.first_unmatched_time_us = pose.time_us;
      ++result.unmatched;
      continue;
    }
    const TimeUs offset_us = match->time_us - pose.time_us;
    result.pairs.push_back({pose.T_map_base, match->T_map_base, pose.time_us, offset_us});
    result.stamp_offset_us_max = std::max<TimeUs>(result.stamp_offset_us_max, std::llabs(offset_us));
  }
  return result;
}

Pose2 AlignPositionsSe2(const std::vector<PosePair>& pairs) {
  if (pairs.empty()) return Pose2{};
  const double n = static_cast<double>(pairs.size());
  double px = 0.0, py = 0.0, qx = 0.0, qy = 0.0;
  for (const PosePair& pair : pairs) {
    px += pair.T_map_base_estimated.x_m;
    py += pair.T_map_base_estimated.y_m;
    qx += pair.T_world_base_truth.x_m;
    qy += pair.T_world_base_truth.y_m;
  }
  px /= n, py /= n, qx /= n, qy /= n;
  // Cross and dot sums of the centred positions: the 2-D form of Umeyama's SVD of the
  // cross-covariance; the minimiser of sum |q' - R p'|^2 is the angle of sum (p' . q', p' x q').
  double dot = 0.0, cross = 0.0;
  for (const PosePair& pair : pairs) {
    const double ax = pair.T_map_base_estimated.x_m - px, ay = pair.T_map_base_estimated.y_m - py;
    const double bx = pair.T_world_base_truth.x_m - qx, by = pair.T_world_base_truth.y_m - qy;
    dot += ax * bx + ay * by;
    cross += ax * by - ay * bx;
  }
  const double yaw_rad = (dot == 0.0 && cross == 0.0) ? 0.0 : std::atan2(cross, dot);
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  // The translation takes the rotated estimated centroid onto the truth centroid.
  return Pose2{qx - (c * px - s * py), qy - (s * px + c * py), yaw_rad};
}

Pose2 AnchorAtFirstPair(const std::vector<PosePair>& pairs) {
  if (pairs.empty()) return Pose2{};
  return pairs.front().T_world_base_truth * pairs.front().T_map_base_estimated.Inverse();
}

AbsoluteErrorFigures AbsoluteErrors(const std::vector<PosePair>& pairs, const Pose2& T_truth_estimate) {
  AbsoluteErrorFigures figures;
  if (pairs.empty()) return figures;
  std::vector<double> errors_m;
  errors_m.reserve(pairs.size());
  double squares_m2 = 0.0, sum_m = 0.0, heading_squares_rad2 = 0.0;
  double last_heading_rad = 0.0;
  for (const PosePair& pair : pairs) {
    const Pose2 T_truth_base = T_truth_estimate * pair.T_map_base_estimated;
    const double error_m = std::hypot(T_truth_base.x_m - pair.T_world_base_truth.x_m,
                                      T_truth_base.y_m - pair.T_world_base_truth.y_m);
    last_heading_rad = WrapAngle(T_truth_base.yaw_rad - pair.T_world_base_truth.yaw_rad);
    errors_m.push_back(error_m);
    squares_m2 += error_m * error_m;
    sum_m += error_m;
    heading_squares_rad2 += last_heading_rad * last_heading_rad;
    figures.translation_max_m = std::max(figures.translation_max_m, error_m);
  }
  const double n = static_cast<double>(pairs.size());
  figures.translation_rmse_m = std::sqrt(squares_m2 / n);
  figures.translation_mean_m = sum_m / n;
  figures.translation_median_m = Median(errors_m);
  figures.heading_rms_deg = std::sqrt(heading_squares_rad2 / n) * kDegPerRad;
  figures.final_translation_m = errors_m.back();
  figures.final_heading_deg = last_heading_rad * kDegPerRad;
  return figures;
}

TrajectoryErrorResult EvaluateTrajectory(const std::vector<StampedPose>& estimated,
                                         const std::vector<StampedPose>& truth,
                                         const TrajectoryErrorParams& params) {
  TrajectoryErrorResult result;
  result.estimated_poses = static_cast<std::int64_t>(estimated.size());
  result.truth_poses = static_cast<std::int64_t>(truth.size());
  result.association = AssociateByStamp(estimated, truth, params);       // step 1
  result.T_truth_estimate = AlignPositionsSe2(result.association.pairs);  // step 2
  result.T_truth_estimate_anchored = AnchorAtFirstPair(result.association.pairs);
  result.aligned = AbsoluteErrors(result.association.pairs, result.T_truth_estimate);  // step 3
  result.anchored = AbsoluteErrors(result.association.pairs, result.T_truth_estimate_anchored);
  result.unaligned = AbsoluteErrors(result.association.pairs, Pose2{});
  return result;
}

}  // namespace adit::slam
