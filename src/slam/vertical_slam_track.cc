#include "slam/vertical_slam_track.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "base/pose2.h"
#include "slam/point_cloud2.h"

namespace adit::slam {
namespace {

// Poses time-ordered: the pose at t, linear between its neighbours (yaw the short way),
// clamped at the ends. `poses` must not be empty.
Pose2 InterpolatePose2(const std::vector<StampedPose>& poses, TimeUs t) {
  auto after = std::lower_bound(poses.begin(), poses.end(), t,
                                [](const StampedPose& p, TimeUs time) { return p.time_us < time; });
  if (after == poses.begin()) return after->T_map_base;
  if (after == poses.end()) return poses.back().T_map_base;
  const Pose2& a = (after - 1)->T_map_base;
  const Pose2& b = after->T_map_base;
  const double f = static_cast<double>(t - (after - 1)->time_us) / static_cast<double>(after->time_us - (after - 1)->time_us);
  return Pose2{a.x_m + f * (b.x_m - a.x_m), a.y_m + f * (b.y_m - a.y_m),
               WrapAngle(a.yaw_rad + f * WrapAngle(b.yaw_rad - a.yaw_rad))};
}

std::vector<StampedPose> OdometryReadings(const std::vector<Frame>& frames, int odometry_id) {
  std::vector<StampedPose> readings;
  for (const Frame& frame : frames) {
    if (const auto* o = std::get_if<Odometry>(&frame.data); o && o->sensor_id == odometry_id) {
      readings.push_back({frame.time_us, Pose2{o->x_m, o->y_m, o->yaw_rad}});
    }
  }
  return readings;
}

}  // namespace

Outcome<VerticalTrack> TrackVertical(const VerticalTrackInput& input) {
  if (input.sensors == nullptr || input.frames == nullptr || input.horizontal == nullptr) {
    return Error{"vertical SLAM: no log or horizontal estimate given"};
  }
  const SensorInfo* vertical = input.vertical_laser_id >= 0
                                   ? input.sensors->Find(static_cast<std::uint16_t>(input.vertical_laser_id))
                                   : nullptr;
  if (vertical == nullptr || vertical->kind != SensorKind::kLaserVertical) {
    return Error{"vertical SLAM: sensor " + std::to_string(input.vertical_laser_id) + " is not a vertical laser"};
  }
  if (input.horizontal->empty()) return Error{"vertical SLAM: the horizontal estimate is empty"};
  std::string why;
  if (!input.params.IsValid(&why)) return Error{"vertical SLAM params: " + why};
  const SensorInfo* horizontal_laser =
      input.horizontal_laser_id >= 0 ? input.sensors->Find(static_cast<std::uint16_t>(input.horizontal_laser_id))
                                     : nullptr;

  VerticalTrack track;
  const std::vector<StampedPose> odometry =
      input.odometry_id >= 0 ? OdometryReadings(*input.frames, input.odometry_id) : std::vector<StampedPose>{};
  track.forward_from_odometry = odometry.size() >= 2;
  std::size_t total = 0;
  for (const Frame& frame : *input.frames) {
    if (const auto* s = std::get_if<LaserScan>(&frame.data); s && s->sensor_id == vertical->id) ++total;
  }

  // The combined horizontal input H: H_k = H_{k-1} * (forward from odometry, lateral and
  // yaw from the 2-D estimate), both increments taken between consecutive vertical scans.
  std::optional<VerticalSlam> slam;
  Pose2 H, S_previous, O_previous;
  PointCloud2 horizontal_returns;
  for (const Frame& frame : *input.frames) {
    const auto* scan = std::get_if<LaserScan>(&frame.data);
    if (scan == nullptr) continue;
    if (horizontal_laser != nullptr && scan->sensor_id == horizontal_laser->id) {
      horizontal_returns = ScanToPointCloud(*scan, horizontal_laser->T_base_sensor);
      continue;
    }
    if (scan->sensor_id != vertical->id) continue;
    const TimeUs t = frame.time_us;
    const Pose2 S = InterpolatePose2(*input.horizontal, t);
    const Pose2 O = track.forward_from_odometry ? InterpolatePose2(odometry, t) : S;
    if (!slam) {
      // The 3-D map starts where the 2-D one is, at height 0 and level.
      H = S;
      slam.emplace(input.params, Pose3{S.x_m, S.y_m, 0.0, S.yaw_rad, 0.0});
    } else {
      const Pose2 ds = Between(S_previous, S);
      H = H * Pose2{Between(O_previous, O).x_m, ds.y_m, ds.yaw_rad};
    }
    S_previous = S;
    O_previous = O;
    slam->AddHorizontal(t, H, horizontal_returns);
    const VerticalSlamUpdate update = slam->AddVerticalScan(t, *scan, vertical->T_base_sensor);
    if (!update.ok() && track.first_failure.empty()) {
      track.first_failure = "t " + std::to_string(t) + " us: " + update.failure;
    }
    track.poses.push_back({t, update.T_world_base});
    if (input.progress && input.progress_every > 0 && track.poses.size() % input.progress_every == 0) {
      input.progress(track.poses.size(), total);
    }
  }
  if (slam) track.stats = slam->stats();
  return track;
}

Eigen::Isometry3d TrackPoseAt(const std::vector<StampedPose3>& track, TimeUs t) {
  auto after = std::lower_bound(track.begin(), track.end(), t,
                                [](const StampedPose3& p, TimeUs time) { return p.time_us < time; });
  if (after == track.begin()) return ToIsometry(after->T_world_base);
  if (after == track.end()) return ToIsometry(track.back().T_world_base);
  const Pose3& a = (after - 1)->T_world_base;
  const Pose3& b = after->T_world_base;
  const double f = static_cast<double>(t - (after - 1)->time_us) / static_cast<double>(after->time_us - (after - 1)->time_us);
  Pose3 p;
  p.x_m = a.x_m + f * (b.x_m - a.x_m);
  p.y_m = a.y_m + f * (b.y_m - a.y_m);
  p.z_m = a.z_m + f * (b.z_m - a.z_m);
  p.yaw_rad = WrapAngle(a.yaw_rad + f * WrapAngle(b.yaw_rad - a.yaw_rad));
  p.pitch_rad = a.pitch_rad + f * (b.pitch_rad - a.pitch_rad);
  return ToIsometry(p);
}

}  // namespace adit::slam
