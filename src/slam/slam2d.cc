#include "slam/slam2d.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Dense>

#include "base/check.h"

namespace adit::slam {
namespace {

// The points of a scan closer than range_m_max to the laser (far returns are sparse and,
// in a local map, only add error to a map-to-map alignment).
PointCloud2 NearPoints(const PointCloud2& cloud_base, const MountPose& T_base_sensor, double range_m_max) {
  PointCloud2 near;
  near.points_m.reserve(cloud_base.points_m.size());
  const Eigen::Vector2d origin(T_base_sensor.x_m, T_base_sensor.y_m);
  for (const Eigen::Vector2d& p : cloud_base.points_m) {
    if ((p - origin).norm() <= range_m_max) near.points_m.push_back(p);
  }
  return near;
}

// The median of the values (a copy is partially sorted; deterministic for any order of ties
// since equal doubles are interchangeable).
double Median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

bool Slam2dParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (recent_scans < 1 || recent_scans > 100) return fail("slam2d.recent_scans must be in 1..100");
  if (!(reference_normal_span_m >= 0.0)) return fail("slam2d.reference_normal_span_m must be >= 0");
  if (reference_map_scans < 0 || reference_map_scans > 100000 || !(reference_map_voxel_m > 0.0) ||
      !(reference_map_range_m > 0.0) || reference_map_every < 1) {
    return fail("slam2d reference map: scans in 0..100000, voxel_m and range_m > 0, every >= 1");
  }
  if (reference_map_joint_normals && (reference_map_every != 1 || reference_normals_per_scan)) {
    return fail("slam2d.reference_map_joint_normals needs reference_map_every 1 and stacked normals");
  }
  if (!(key_distance_m >= 0.0) || !(key_yaw_rad >= 0.0)) return fail("slam2d key thresholds must be >= 0");
  if (!(guess_speed_mps_max >= 0.0)) return fail("slam2d.guess_speed_mps_max must be >= 0");
  if (guess_median_scans < 1 || guess_median_scans > 99) return fail("slam2d.guess_median_scans must be in 1..99");
  if (!(relocalize_yaw_rad >= 0.0 && relocalize_yaw_rad <= 3.1416) || !(relocalize_xy_m > 0.0)) {
    return fail("slam2d.relocalize_yaw_rad must be in [0, pi] and relocalize_xy_m > 0");
  }
  if (!(scan_to_scan_inliers_min >= 0.0 && scan_to_scan_inliers_min <= 1.0) || !(scan_to_scan_inlier_distance_m >= 0.0) ||
      scan_to_scan_streak_min < 1) {
    return fail("slam2d.scan_to_scan_inliers_min must be in [0, 1], scan_to_scan_inlier_distance_m >= 0, scan_to_scan_streak_min >= 1");
  }
  if (!(degenerate_turn_share >= 0.0 && degenerate_turn_share <= 1.0) || !(degenerate_turn_inliers_slack >= 0.0)) {
    return fail("slam2d.degenerate_turn_share must be in [0, 1] and degenerate_turn_inliers_slack >= 0");
  }
  if (!(local_map_distance_m > 0.0)) return fail("slam2d.local_map_distance_m must be > 0");
  if (local_map_key_scans_max < 1) return fail("slam2d.local_map_key_scans_max must be >= 1");
  if (!(local_map_voxel_m > 0.0)) return fail("slam2d.local_map_voxel_m must be > 0");
  if (local_map_points_max < 20) return fail("slam2d.local_map_points_max must be >= 20");
  if (!(local_map_range_m_max > 0.0)) return fail("slam2d.local_map_range_m_max must be > 0");
  if (!(edge_sigma_m > 0.0) || !(edge_sigma_rad > 0.0) || !(edge_sigma_m_per_m >= 0.0) ||
      !(edge_sigma_rad_per_m >= 0.0)) {
    return fail("slam2d edge sigmas must be > 0 (per-metre parts >= 0)");
  }
  if (!(odometry_sigma_m > 0.0) || !(odometry_sigma_rad > 0.0) || !(odometry_sigma_m_per_m >= 0.0) ||
      !(odometry_sigma_rad_per_m >= 0.0) || !(odometry_sigma_rad_per_rad >= 0.0)) {
    return fail("slam2d odometry sigmas must be > 0 (proportional parts >= 0)");
  }
  if (calibration_scans < 1 || calibration_scans > 100000 || calibration_scans_min < 1 ||
      calibration_scans_min > calibration_scans) {
    return fail("slam2d calibration_scans must be in 1..100000 and calibration_scans_min in 1..calibration_scans");
  }
  if (!(calibration_eigen_min >= 0.0) || !(calibration_inliers_min >= 0.0 && calibration_inliers_min <= 1.0) ||
      !(calibrated_sigma_rad_per_m >= 0.0) || !(calibration_scale_min > 0.0) ||
      !(calibration_scale_max >= calibration_scale_min) || !(calibration_step_m_min > 0.0)) {
    return fail("slam2d calibration: eigen_min >= 0, inliers_min in [0, 1], sigma per m >= 0, 0 < scale_min <= scale_max, step_m_min > 0");
  }
  if (odometry_edge_links_min < 1 || odometry_edge_window < odometry_edge_links_min || odometry_edge_window > 100000 ||
      !(odometry_edge_length_m_min > 0.0) || !(odometry_edge_sigma_m > 0.0) || !(odometry_edge_sigma_rad > 0.0) ||
      !(odometry_edge_scale > 0.0) || !(odometry_edge_loose_sigma_m > 0.0)) {
    return fail("slam2d odometry edges: 1 <= links_min <= window <= 100000, length_m_min, sigmas and scale > 0");
  }
  if (!matcher.IsValid(why)) return false;
  if (!loop_closure.IsValid(why)) return false;
  return optimizer.IsValid(why);
}

Slam2d::Slam2d(const Slam2dParams& params) : params_(params) {
  std::string why;
  ADIT_CHECK(params_.IsValid(&why));
}

void Slam2d::AddOdometry(TimeUs time_us, const Odometry& odometry) {
  if (!params_.use_odometry) return;
  odom_latest_ = Pose2{odometry.x_m, odometry.y_m, odometry.yaw_rad};
}

Pose2 Slam2d::GuessIncrement(TimeUs time_us) const {
  // Step 1: odometry when both ends are known (less its calibrated heading bias), else
  // constant velocity.
  if (odom_latest_ && odom_at_previous_scan_) {
    Pose2 increment = Between(*odom_at_previous_scan_, *odom_latest_);
    increment.yaw_rad += stats_.heading_bias_rad_per_m * std::hypot(increment.x_m, increment.y_m);
    return increment;
  }
  // The last step, bounded to guess_speed_mps_max over the time since the previous scan. In
  // a drift the matcher can hold the weak axis near the guess, so one badly registered step,
  // repeated unbounded, runs away along it (no_odometry: 0.1-0.2 m a scan at 75 Hz, 10-15 m/s
  // for a vehicle at 0.35 m/s). Not scaled by the scan intervals' ratio: irregular CARMEN
  // stamps (mit-csail) made that worse (docs/notes-sim-slam.md "Session 9 (lead)").
  Pose2 increment = increment_previous_;
  if (params_.guess_median_scans > 1 && static_cast<std::int64_t>(increments_recent_.size()) >= params_.guess_median_scans) {
    std::vector<double> x, y, yaw;
    for (const Pose2& step : increments_recent_) {
      x.push_back(step.x_m);
      y.push_back(step.y_m);
      yaw.push_back(step.yaw_rad);
    }
    increment = Pose2{Median(x), Median(y), Median(yaw)};
  }
  if (scans_.empty()) return increment;
  const double step_max_m = params_.guess_speed_mps_max * 1e-6 * static_cast<double>(time_us - scans_.back().time_us);
  const double step_m = std::hypot(increment.x_m, increment.y_m);
  if (params_.guess_speed_mps_max > 0.0 && step_m > step_max_m) {
    increment.x_m *= step_max_m / step_m;
    increment.y_m *= step_max_m / step_m;
  }
  return increment;
}

double Slam2d::FirmSigmaM(const Pose2& increment) const {
  return params_.odometry_sigma_m + params_.odometry_sigma_m_per_m * std::hypot(increment.x_m, increment.y_m);
}

double Slam2d::FirmSigmaRad(const Pose2& increment) const {
  return params_.odometry_sigma_rad + params_.calibrated_sigma_rad_per_m * std::hypot(increment.x_m, increment.y_m) +
         params_.odometry_sigma_rad_per_rad * std::abs(increment.yaw_rad);
}

Matrix3 Slam2d::OdometryInformation(const Pose2& increment) const {
  const double length_m = std::hypot(increment.x_m, increment.y_m);
  if (params_.odometry_calibration && static_cast<std::int64_t>(heading_z2_.size()) >= params_.calibration_scans_min) {
    // The firm model times the calibrated scales (stats_ holds the latest).
    return DiagonalInformation(FirmSigmaM(increment) * stats_.translation_scale,
                               FirmSigmaRad(increment) * stats_.heading_scale);
  }
  const double sigma_m = params_.odometry_sigma_m + params_.odometry_sigma_m_per_m * length_m;
  if (params_.odometry_prior_from_links && odometry_heading_variance_per_m_ > 0.0) {
    const double sigma_rad = std::sqrt(params_.odometry_sigma_rad * params_.odometry_sigma_rad +
                                       odometry_heading_variance_per_m_ * length_m) +
                             params_.odometry_sigma_rad_per_rad * std::abs(increment.yaw_rad);
    return DiagonalInformation(sigma_m, sigma_rad);
  }
  const double sigma_rad = params_.odometry_sigma_rad + params_.odometry_sigma_rad_per_m * length_m +
                           params_.odometry_sigma_rad_per_rad * std::abs(increment.yaw_rad);
  return DiagonalInformation(sigma_m, sigma_rad);
}

namespace {
// Appends `value` to a window of at most `window` values, overwriting the oldest once full
// (`next` is the slot to overwrite).
void PushWindowed(double value, std::size_t window, std::size_t next, std::vector<double>* values) {
  if (values->size() < window) {
    values->push_back(value);
  } else {
    (*values)[next] = value;
  }
}
}  // namespace

void Slam2d::Calibrate(const Pose2& odometry_increment, const Pose2& scan_increment, const ScanMatchResult& match) {
  // Only scans that fix all three directions well speak for the odometry: elsewhere the
  // disagreement is the scan's own error (a corridor, a poor overlap).
  if (!match.alone_ok || match.degenerate_count > 0 || match.eigenvalues_per_row(0) < params_.calibration_eigen_min ||
      match.inlier_fraction < params_.calibration_inliers_min) {
    return;
  }
  const double length_m = std::hypot(odometry_increment.x_m, odometry_increment.y_m);
  if (params_.calibrate_heading_bias && length_m >= params_.calibration_step_m_min) {
    // The raw odometry's disagreement per metre (the guess had the bias taken out).
    const double raw_rad = WrapAngle(scan_increment.yaw_rad - odometry_increment.yaw_rad) + stats_.heading_bias_rad_per_m * length_m;
    const double per_m = raw_rad / length_m;
    const std::size_t window = static_cast<std::size_t>(params_.calibration_scans);
    if (heading_bias_rad_per_m_.size() < window) {
      heading_bias_rad_per_m_.push_back(per_m);
    } else {
      heading_bias_rad_per_m_[bias_next_] = per_m;
    }
    bias_next_ = (bias_next_ + 1) % window;
    if (static_cast<std::int64_t>(heading_bias_rad_per_m_.size()) >= params_.calibration_scans_min) {
      // Taken out only where it stands out of the window's spread: the median's standard
      // error is 1.25 x 1.48 MAD / sqrt(n); a bias under 3 of those is noise, and removing
      // noise from every guess only adds it.
      const double median = Median(heading_bias_rad_per_m_);
      std::vector<double> deviations;
      deviations.reserve(heading_bias_rad_per_m_.size());
      for (double v : heading_bias_rad_per_m_) deviations.push_back(std::abs(v - median));
      const double standard_error = 1.2533 * 1.4826 * Median(deviations) /
                                    std::sqrt(static_cast<double>(heading_bias_rad_per_m_.size()));
      stats_.heading_bias_rad_per_m = std::abs(median) > 3.0 * standard_error ? median : 0.0;
    }
  }
  const Pose2 e = Between(odometry_increment, scan_increment);
  const double sigma_m = FirmSigmaM(odometry_increment);
  const double sigma_rad = FirmSigmaRad(odometry_increment);
  const double heading_z2 = e.yaw_rad * e.yaw_rad / (sigma_rad * sigma_rad);
  const double translation_z2 = (e.x_m * e.x_m + e.y_m * e.y_m) / (sigma_m * sigma_m);
  const std::size_t window = static_cast<std::size_t>(params_.calibration_scans);
  PushWindowed(heading_z2, window, calibration_next_, &heading_z2_);
  PushWindowed(translation_z2, window, calibration_next_, &translation_z2_);
  calibration_next_ = (calibration_next_ + 1) % window;
  // Median, not mean: a slip or a wrong match among the window must not decide. For a
  // Gaussian, the median of z^2 is 0.455 (1 dof) and 1.386 (2 dof) times sigma^2.
  const double heading_scale = std::sqrt(Median(heading_z2_) / 0.4549);
  const double translation_scale = std::sqrt(Median(translation_z2_) / 1.3863);
  stats_.heading_scale = std::clamp(heading_scale, params_.calibration_scale_min, params_.calibration_scale_max);
  stats_.translation_scale = std::clamp(translation_scale, params_.calibration_scale_min, params_.calibration_scale_max);
}

Slam2dUpdate Slam2d::AddScan(TimeUs time_us, const LaserScan& scan, const MountPose& T_base_sensor) {
  ADIT_CHECK(scans_.empty() || time_us >= scans_.back().time_us);
  ADIT_CHECK(!finished_);
  Slam2dUpdate update;
  const PointCloud2 cloud_base = ScanToPointCloud(scan, T_base_sensor);
  ++stats_.scans;
  Pose2 T_front_base;
  const bool guess_from_odometry = GuessFromOdometry();
  bool chained = false;  // no odometry: a failed match placed by the previous scan instead (scan_to_scan_*)
  if (!T_front_previous_) {
    T_front_base = Pose2{};  // the first scan defines the map frame
  } else {
    const Pose2 increment_guess = GuessIncrement(time_us);
    const Pose2 T_front_guess = *T_front_previous_ * increment_guess;
    // Step 2: match against the recent key scans, in the newest key scan's frame.
    const Pose2& T_front_key = key_scans_.back().T_front_base;
    // With odometry, its increment is the prior: along what the scan leaves open it wins.
    const Matrix3 prior = params_.odometry_prior && GuessFromOdometry() ? OdometryInformation(increment_guess)
                                                                         : Matrix3::Zero().eval();
    ScanMatchResult match =
        MatchScansWithPrior(*reference_model_, cloud_base, Between(T_front_key, T_front_guess), prior, params_.matcher);
    if (!guess_from_odometry && params_.degenerate_turn_share > 0.0 && match.ok() && match.degenerate &&
        std::abs(match.degenerate_direction(2)) >= params_.degenerate_turn_share && increment_guess.yaw_rad != 0.0) {
      // Without odometry, a match that leaves a turning direction open keeps the guess's turn
      // along it, and the median guess repeats that turn scan after scan (fr-clinic scans
      // 2553-2564: 9.6 degrees a scan while the robot drove straight). Matched again from the
      // guess without its turn; kept if it fits as many points.
      Pose2 straight = increment_guess;
      straight.yaw_rad = 0.0;
      ScanMatchResult calm = MatchScansWithPrior(*reference_model_, cloud_base,
                                                 Between(T_front_key, *T_front_previous_ * straight), prior, params_.matcher);
      if (calm.ok() && calm.inlier_fraction >= match.inlier_fraction - params_.degenerate_turn_inliers_slack) {
        match = std::move(calm);
      }
    }
    if ((!match.ok() || match.inlier_fraction < params_.matcher.poor_fit_inlier_fraction) && !guess_from_odometry &&
        params_.relocalize_yaw_rad > 0.0) {
      // Without odometry, a failed or poor match: the guess repeated a motion that changed
      // (Intel: a glitch scan 30-45 degrees off, then back). Search again around the newest
      // key scan, wide in yaw, ICP from the best pose of that window; the better fit wins.
      ScanMatchParams wide = params_.matcher;
      wide.correlative_always = true;
      wide.correlative.window_yaw_rad = params_.relocalize_yaw_rad;
      wide.correlative.window_xy_m = params_.relocalize_xy_m;
      ScanMatchResult retry = MatchScansWithPrior(*reference_model_, cloud_base, Pose2{}, Matrix3::Zero(), wide);
      ++stats_.relocalizations;
      if (retry.ok() && !retry.degenerate && (!match.ok() || retry.inlier_fraction > match.inlier_fraction)) {
        match = std::move(retry);
        ++stats_.relocalized;
      }
    }
    if (params_.odometry_calibration && GuessFromOdometry()) {
      Calibrate(increment_guess, Between(*T_front_previous_, T_front_key * match.T_ref_scan_alone), match);
    }
    bool poor_jump = false;
    if (match.ok() && !guess_from_odometry && params_.poor_jump_m > 0.0 &&
        match.inlier_fraction < params_.matcher.poor_fit_inlier_fraction) {
      const Pose2 departure = Between(T_front_guess, T_front_key * match.T_ref_scan);
      poor_jump = std::hypot(departure.x_m, departure.y_m) > params_.poor_jump_m;
    }
    if (match.ok() && !poor_jump) {
      T_front_base = T_front_key * match.T_ref_scan;
      update.matched = true;
      failed_streak_ = 0;
      update.degenerate = match.degenerate;
      ++stats_.matched;
      stats_.degenerate += match.degenerate ? 1 : 0;
    } else {
      T_front_base = T_front_guess;
      update.odometry_fallback = true;
      ++stats_.fallbacks;
      ++failed_streak_;
      if (!guess_from_odometry && params_.scan_to_scan_fallback && !cloud_previous_.empty() &&
          failed_streak_ >= params_.scan_to_scan_streak_min) {
        // Without odometry, deep in a failure streak (a turn through a doorway, clutter: the
        // reference left behind fits nowhere) the scan is matched against the previous scan
        // alone, so laser odometry, not the frozen constant-velocity guess, carries the pose.
        ScanMatchParams chain = params_.matcher;
        chain.correlative_always = true;
        chain.correlative.window_yaw_rad = std::max(params_.relocalize_yaw_rad, chain.correlative.window_yaw_rad);
        chain.correlative.window_xy_m = params_.relocalize_xy_m;
        if (params_.scan_to_scan_inlier_distance_m > 0.0) chain.inlier_distance_m = params_.scan_to_scan_inlier_distance_m;
        const ScanMatchResult step = MatchScans(cloud_previous_, cloud_base, increment_guess, chain);
        // Not faster than the guess's own bound: CARMEN logs hold scans stamped 1 ms apart
        // (Intel), whose step no robot makes.
        const double step_max_m =
            params_.guess_speed_mps_max * 1e-6 * static_cast<double>(time_us - scans_.back().time_us);
        const bool plausible = params_.guess_speed_mps_max <= 0.0 ||
                               std::hypot(step.T_ref_scan.x_m, step.T_ref_scan.y_m) <= step_max_m;
        if (step.ok() && !step.degenerate && plausible && step.inlier_fraction >= params_.scan_to_scan_inliers_min) {
          T_front_base = *T_front_previous_ * step.T_ref_scan;
          chained = true;
          ++stats_.scan_to_scan;
        }
      }
    }
    increment_previous_ = Between(*T_front_previous_, T_front_base);
    increments_recent_.push_back(increment_previous_);
    while (static_cast<std::int64_t>(increments_recent_.size()) > params_.guess_median_scans) increments_recent_.pop_front();
    maps_.back().distance_m += std::hypot(increment_previous_.x_m, increment_previous_.y_m);
  }
  T_front_previous_ = T_front_base;
  odom_at_previous_scan_ = odom_latest_;

  // Step 4: a new local map when the current one is long enough (or at the first scan).
  if (maps_.empty() || maps_.back().distance_m >= params_.local_map_distance_m ||
      maps_.back().key_scans >= params_.local_map_key_scans_max) {
    const PointCloud2 near = NearPoints(cloud_base, T_base_sensor, params_.local_map_range_m_max);
    if (!maps_.empty()) AppendTransformed(near, Between(maps_.back().T_front_anchor, T_front_base), &maps_.back().cloud_anchor);
    StartLocalMap(time_us, T_front_base);
    update.new_local_map = true;
    if (maps_.size() >= 2) {
      update.loop_closures = CloseLoops(time_us, static_cast<std::int64_t>(maps_.size()) - 2, &update.optimized);
    }
  }
  // Step 3: key scans feed both the matching reference and the local map.
  // Without odometry a failed match's pose is only the guess: not a key scan (it would
  // misplace the reference later scans are matched against), unless it anchors a new map.
  const bool unmatched = update.odometry_fallback && !guess_from_odometry && params_.skip_failed_key_scans &&
                         !(chained && params_.scan_to_scan_key_scans);
  if (key_scans_.empty() || (IsKeyScan(T_front_base) && !unmatched) || update.new_local_map) {
    AddKeyScan(T_front_base, cloud_base);
    LocalMap& map = maps_.back();
    const PointCloud2 near = NearPoints(cloud_base, T_base_sensor, params_.local_map_range_m_max);
    AppendTransformed(near, Between(map.T_front_anchor, T_front_base), &map.cloud_anchor);
    ++map.key_scans;
  }
  if (!guess_from_odometry && params_.scan_to_scan_fallback) cloud_previous_ = cloud_base;
  const LocalMap& map = maps_.back();
  scans_.push_back({time_us, map.index, Between(map.T_front_anchor, T_front_base)});
  update.T_map_base = AnchorPose(map.index) * scans_.back().T_anchor_base;
  return update;
}

bool Slam2d::IsKeyScan(const Pose2& T_front_base) const {
  const Pose2 moved = Between(key_scans_.back().T_front_base, T_front_base);
  return std::hypot(moved.x_m, moved.y_m) >= params_.key_distance_m || std::abs(moved.yaw_rad) >= params_.key_yaw_rad;
}

void Slam2d::AddKeyScan(const Pose2& T_front_base, const PointCloud2& cloud_base) {
  key_scans_.push_back({T_front_base, cloud_base, {}});
  if (params_.reference_normals_per_scan) key_scans_.back().lines_base = FitScanLines(cloud_base, params_.matcher, params_.reference_normal_span_m);
  while (static_cast<std::int64_t>(key_scans_.size()) > params_.recent_scans) {
    if (params_.reference_map_scans > 0) {
      // The key scan leaving the recent window joins the reference map; the oldest of the
      // map's window leaves it.
      AddToReferenceMap(key_scans_.front(), 1.0);
      map_key_scans_.push_back(std::move(key_scans_.front()));
      while (static_cast<std::int64_t>(map_key_scans_.size()) > params_.reference_map_scans) {
        AddToReferenceMap(map_key_scans_.front(), -1.0);
        map_key_scans_.pop_front();
      }
    }
    key_scans_.pop_front();
  }
  RebuildReference();
}

void Slam2d::AddToReferenceMap(const KeyScan& key, double sign) {
  const double voxel_m = params_.reference_map_voxel_m;
  const double c = std::cos(key.T_front_base.yaw_rad);
  const double s = std::sin(key.T_front_base.yaw_rad);
  for (const Eigen::Vector2d& p : key.cloud_base.points_m) {
    if (!p.allFinite()) continue;
    const Eigen::Vector2d q(key.T_front_base.x_m + c * p.x() - s * p.y(), key.T_front_base.y_m + s * p.x() + c * p.y());
    const std::pair<std::int64_t, std::int64_t> cell{static_cast<std::int64_t>(std::floor(q.x() / voxel_m)),
                                                     static_cast<std::int64_t>(std::floor(q.y() / voxel_m))};
    if (sign > 0.0) {
      VoxelSum& voxel = map_voxels_[cell];
      voxel.sum_m += q;
      ++voxel.count;
    } else {
      // The same point, transformed by the same arithmetic, lands in the same cell.
      auto it = map_voxels_.find(cell);
      ADIT_CHECK(it != map_voxels_.end());
      if (--it->second.count == 0) {
        map_voxels_.erase(it);
      } else {
        it->second.sum_m -= q;
      }
    }
  }
}

void Slam2d::RefreshReferenceMap() {
  // The voxel means near the newest key scan, in the front end's frame, with their lines.
  const Pose2& T_front_newest = key_scans_.back().T_front_base;
  const Eigen::Vector2d centre(T_front_newest.x_m, T_front_newest.y_m);
  const double range2_m2 = params_.reference_map_range_m * params_.reference_map_range_m;
  PointCloud2 means;
  means.points_m.reserve(map_voxels_.size());
  for (const auto& [cell, voxel] : map_voxels_) {
    const Eigen::Vector2d mean_m = voxel.sum_m / static_cast<double>(voxel.count);
    if ((mean_m - centre).squaredNorm() <= range2_m2) means.points_m.push_back(mean_m);
  }
  if (params_.reference_map_joint_normals) {
    map_means_front_ = std::move(means);
  } else {
    map_lines_front_ = FitScanLines(means, params_.matcher);
  }
}

void Slam2d::RebuildReference() {
  reference_.points_m.clear();
  const Pose2& T_front_newest = key_scans_.back().T_front_base;
  if (params_.reference_map_scans > 0 && !map_voxels_.empty()) {
    // Scan-to-local-map: the recent key scans (each with its own lines, or their stack's),
    // and the voxel map's means with the lines fitted on them at the last refresh.
    const bool never = params_.reference_map_joint_normals ? map_means_front_.empty() : map_lines_front_.cloud.empty();
    if (never || ++key_scans_since_map_refresh_ >= params_.reference_map_every) {
      RefreshReferenceMap();
      key_scans_since_map_refresh_ = 0;
    }
    if (params_.reference_map_joint_normals) {
      for (const KeyScan& key : key_scans_) AppendTransformed(key.cloud_base, Between(T_front_newest, key.T_front_base), &reference_);
      AppendTransformed(map_means_front_, T_front_newest.Inverse(), &reference_);
      reference_model_.emplace(reference_, params_.matcher);
      return;
    }
    std::vector<PlacedScanLines> parts;
    ScanLines stack_lines;
    if (params_.reference_normals_per_scan) {
      for (const KeyScan& key : key_scans_) parts.push_back({&key.lines_base, Between(T_front_newest, key.T_front_base)});
    } else {
      for (const KeyScan& key : key_scans_) AppendTransformed(key.cloud_base, Between(T_front_newest, key.T_front_base), &reference_);
      stack_lines = FitScanLines(reference_, params_.matcher);
      parts.push_back({&stack_lines, Pose2{}});
    }
    parts.push_back({&map_lines_front_, T_front_newest.Inverse()});
    reference_model_.emplace(parts, params_.matcher);
    return;
  }
  if (params_.reference_normals_per_scan) {
    std::vector<PlacedScanLines> parts;
    parts.reserve(key_scans_.size());
    for (const KeyScan& key : key_scans_) parts.push_back({&key.lines_base, Between(T_front_newest, key.T_front_base)});
    reference_model_.emplace(parts, params_.matcher);
    return;
  }
  for (const KeyScan& key : key_scans_) AppendTransformed(key.cloud_base, Between(T_front_newest, key.T_front_base), &reference_);
  reference_model_.emplace(reference_, params_.matcher);
}

void Slam2d::StartLocalMap(TimeUs time_us, const Pose2& T_front_base) {
  odom_at_anchor_.push_back(odom_latest_);
  LocalMap map;
  map.index = static_cast<std::int64_t>(maps_.size());
  map.start_time_us = time_us;
  map.T_front_anchor = T_front_base;
  GraphVertex vertex;
  vertex.id = map.index;
  if (maps_.empty()) {
    vertex.T_world_vertex = ToGraph(T_front_base);
  } else {
    FinishLocalMap(&maps_.back());
    GraphEdge edge = ConsecutiveEdge(maps_.back(), map);
    graph_.edges.push_back(edge);
    // The scan chain's increment, or its fusion with odometry's edge when there is one.
    const Pose2 increment = AddOdometryEdge(edge, maps_.back().distance_m);
    vertex.T_world_vertex = ToGraph(AnchorPose(maps_.back().index) * increment);
  }
  graph_.vertices.push_back(vertex);
  maps_.push_back(std::move(map));
  ++stats_.local_maps;
}

void Slam2d::FinishLocalMap(LocalMap* map) const {
  map->cloud_anchor = VoxelDownsample(map->cloud_anchor, params_.local_map_voxel_m, params_.local_map_points_max);
  map->finished = true;
}

GraphEdge Slam2d::ConsecutiveEdge(const LocalMap& from, const LocalMap& to) const {
  // The front end's relative pose of the two anchors; its uncertainty grows with the path
  // between them (scan-matching drift is roughly proportional to distance).
  GraphEdge edge;
  edge.from = from.index;
  edge.to = to.index;
  edge.T_a_b = ToGraph(Between(from.T_front_anchor, to.T_front_anchor));
  const double sigma_m = params_.edge_sigma_m + params_.edge_sigma_m_per_m * from.distance_m;
  const double sigma_rad = params_.edge_sigma_rad + params_.edge_sigma_rad_per_m * from.distance_m;
  edge.information = DiagonalInformation(sigma_m, sigma_rad);
  return edge;
}

Pose2 Slam2d::AnchorPose(std::int64_t map) const { return FromGraph(graph_.vertices[map].T_world_vertex); }

namespace {
// The relative pose b of two edges (0 -> b) measuring the same thing: the minimum of
// sum e^T Omega e with vertex 0 at the origin (Gauss-Newton from the first edge's
// measurement; the two agree to a few degrees, so a few steps converge).
Pose2 FuseParallelEdges(const GraphEdge& first, const GraphEdge& second) {
  const GraphPose origin;
  GraphPose x = first.T_a_b;
  for (int iteration = 0; iteration < 10; ++iteration) {
    Matrix3 H = Matrix3::Zero();
    Vector3 g = Vector3::Zero();
    for (const GraphEdge* edge : {&first, &second}) {
      EdgeJacobians jacobians;
      const Vector3 e = EdgeResidual(origin, x, *edge, &jacobians);
      H += jacobians.J_residual_pose_b.transpose() * edge->information * jacobians.J_residual_pose_b;
      g += jacobians.J_residual_pose_b.transpose() * edge->information * e;
    }
    const Vector3 h = -H.ldlt().solve(g);
    x.x_m += h(0);
    x.y_m += h(1);
    x.yaw_rad = WrapAngle(x.yaw_rad + h(2));
    if (h.norm() < 1e-12) break;
  }
  return FromGraph(x);
}
}  // namespace

Pose2 Slam2d::AddOdometryEdge(const GraphEdge& scan_edge, double length_m) {
  const Pose2 scan_increment = FromGraph(scan_edge.T_a_b);
  const std::optional<Pose2>& odom_from = odom_at_anchor_[static_cast<std::size_t>(scan_edge.from)];
  if (!params_.odometry_edges || !odom_from || !odom_latest_) return scan_increment;
  // The link's disagreement, per metre of path (an unbiased random walk's variance grows
  // with the path; a link turning on the spot counts as length_m_min).
  const Pose2 odometry_increment = Between(*odom_from, *odom_latest_);
  const double length = std::max(length_m, params_.odometry_edge_length_m_min);
  const Pose2 d = Between(odometry_increment, scan_increment);
  const double heading_q = d.yaw_rad * d.yaw_rad / length;
  const double translation_q = (d.x_m * d.x_m + d.y_m * d.y_m) / length;
  const std::size_t window = static_cast<std::size_t>(params_.odometry_edge_window);
  PushWindowed(heading_q, window, link_next_, &link_heading_q_);
  PushWindowed(translation_q, window, link_next_, &link_translation_q_);
  link_next_ = (link_next_ + 1) % window;
  if (static_cast<std::int64_t>(link_heading_q_.size()) < params_.odometry_edge_links_min) return scan_increment;
  // Median, not mean: a slip, a wrong match or a fallback stretch must not decide. For a
  // Gaussian the median of z^2 is 0.455 (1 dof) and 1.386 (2 dof) times sigma^2.
  const double heading_q_sigma = Median(link_heading_q_) / 0.4549;
  const double translation_q_sigma = Median(link_translation_q_) / 1.3863;
  stats_.odometry_edge_sigma_rad_per_sqrt_m = std::sqrt(heading_q_sigma);
  stats_.odometry_edge_sigma_m_per_sqrt_m = std::sqrt(translation_q_sigma);
  // The disagreement's variance holds both sides': odometry's is what is left after the
  // chain edge's own (as the graph already assumes it), but never below scale^2 of the whole
  // (odometry is not taken as more than 1/scale better than the disagreement shows).
  // Poor odometry (disagreement >> the chain's sigma) keeps about the whole; odometry that
  // agrees with the chain within the chain's sigma (fr-clinic) gets the floor.
  const double scale2 = params_.odometry_edge_scale * params_.odometry_edge_scale;
  const double chain_variance_rad2 = 1.0 / scan_edge.information(2, 2);
  const double disagreement_rad2 = heading_q_sigma * length;
  const double odometry_variance_rad2 = std::max(disagreement_rad2 - chain_variance_rad2, scale2 * disagreement_rad2);
  const double sigma_rad =
      std::sqrt(params_.odometry_edge_sigma_rad * params_.odometry_edge_sigma_rad + odometry_variance_rad2);
  odometry_heading_variance_per_m_ = odometry_variance_rad2 / length;
  const double sigma_m = params_.odometry_edge_translation
                             ? std::sqrt(params_.odometry_edge_sigma_m * params_.odometry_edge_sigma_m +
                                         scale2 * translation_q_sigma * length)
                             : params_.odometry_edge_loose_sigma_m;
  GraphEdge edge;
  edge.from = scan_edge.from;
  edge.to = scan_edge.to;
  edge.T_a_b = ToGraph(odometry_increment);
  edge.information = DiagonalInformation(sigma_m, sigma_rad);
  graph_.edges.push_back(edge);
  ++stats_.odometry_edges;
  return FuseParallelEdges(scan_edge, edge);
}

std::int64_t Slam2d::CloseLoops(TimeUs time_us, std::int64_t new_map, bool* optimized) {
  std::vector<Pose2> anchors;
  anchors.reserve(graph_.vertices.size());
  for (const GraphVertex& v : graph_.vertices) anchors.push_back(FromGraph(v.T_world_vertex));
  std::int64_t accepted = 0;
  for (const LoopCandidate& candidate : FindLoopCandidates(anchors, new_map, params_.loop_closure)) {
    ++stats_.loop_candidates;
    // Each candidate is judged against the graph as already corrected by earlier ones.
    const Pose2 guess = Between(AnchorPose(candidate.old_map), AnchorPose(candidate.new_map));
    const LoopMatch match = MatchLocalMaps(LoopReference(candidate.old_map, new_map), maps_[new_map], guess, params_.loop_closure);
    LoopClosureEvent event{time_us, candidate.old_map, new_map, match.inlier_fraction, 0.0, false, match.reason};
    if (match.accepted) {
      GraphEdge edge;
      edge.from = candidate.old_map;
      edge.to = new_map;
      edge.T_a_b = ToGraph(match.T_old_new);
      edge.information = DiagonalInformation(params_.loop_closure.sigma_m, params_.loop_closure.sigma_rad);
      *optimized = true;
      if (TryLoopEdge(edge, &event)) ++accepted;
    }
    loop_events_.push_back(event);
  }
  return accepted;
}

PointCloud2 Slam2d::LoopReference(std::int64_t old_map, std::int64_t new_map) const {
  // Neighbours that are finished and older than the new map's own recent past.
  const std::int64_t first = std::max<std::int64_t>(0, old_map - params_.loop_closure.neighbor_maps);
  const std::int64_t last = std::min(old_map + params_.loop_closure.neighbor_maps,
                                     new_map - params_.loop_closure.index_gap_min);
  PointCloud2 reference;
  for (std::int64_t j = first; j <= std::max(last, old_map); ++j) {
    AppendTransformed(maps_[j].cloud_anchor, Between(AnchorPose(old_map), AnchorPose(j)), &reference);
  }
  return reference;
}

bool Slam2d::TryLoopEdge(const GraphEdge& edge, LoopClosureEvent* event) {
  // Step 5 / loop_closure.h step 4: add, re-optimise, keep only if the edge agrees with the
  // rest of the graph at the optimum.
  PoseGraph trial = graph_;
  trial.edges.push_back(edge);
  ++stats_.optimizations;
  Outcome<OptimizeResult> result = OptimizePoseGraph(trial, params_.optimizer);
  if (!result.ok()) {
    event->reason = "optimisation failed: " + result.error().message;
    return false;
  }
  const PoseGraph& optimum = result.value().graph;
  event->chi2 = EdgeChi2(optimum, optimum.edges.back());
  if (event->chi2 > params_.loop_closure.chi2_max) {
    event->reason = "chi2 above chi2_max at the optimum";
    return false;
  }
  graph_ = optimum;
  event->accepted = true;
  ++stats_.loop_closures;
  return true;
}

std::int64_t Slam2d::Finish() {
  if (finished_) return 0;
  finished_ = true;
  if (maps_.empty() || maps_.back().finished) return 0;
  FinishLocalMap(&maps_.back());
  const std::int64_t last = maps_.back().index;
  bool optimized = false;
  const std::int64_t accepted = CloseLoops(scans_.back().time_us, last, &optimized);
  // Once more over the whole graph. Each vertex since the last accepted closure was placed
  // at the fusion of its scan-chain and odometry edges, the optimum of that pair alone but not
  // of the whole graph: this solve lets those links settle against the closures.
  ++stats_.optimizations;
  Outcome<OptimizeResult> result = OptimizePoseGraph(graph_, params_.optimizer);
  if (result.ok()) graph_ = result.value().graph;
  return accepted;
}

Pose2 Slam2d::T_map_base() const {
  if (scans_.empty()) return Pose2{};
  return AnchorPose(scans_.back().map) * scans_.back().T_anchor_base;
}

std::vector<StampedPose> Slam2d::Trajectory() const {
  std::vector<StampedPose> trajectory;
  trajectory.reserve(scans_.size());
  for (const ScanRecord& record : scans_) {
    trajectory.push_back({record.time_us, AnchorPose(record.map) * record.T_anchor_base});
  }
  return trajectory;
}

}  // namespace adit::slam
