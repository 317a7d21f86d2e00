#include "slam/vertical_slam.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "base/check.h"

namespace adit::slam {

Eigen::Isometry3d ToIsometry(const Pose3& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pose.pitch_rad, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, pose.z_m);
  return T;
}

Pose3 FromIsometry(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  Pose3 pose;
  pose.x_m = T.translation().x();
  pose.y_m = T.translation().y();
  pose.z_m = T.translation().z();
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch), R(1,0) / R(0,0) = tan(yaw).
  pose.pitch_rad = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  pose.yaw_rad = std::atan2(R(1, 0), R(0, 0));
  return pose;
}

bool VerticalSlamParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(key_distance_m > 0.0 && key_distance_m <= 100.0)) return fail("key_distance_m must be in (0, 100]");
  if (!(key_pitch_rad > 0.0 && key_pitch_rad <= 1.0)) return fail("key_pitch_rad must be in (0, 1]");
  if (!(key_yaw_rad > 0.0 && key_yaw_rad <= 3.2)) return fail("key_yaw_rad must be in (0, 3.2]");
  if (key_references < 1 || key_references > 16) return fail("key_references must be in [1, 16]");
  if (!(reference_distance_m_max > 0.0)) return fail("reference_distance_m_max must be > 0");
  if (key_scans < 1 || key_scans > 64) return fail("key_scans must be in [1, 64]");
  if (!heading_matcher.IsValid(why)) return false;
  if (!matcher.IsValid(why)) return false;
  return filters.IsValid(why);
}

VerticalSlam::VerticalSlam(const VerticalSlamParams& params, const Pose3& T_world_base_start)
    : params_(params),
      T_world_base_(ToIsometry(T_world_base_start)),
      T_world_key_(ToIsometry(T_world_base_start)) {
  ADIT_CHECK(params_.IsValid(nullptr));
}

void VerticalSlam::AddHorizontal(TimeUs time_us, const Pose2& T_map_base, const PointCloud2& horizontal_base) {
  if (!has_horizontal_) {  // only differences matter: the first estimate is the origin
    T_map_base_h_at_scan_ = T_map_base;
    T_map_base_h_at_key_ = T_map_base;
    has_horizontal_ = true;
  }
  T_map_base_h_ = T_map_base;
  horizontal_base_ = horizontal_base;
}

// key_set: the key scan first, then the scans just before it in its frame (RecentInScanFrame).
void VerticalSlam::MakeKey(std::vector<PlaneScan> key_set) {
  if (has_key_ && params_.key_references > 1) {
    past_keys_.push_back(PastKey{std::move(key_), T_world_key_});
    if (static_cast<std::int64_t>(past_keys_.size()) > params_.key_references - 1) past_keys_.erase(past_keys_.begin());
  }
  key_ = std::move(key_set);
  recent_.clear();  // they are in the key now; the next key takes the scans just before it
  has_key_ = true;
  // The key keeps the full rotation, roll included: a vehicle turning on a grade rolls (yawed
  // by psi on a grade g it rolls by g sin psi), and composing the next turn about the rolled
  // floor normal is what gives the right pitch change. Rebuilding the key roll-free lost
  // about g * dpsi^2 / 2 of pitch per key (a left Riemann sum of the turn): with 4 m keys on
  // the weaving 300 m grade, -0.66 m of height roll-free, +0.03 m with the roll kept
  // (docs/vertical-slam.md).
  T_world_key_ = T_world_base_;
  T_map_base_h_at_key_ = T_map_base_h_;
  horizontal_at_key_ = horizontal_base_;
  has_horizontal_increment_ = false;
  u_horizontal_since_key_m_ = 0.0;
  T_key_base_plane_ = Pose2{};
  ++stats_.keys;
}

namespace {

// A plane scan taken at pose `from`, in the plane of pose `to`: through
// the 3-D poses, the lateral offset dropped (floor and roof are level across the drift; walls
// were filtered).
PlaneScan Transformed(const PlaneScan& scan, const Eigen::Isometry3d& T_to_from) {
  PlaneScan out;
  out.points.points_m.reserve(scan.points.points_m.size());
  for (const Eigen::Vector2d& p : scan.points.points_m) {
    const Eigen::Vector3d q = T_to_from * Eigen::Vector3d(p.x(), 0.0, p.y());
    out.points.points_m.emplace_back(q.x(), q.z());
  }
  const Eigen::Vector3d o = T_to_from * Eigen::Vector3d(scan.origin_m.x(), 0.0, scan.origin_m.y());
  out.origin_m = Eigen::Vector2d(o.x(), o.z());
  return out;
}

}  // namespace

// An earlier key's plane points in the newest key's plane.
PlaneScan VerticalSlam::InKeyFrame(const PlaneScan& scan, const Eigen::Isometry3d& T_world_scan) const {
  return Transformed(scan, T_world_key_.inverse() * T_world_scan);
}

// The recent matched scans in the frame of the scan just matched (T_world_base_), newest
// first: their poses relative to it come from their own matches against the same key, so
// the key's own error is common to all and drops out.
std::vector<PlaneScan> VerticalSlam::RecentInScanFrame() const {
  std::vector<PlaneScan> out;
  const Eigen::Isometry3d T_base_world = T_world_base_.inverse();
  for (auto it = recent_.rbegin(); it != recent_.rend(); ++it) out.push_back(Transformed(it->scan, T_base_world * it->T_world_base));
  return out;
}

// Why: a key placed by its match to the newest key alone inherits that match's pitch error,
// and the errors add up key to key (a random walk in pitch, integrated into height). Matched
// against all scans of the newest key (key_scans) and several earlier keys (key_references)
// at once, the reference's range noise is averaged over them. The new key scan alone is
// matched, not with the scans before it: its own noise enters twice with opposite signs (in
// this match and as the next key's reference) and cancels; matching the scans before it too
// gave a height bias (-11 mm a key with 32 scans, docs/notes-vertical-lean.md).
void VerticalSlam::PlaceKey(const PlaneScan& plane) {
  std::vector<PlaneScan> references = key_;
  for (auto it = past_keys_.rbegin(); it != past_keys_.rend(); ++it) {
    const double behind_m = T_key_base_plane_.x_m - (T_world_key_.inverse() * it->T_world_key).translation().x();
    if (behind_m > params_.reference_distance_m_max) break;
    for (const PlaneScan& scan : it->scans) references.push_back(InKeyFrame(scan, it->T_world_key));
  }
  if (references.size() < 2) return;  // the match just made is this one
  const PlaneMatchResult joint = MatchPlaneScansJoint(references, plane, T_key_base_plane_, params_.matcher);
  if (!joint.ok()) return;  // the newest key's match stands
  T_key_base_plane_ = joint.T_ref_scan;
  T_world_base_ = T_world_key_ * KeyToBase(T_key_base_plane_);
}

// The horizontal motion since the newest key: the horizontal estimate's, or (a new key being
// placed, key_heading_from_scans) the match of the horizontal returns.
Pose2 VerticalSlam::HorizontalSinceKey() const {
  return has_horizontal_increment_ ? horizontal_increment_ : Between(T_map_base_h_at_key_, T_map_base_h_);
}

// The horizontal returns now against those at the newest key, from the horizontal estimate's
// increment: heading and lateral step (side walls fix both; the forward distance, which they
// often leave free, stays the plane match's). False: not matched, the estimate's increment stands.
bool VerticalSlam::MatchKeyHeading() {
  if (!params_.key_heading_from_scans || horizontal_at_key_.size() < params_.heading_matcher.points_min ||
      horizontal_base_.size() < params_.heading_matcher.points_min) {
    return false;
  }
  const Pose2 guess = Between(T_map_base_h_at_key_, T_map_base_h_);
  // The returns in beam order in the base frame; the laser's position is not given here, so the
  // beams' incidence (the weights) is taken from the base origin.
  PlaneScan reference, scan;
  reference.points = horizontal_at_key_;
  scan.points = horizontal_base_;
  const PlaneMatchResult m = MatchPlaneScans(reference, scan, guess, params_.heading_matcher);
  if (!m.ok()) return false;
  horizontal_increment_ = Pose2{guess.x_m, m.T_ref_scan.y_m, m.T_ref_scan.yaw_rad};
  has_horizontal_increment_ = true;
  ++stats_.heading_matched_keys;
  return true;
}

// Step 5: forward, height and pitch from the plane; lateral and yaw from the horizontal.
Eigen::Isometry3d VerticalSlam::KeyToBase(const Pose2& T_key_base_plane) const {
  const Pose2 h = HorizontalSinceKey();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(h.yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-T_key_base_plane.yaw_rad, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(T_key_base_plane.x_m, h.y_m, T_key_base_plane.y_m);
  return T;
}

VerticalSlamUpdate VerticalSlam::AddVerticalScan(TimeUs time_us, const LaserScan& scan,
                                                 const MountPose& T_base_sensor) {
  VerticalSlamUpdate update;
  ++stats_.scans;
  // Step 3 first: the guess is needed whatever happens to the scan.
  // The horizontal estimate is a plan (2-D) estimate: the distance along the floor, which the
  // plane's u measures, is the plan distance over cos(pitch) (0.125 % more on a 5 % grade).
  // An odometer that already measures along the floor sets forward_is_plan = false.
  const double plan_to_floor = params_.forward_is_plan ? 1.0 / std::cos(FromIsometry(T_world_base_).pitch_rad) : 1.0;
  const double forward_m = Between(T_map_base_h_at_scan_, T_map_base_h_).x_m * plan_to_floor;
  T_map_base_h_at_scan_ = T_map_base_h_;
  Pose2 guess = T_key_base_plane_ * Pose2{forward_m, 0.0, 0.0};
  // The forward distance since the key comes from the horizontal estimate alone, never from
  // earlier plane matches: the matcher's prior on u is then anchored to the horizontal
  // estimate, and a small grip of noisy near returns on u cannot add up scan after scan.
  u_horizontal_since_key_m_ += forward_m * std::cos(T_key_base_plane_.yaw_rad);
  guess.x_m = u_horizontal_since_key_m_;

  PlaneScan plane;  // step 1
  plane.origin_m = Eigen::Vector2d(T_base_sensor.x_m, T_base_sensor.z_m);
  PointCloud2& points = plane.points;
  std::string why;
  if (!VerticalScanToPlane(scan, T_base_sensor, &points, &why)) {
    update.failure = why;
  } else {
    if (params_.filters.wall_filter) {  // step 2
      update.wall = FindWallCrossing(horizontal_base_, T_base_sensor.y_m, params_.filters);
      if (update.wall.grazed) {
        update.wall_points_dropped = DropBeyond(update.wall.forward_m - params_.filters.wall_margin_m, &points);
        if (update.wall_points_dropped > 0) ++stats_.wall_filtered_scans;
      }
    }
    update.points = points.size();
    if (points.size() < params_.matcher.points_min) {
      update.failure = "vertical scan: only " + std::to_string(points.size()) + " real returns (points_min " +
                       std::to_string(params_.matcher.points_min) + ")";
    }
  }
  if (update.ok() && !points.empty()) last_plane_points_ = points;

  if (update.ok() && !has_key_) {  // the first usable scan starts the chain where we are
    T_key_base_plane_ = guess;
    T_world_base_ = T_world_key_ * KeyToBase(guess);
    MakeKey({plane});
    update.new_key = true;
    update.T_world_base = T_world_base();
    ++stats_.matched;
    return update;
  }
  if (update.ok()) {  // step 4
    // The key scan only, not the whole key: per scan the match's noise does not add up, and
    // it keeps the cost of a scan at one match.
    const PlaneMatchResult match = MatchPlaneScans(key_.front(), plane, guess, params_.matcher);
    if (match.ok()) {
      T_key_base_plane_ = match.T_ref_scan;
      update.matched = true;
      update.degenerate = match.degenerate;
      ++stats_.matched;
      stats_.degenerate += match.degenerate ? 1 : 0;
    } else {
      update.failure = "vertical scan match: " + match.failure;
    }
  }
  if (!update.ok()) {
    T_key_base_plane_ = guess;
    ++stats_.failures;
  }
  T_world_base_ = T_world_key_ * KeyToBase(T_key_base_plane_);  // step 5
  update.T_world_base = T_world_base();

  const Pose2 h = HorizontalSinceKey();  // step 6
  const bool moved = std::abs(T_key_base_plane_.x_m) >= params_.key_distance_m ||
                     std::abs(T_key_base_plane_.yaw_rad) >= params_.key_pitch_rad ||
                     std::abs(h.yaw_rad) >= params_.key_yaw_rad;
  if (update.matched && moved) {
    std::vector<PlaneScan> key_set{plane};
    for (PlaneScan& s : RecentInScanFrame()) key_set.push_back(std::move(s));  // before PlaceKey moves the pose
    if (MatchKeyHeading()) T_world_base_ = T_world_key_ * KeyToBase(T_key_base_plane_);
    PlaceKey(plane);
    update.T_world_base = T_world_base();
    MakeKey(std::move(key_set));
    update.new_key = true;
  } else if (update.matched && params_.key_scans > 1) {
    recent_.push_back(RecentScan{plane, T_world_base_});
    if (static_cast<std::int64_t>(recent_.size()) > params_.key_scans - 1) recent_.erase(recent_.begin());
  } else if (!update.matched && points.size() >= params_.matcher.points_min) {
    past_keys_.clear();  // a new chain: the earlier keys and scans are not tied to it
    has_key_ = false;
    MakeKey({plane});  // a usable scan that does not match: restart the chain here
    update.new_key = true;
  }
  return update;
}

HorizontalFilterResult VerticalSlam::FilterHorizontal(const LaserScan& scan, const MountPose& T_base_sensor) const {
  if (!params_.filters.floor_filter) {
    HorizontalFilterResult result;
    result.scan = scan;
    result.not_applied = "floor_filter is off";
    return result;
  }
  std::string why;
  if (!IsLevelMount(T_base_sensor, &why) || last_plane_points_.empty()) {
    HorizontalFilterResult result;
    result.scan = scan;
    result.not_applied = why.empty() ? "no vertical scan with returns yet" : why;
    return result;
  }
  const double cut_m = FindPlaneCut(last_plane_points_, T_base_sensor.z_m, params_.filters);
  return FilterHorizontalScan(scan, T_base_sensor, cut_m, params_.filters);
}

}  // namespace adit::slam
