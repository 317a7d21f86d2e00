// Tests of the absolute trajectory error (slam/trajectory_error.h) on hand-made trajectories
// with known answers: identity gives zero; a known rigid offset is removed by the alignment
// exactly (and shows in full unaligned); a known noise pattern gives its hand-computed RMSE,
// mean, median and max; stamps outside the tolerance are counted; and the CLI's input, TUM
// text, is rejected with file and line when malformed.
#include "slam/trajectory_error.h"

#include <cmath>

#include <catch2/catch.hpp>

namespace adit::slam {
namespace {

constexpr double kDegPerRad = 57.29577951308232;

// A curved truth path at 10 Hz: not collinear, so the alignment's rotation is determined.
std::vector<StampedPose> Truth() {
  std::vector<StampedPose> truth;
  for (int i = 0; i < 50; ++i) {
    const double s = 0.1 * i;
    truth.push_back({100'000 * static_cast<TimeUs>(i), Pose2{2.0 * s, std::sin(s), 0.3 * s}});
  }
  return truth;
}

std::vector<StampedPose> Transformed(const std::vector<StampedPose>& poses, const Pose2& T) {
  std::vector<StampedPose> out;
  for (const StampedPose& p : poses) out.push_back({p.time_us, T * p.T_map_base});
  return out;
}

TEST_CASE("trajectory error: the truth against itself is zero") {
  const TrajectoryErrorResult r = EvaluateTrajectory(Truth(), Truth(), {});
  CHECK(r.estimated_poses == 50);
  CHECK(r.truth_poses == 50);
  CHECK(r.association.pairs.size() == 50);
  CHECK(r.association.unmatched == 0);
  CHECK(r.aligned.translation_rmse_m == Approx(0.0).margin(1e-12));
  CHECK(r.unaligned.translation_max_m == 0.0);
  CHECK(r.unaligned.heading_rms_deg == Approx(0.0).margin(1e-12));
  CHECK(r.T_truth_estimate.yaw_rad == Approx(0.0).margin(1e-12));
}

TEST_CASE("trajectory error: a rigid offset is removed by the alignment exactly") {
  // estimated = T_est_truth * truth, so the alignment must find T_truth_est = its inverse.
  const Pose2 T_est_truth{3.0, -1.5, 0.7};
  const std::vector<StampedPose> estimated = Transformed(Truth(), T_est_truth);
  const TrajectoryErrorResult r = EvaluateTrajectory(estimated, Truth(), {});
  const Pose2 expected = T_est_truth.Inverse();
  CHECK(r.T_truth_estimate.x_m == Approx(expected.x_m).margin(1e-9));
  CHECK(r.T_truth_estimate.y_m == Approx(expected.y_m).margin(1e-9));
  CHECK(r.T_truth_estimate.yaw_rad == Approx(expected.yaw_rad).margin(1e-12));
  CHECK(r.aligned.translation_rmse_m == Approx(0.0).margin(1e-9));
  CHECK(r.aligned.translation_max_m == Approx(0.0).margin(1e-9));
  CHECK(r.aligned.heading_rms_deg == Approx(0.0).margin(1e-9));
  // Anchored at the first pair, a rigid offset is removed exactly too.
  CHECK(r.anchored.translation_max_m == Approx(0.0).margin(1e-9));
  CHECK(r.anchored.heading_rms_deg == Approx(0.0).margin(1e-9));
  // Unaligned, the offset shows: every pose is off by the rotation's whole heading.
  CHECK(r.unaligned.heading_rms_deg == Approx(0.7 * kDegPerRad));
  CHECK(r.unaligned.translation_mean_m > 1.0);
  // The first truth pose is the origin: unaligned, its error is |T_est_truth.t|.
  CHECK(r.unaligned.translation_max_m >= std::hypot(3.0, -1.5) - 1e-9);
}

TEST_CASE("trajectory error: a known noise pattern gives the hand-computed figures") {
  // Four poses on a square. The offsets are chosen so that the best rigid fit is the
  // identity (their sum is zero, so the centroids agree, and their cross sum with the
  // centred corners is zero, so no rotation helps): aligned and unaligned figures are then
  // the offsets' own sizes, computable by hand.
  const std::vector<StampedPose> truth = {
      {0, {0.0, 0.0, 0.0}}, {1, {2.0, 0.0, 0.0}}, {2, {2.0, 2.0, 0.0}}, {3, {0.0, 2.0, 0.0}}};
  // Centred corners: (-1,-1), (1,-1), (1,1), (-1,1). Offsets d_i with sum d = 0 and
  // sum p' x d = 0: d = (0.3, 0.3), (0.1, -0.1), (-0.3, -0.3), (-0.1, 0.1).
  // cross: (-1)(0.3)-(-1)(0.3)=0; (1)(-0.1)-(-1)(0.1)=0; (1)(-0.3)-(1)(-0.3)=0; (-1)(0.1)-(1)(-0.1)=0.
  std::vector<StampedPose> estimated = truth;
  const double dx[4] = {0.3, 0.1, -0.3, -0.1};
  const double dy[4] = {0.3, -0.1, -0.3, 0.1};
  for (int i = 0; i < 4; ++i) {
    estimated[i].T_map_base.x_m += dx[i];
    estimated[i].T_map_base.y_m += dy[i];
  }
  estimated[3].T_map_base.yaw_rad = 0.02;  // one heading error: RMS = 0.02 / sqrt(4) rad
  const TrajectoryErrorResult r = EvaluateTrajectory(estimated, truth, {});
  CHECK(r.T_truth_estimate.x_m == Approx(0.0).margin(1e-12));
  CHECK(r.T_truth_estimate.yaw_rad == Approx(0.0).margin(1e-12));
  // Errors sqrt(0.18), sqrt(0.02), sqrt(0.18), sqrt(0.02): RMSE = sqrt((0.18 + 0.02) / 2) = sqrt(0.1).
  const double big = std::sqrt(0.18), small = std::sqrt(0.02);
  for (const AbsoluteErrorFigures& f : {r.aligned, r.unaligned}) {
    CHECK(f.translation_rmse_m == Approx(std::sqrt(0.1)));
    CHECK(f.translation_mean_m == Approx(0.5 * (big + small)));
    CHECK(f.translation_median_m == Approx(0.5 * (big + small)));
    CHECK(f.translation_max_m == Approx(big));
    CHECK(f.heading_rms_deg == Approx(0.01 * kDegPerRad));
    CHECK(f.final_translation_m == Approx(small));
    CHECK(f.final_heading_deg == Approx(0.02 * kDegPerRad));
  }
}

TEST_CASE("trajectory error: anchored ties the first pose, so a later error shows in full") {
  // The estimate is exact but for its last pose, 1 m off sideways: the least-squares fit
  // spreads that error over all poses, the anchored figure keeps it on the last one.
  const std::vector<StampedPose> truth = {{0, {0.0, 0.0, 0.0}}, {1, {1.0, 0.0, 0.0}}, {2, {2.0, 0.0, 0.0}}};
  std::vector<StampedPose> estimated = truth;
  estimated[2].T_map_base.y_m = 1.0;
  const TrajectoryErrorResult r = EvaluateTrajectory(estimated, truth, {});
  CHECK(r.anchored.translation_max_m == Approx(1.0));
  CHECK(r.anchored.final_translation_m == Approx(1.0));
  CHECK(r.anchored.translation_rmse_m == Approx(std::sqrt(1.0 / 3.0)));
  CHECK(r.aligned.translation_max_m < 1.0);
  CHECK(r.aligned.translation_rmse_m < r.anchored.translation_rmse_m);
}

TEST_CASE("trajectory error: odd count takes the middle value as median") {
  const std::vector<StampedPose> truth = {{0, {0.0, 0.0, 0.0}}, {1, {1.0, 0.0, 0.0}}, {2, {2.0, 0.0, 0.0}}};
  std::vector<StampedPose> estimated = truth;
  estimated[0].T_map_base.y_m = 0.4;
  estimated[1].T_map_base.y_m = 0.1;
  const AbsoluteErrorFigures f = EvaluateTrajectory(estimated, truth, {}).unaligned;
  CHECK(f.translation_median_m == Approx(0.1));
  CHECK(f.translation_max_m == Approx(0.4));
  CHECK(f.translation_mean_m == Approx(0.5 / 3.0));
}

TEST_CASE("trajectory error: stamps outside the tolerance are counted, nearest stamp wins") {
  TrajectoryErrorParams params;
  params.stamp_tolerance_us = 50'000;
  const std::vector<StampedPose> truth = {{0, {0.0, 0.0, 0.0}}, {100'000, {1.0, 0.0, 0.0}}};
  const std::vector<StampedPose> estimated = {
      {70'000, {1.0, 0.0, 0.0}},    // nearest is 100'000 (30 ms)
      {-60'000, {0.0, 0.0, 0.0}},   // 60 ms before the truth starts: unmatched
      {20'000, {0.0, 0.0, 0.0}},    // nearest is 0 (20 ms)
      {300'000, {5.0, 0.0, 0.0}}};  // 200 ms after the end: unmatched
  const TrajectoryErrorResult r = EvaluateTrajectory(estimated, truth, params);
  REQUIRE(r.association.pairs.size() == 2);
  CHECK(r.association.unmatched == 2);
  CHECK(r.association.first_unmatched_time_us == -60'000);  // in time order
  CHECK(r.association.pairs[0].time_us == 20'000);
  CHECK(r.association.pairs[1].stamp_offset_us == 30'000);
  CHECK(r.association.stamp_offset_us_max == 30'000);
  CHECK(r.unaligned.translation_max_m == Approx(0.0).margin(1e-12));  // the far pose was not used
  params.stamp_tolerance_us = 10'000;
  CHECK(EvaluateTrajectory(estimated, truth, params).association.unmatched == 4);
  CHECK_FALSE(TrajectoryErrorParams{-1}.IsValid(nullptr));
}

TEST_CASE("trajectory error: no pairs give zeros and an identity alignment") {
  const TrajectoryErrorResult r = EvaluateTrajectory({}, Truth(), {});
  CHECK(r.association.pairs.empty());
  CHECK(r.aligned.translation_rmse_m == 0.0);
  CHECK(r.T_truth_estimate.x_m == 0.0);
}

TEST_CASE("trajectory error: one pair aligns by translation only") {
  const std::vector<StampedPose> truth = {{0, {1.0, 2.0, 0.5}}};
  const std::vector<StampedPose> estimated = {{0, {0.0, 0.0, 0.5}}};
  const TrajectoryErrorResult r = EvaluateTrajectory(estimated, truth, {});
  CHECK(r.T_truth_estimate.yaw_rad == 0.0);
  CHECK(r.aligned.translation_rmse_m == Approx(0.0).margin(1e-12));
  CHECK(r.unaligned.translation_rmse_m == Approx(std::hypot(1.0, 2.0)));
}

TEST_CASE("trajectory error: malformed TUM input names file and line") {
  Outcome<std::vector<StampedPose>> bad = ParseTum("0 0 0 0 0 0 0 1\n# c\n0.1 0 0 0 0 0 1\n", "truth.tum");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("truth.tum:3:") == 0);
  Outcome<std::vector<StampedPose>> nan = ParseTum("0 nan 0 0 0 0 0 1\n", "est.tum");
  REQUIRE_FALSE(nan.ok());
  CHECK(nan.error().message.find("est.tum:1:") == 0);
}

}  // namespace
}  // namespace adit::slam
