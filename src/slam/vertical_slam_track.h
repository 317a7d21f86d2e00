// Vertical SLAM over a whole log (issue 6): the offline pass `adit map` makes after the 2-D
// SLAM. It feeds slam/vertical_slam.h the log's vertical scans in log order with the
// horizontal estimate interpolated to each scan's stamp and the latest horizontal returns
// (for the wall-grazing filter), and gives a 3-D pose (x, y, z, yaw, pitch) per vertical scan.
//
// The horizontal input VerticalSlam gets is built from two sources (docs/vertical-slam.md,
// "In adit map"): the forward distance from wheel odometry when there is odometry, the
// lateral motion and yaw from the 2-D estimate. Why: in a drift whose only features are the
// side walls, floor and roof, the 2-D SLAM and the vertical plane match are both degenerate
// along the drift and only odometry measures the distance driven (Slam2d reported ~40 % of it
// in the 300 m ramp drift); where the vertical laser sees a face across the drift, the plane
// match outweighs its 2 cm prior on the forward distance and fixes it itself.
//
// Pure: no clock, file or printing (progress goes through a callback); same frames, same
// numbers.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "base/error.h"
#include "base/frame.h"
#include "io/map_writers.h"
#include "slam/vertical_slam.h"

namespace adit::slam {

struct StampedPose3 {
  TimeUs time_us = 0;
  Pose3 T_world_base;
};

struct VerticalTrackInput {
  const SensorTable* sensors = nullptr;
  const std::vector<Frame>* frames = nullptr;
  // The 2-D estimate, time-ordered (Slam2d's trajectory: one pose per horizontal scan).
  const std::vector<StampedPose>* horizontal = nullptr;
  int horizontal_laser_id = -1;  // its scans feed the wall-grazing filter; -1: none
  int vertical_laser_id = -1;    // required
  int odometry_id = -1;          // the forward distance comes from it; -1: from `horizontal`
  VerticalSlamParams params;
  // Called every `progress_every` vertical scans with (done, total); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
  std::size_t progress_every = 5000;
};

struct VerticalTrack {
  std::vector<StampedPose3> poses;  // one per vertical scan, in log order
  VerticalSlamStats stats;
  bool forward_from_odometry = false;
  std::string first_failure;  // the first scan VerticalSlam could not use, and why; empty: none
};

// An error names the missing input (no vertical laser in the table, an empty horizontal
// estimate). Scans VerticalSlam cannot use are counted, not errors.
Outcome<VerticalTrack> TrackVertical(const VerticalTrackInput& input);

// The track's pose at time t: linear between the two poses around t (yaw the short way),
// clamped at the ends. The track must not be empty.
Eigen::Isometry3d TrackPoseAt(const std::vector<StampedPose3>& track, TimeUs t);

}  // namespace adit::slam
