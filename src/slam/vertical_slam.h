// Vertical SLAM: the height and pitch of the vehicle from a forward laser whose scan plane
// is turned 90 degrees (SensorKind::kLaserVertical), combined with the horizontal 2-D
// estimate (x, y, yaw; slam/slam2d.h) into a pose (x, y, z, yaw, pitch). A pure class: no
// clock, file, thread or randomness; the same calls give the same numbers.
//
// Source: S. Thrun et al., "A system for volumetric robotic mapping of abandoned mines",
// CMU-CS-02-185 / ICRA 2003: "a second laser ... pointed forward, turned 90 degrees ... is
// used for SLAM in the vertical plane, which gives the vehicle's pitch and the height
// change", and "horizontal data removes artifacts from the vertical scans and vice versa"
// (slam/vertical_slam_filters.h). docs/vertical-slam.md has the model and its figures.
//
// Per vertical scan (AddVerticalScan):
//   1. Plane points (u, w) = (base x, base z) of the scan's real returns.
//   2. Wall-grazing filter with the latest horizontal returns (AddHorizontal).
//   3. Guess: the last scan's pose in the key frame, advanced by the forward component of the
//      horizontal increment since then (no height or pitch change), with u replaced by the
//      forward distance since the key by the horizontal estimate alone (the matcher's prior).
//   4. Match against the newest key scan (slam/vertical_plane_matcher.h: point-to-polyline,
//      weighted for grazing incidence; why not slam/scan_matcher.h as is is said there).
//      Floor and roof are two lines along u, so u is usually degenerate: the matcher leaves it
//      at the guess, which is the horizontal estimate's forward distance. A face across the
//      drift fixes u itself.
//   5. 3-D pose: T_world_base = T_world_key * T_key_base, where T_key_base takes forward
//      distance, height and pitch from the plane match and lateral motion and yaw from the
//      horizontal increment since the key.
//   6. Key scan: after key_distance_m forward, key_pitch_rad of pitch or key_yaw_rad of yaw
//      since the key, the scan becomes a key. Its heading change and lateral step since the
//      previous key are then matched on the horizontal returns (key_heading_from_scans), and
//      it is placed by one joint match against all scans of the previous key (key_scans).
//   A failed match (too few points, no fit) keeps the guess -- dead reckoning on the
//   horizontal estimate at the last pitch -- and says why; a scan with enough points then
//   restarts the key chain, so the next scans match again.
//
// Pitch follows sim::VehiclePose3 and ROS REP 103: rotation about base y, nose up is
// negative. The plane match's angle (from u towards w) is therefore -pitch. Pitch is
// relative: the estimate starts at the pitch given to the constructor (level by default).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "base/frame.h"
#include "base/pose2.h"
#include "base/time.h"
#include "slam/point_cloud2.h"
#include "slam/vertical_plane_matcher.h"
#include "slam/vertical_slam_filters.h"

namespace adit::slam {

// A vehicle pose in 3-D without roll: T_world_base = Translation(x, y, z) Rz(yaw) Ry(pitch).
struct Pose3 {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;  // about base y; nose up is negative (REP 103)
};

Eigen::Isometry3d ToIsometry(const Pose3& pose);
// Yaw and pitch of R = Rz(yaw) Ry(pitch) Rx(roll), roll dropped.
Pose3 FromIsometry(const Eigen::Isometry3d& T);

struct VerticalSlamParams {
  double key_distance_m = 4.0;     // forward motion that makes a new key (docs/vertical-slam.md: 0.5 m keys drifted)
  double key_pitch_rad = 0.02;     // ... or this pitch change (1.1 deg)
  double key_yaw_rad = 0.05;       // ... or this yaw: the plane then cuts the drift elsewhere
  // The horizontal estimate's forward increment is a plan distance (a 2-D pose, and the
  // simulator's wheel odometry: sim::OdometryModel integrates plan increments), so it is
  // divided by cos(pitch) for the distance along the floor. false: it is already along the
  // floor (a real wheel odometer), not divided.
  bool forward_is_plan = true;
  // A new key is placed by one more match against the newest key and up to key_references - 1
  // earlier keys at once (their points brought into the newest key's frame by the chain's own
  // poses), each no farther back than reference_distance_m_max. 1: the newest key only.
  // 3 (session 8): with the key heading from the scans, elevation over 300 m of 5 % grade
  // met 0.1 m on 40 of 40 runs (seeds 1-20, straight and weaving; largest 0.090 m), 1 gave
  // 38 of 40 (largest 0.106 m) -- docs/results.md "Vertical SLAM".
  std::int64_t key_references = 3;
  double reference_distance_m_max = 14.0;
  // A key is the key scan and up to key_scans - 1 matched scans just before it (brought into
  // its frame by their own matches); a new key scan is placed by one joint match against all
  // of the newest key's scans. Why: the key chain's pitch is a random walk of the range noise
  // of the one scan each key is the reference for; averaged over key_scans scans it shrinks
  // (level floor, 1 cm noise: RMS pitch error 122 -> 62 urad with 16; docs/notes-vertical-lean.md).
  // The new key scan alone is matched: its own noise cancels (placed by it, then a reference).
  // 1: the key scan alone.
  std::int64_t key_scans = 16;
  // Key to key, the heading change and lateral step come from matching the new key's
  // horizontal returns against the previous key's (the plane matcher, slam/vertical_plane_matcher.h,
  // on the horizontal plane: side walls seen at grazing incidence are what it is made for; the
  // horizontal estimate's increment as the guess and its prior on the forward distance), not
  // from the horizontal estimate.
  // Why: the plane match cannot see a heading error, and the vehicle's climb per metre is the
  // grade times the cosine of its heading off the fall line, so a heading error E (wheel
  // odometry: 0.005 rad/sqrt(m), 0.01 rad a 4 m key, summed key to key) loses about
  // grade * E^2 / 2 of climb per metre; over 300 m that was the weaving runs' largest error
  // (docs/notes-vertical-lean.md). false: the horizontal estimate's increment, as before.
  bool key_heading_from_scans = true;
  PlaneMatchParams heading_matcher;
  PlaneMatchParams matcher;
  VerticalFilterParams filters;

  template <class V>
  void VisitFields(V& v) {
    v.Field("key_distance_m", key_distance_m, "m", "forward motion from the last key that makes a key");
    v.Field("key_pitch_rad", key_pitch_rad, "rad", "pitch change from the last key that makes a key");
    v.Field("key_yaw_rad", key_yaw_rad, "rad", "yaw change from the last key that makes a key");
    v.Field("forward_is_plan", forward_is_plan, "", "the horizontal forward increment is a plan distance");
    v.Field("key_references", key_references, "", "keys a new key is matched against (newest included)");
    v.Field("reference_distance_m_max", reference_distance_m_max, "m", "an earlier key farther back is not matched");
    v.Field("key_scans", key_scans, "", "scans a key is made of (the key scan and those just before it)");
    v.Field("key_heading_from_scans", key_heading_from_scans, "",
            "key-to-key heading and lateral step from the horizontal returns");
    v.Group("heading_matcher", heading_matcher, "matcher of the key-to-key horizontal returns (slam/vertical_plane_matcher.h)");
    v.Group("matcher", matcher, "vertical-plane matcher (slam/vertical_plane_matcher.h)");
    v.Group("filters", filters, "wall-grazing and floor-hit filters (slam/vertical_slam_filters.h)");
  }
  bool IsValid(std::string* why) const;
};

// What one AddVerticalScan did.
struct VerticalSlamUpdate {
  Pose3 T_world_base;             // the pose after this scan (on failure: the guess)
  bool matched = false;           // the plane match was used
  bool degenerate = false;        // the match left a direction (usually forward) to the guess
  bool new_key = false;           // this scan is a key scan now
  int points = 0;                 // plane points after the filter
  int wall_points_dropped = 0;    // plane points dropped as returns of a grazed wall
  WallCrossing wall;              // the wall the plane meets, from the horizontal scan
  std::string failure;            // empty on success; else why the scan was not used

  bool ok() const { return failure.empty(); }
};

struct VerticalSlamStats {
  std::int64_t scans = 0;
  std::int64_t matched = 0;
  std::int64_t failures = 0;
  std::int64_t keys = 0;
  std::int64_t degenerate = 0;
  std::int64_t wall_filtered_scans = 0;
  std::int64_t heading_matched_keys = 0;  // keys whose heading came from the horizontal returns
};

class VerticalSlam {
 public:
  // params must be valid (checked); T_world_base_start is the pose at the first scan.
  explicit VerticalSlam(const VerticalSlamParams& params, const Pose3& T_world_base_start = {});

  // The horizontal estimate now: T_map_base of the 2-D SLAM (only differences matter) and
  // the horizontal scan's returns in the base frame in beam order (ScanToPointCloud), for the
  // wall-grazing filter. Call it before the vertical scan of the same instant.
  void AddHorizontal(TimeUs time_us, const Pose2& T_map_base, const PointCloud2& horizontal_base);

  // One vertical scan with its mount (plane = base x-z). Times must not decrease.
  VerticalSlamUpdate AddVerticalScan(TimeUs time_us, const LaserScan& scan, const MountPose& T_base_sensor);

  // The floor-hit filter for a horizontal scan, from the last vertical scan that had points
  // (nothing is dropped before one). Returns the scan to give the 2-D SLAM.
  HorizontalFilterResult FilterHorizontal(const LaserScan& scan, const MountPose& T_base_sensor) const;

  Pose3 T_world_base() const { return FromIsometry(T_world_base_); }
  const VerticalSlamStats& stats() const { return stats_; }
  const VerticalSlamParams& params() const { return params_; }

 private:
  void MakeKey(std::vector<PlaneScan> key_set);
  void PlaceKey(const PlaneScan& plane);
  std::vector<PlaneScan> RecentInScanFrame() const;
  PlaneScan InKeyFrame(const PlaneScan& scan, const Eigen::Isometry3d& T_world_scan) const;
  Eigen::Isometry3d KeyToBase(const Pose2& T_key_base_plane) const;
  Pose2 HorizontalSinceKey() const;
  bool MatchKeyHeading();

  VerticalSlamParams params_;
  Eigen::Isometry3d T_world_base_;
  Eigen::Isometry3d T_world_key_;
  std::vector<PlaneScan> key_;      // the key scan first, then the scans just before it, in its frame
  struct PastKey {
    std::vector<PlaneScan> scans;
    Eigen::Isometry3d T_world_key;
  };
  std::vector<PastKey> past_keys_;  // earlier keys of this chain, oldest first (key_references - 1 at most)
  struct RecentScan {
    PlaneScan scan;
    Eigen::Isometry3d T_world_base;
  };
  std::vector<RecentScan> recent_;  // matched scans since the key, oldest first (key_scans - 1 at most)
  bool has_key_ = false;
  bool has_horizontal_ = false;
  Pose2 T_key_base_plane_;          // last scan in the newest key's plane frame
  double u_horizontal_since_key_m_ = 0.0;  // forward distance since the key, horizontal only
  Pose2 T_map_base_h_;              // latest horizontal estimate
  Pose2 T_map_base_h_at_key_;       // horizontal estimate when the newest key was made
  Pose2 T_map_base_h_at_scan_;      // horizontal estimate at the last vertical scan
  PointCloud2 horizontal_base_;     // latest horizontal returns
  PointCloud2 horizontal_at_key_;   // the horizontal returns when the newest key was made
  bool has_horizontal_increment_ = false;  // horizontal_increment_ replaces the estimate's (a new key)
  Pose2 horizontal_increment_;      // key to now, from the horizontal returns
  PointCloud2 last_plane_points_;   // latest vertical plane points, for the floor-hit filter
  VerticalSlamStats stats_;
};

}  // namespace adit::slam
