// Local maps of 2-D SLAM (docs/slam2d.md): a piece of the trajectory about local_map
// distance_m long, with its anchor pose (the pose of its first scan) and the points of its
// key scans in the anchor frame, thinned to one per voxel so that a local map's memory is
// bounded by its area, not by how long the vehicle stood in it. Local maps are the vertices
// of the pose graph; loop closure aligns one local map's points with another's.
#pragma once

#include <cstdint>
#include <vector>

#include "base/pose2.h"
#include "base/time.h"
#include "slam/point_cloud2.h"

namespace adit::slam {

struct LocalMap {
  std::int64_t index = 0;        // vertex index in the pose graph
  TimeUs start_time_us = 0;      // time of the anchor scan
  Pose2 T_front_anchor;          // anchor in the front end's (never corrected) frame
  PointCloud2 cloud_anchor;      // key-scan points in the anchor frame
  double distance_m = 0.0;       // path length travelled since the anchor
  std::int64_t key_scans = 0;    // key scans whose points were added
  bool finished = false;         // no more points will be added; cloud is thinned
};

// The first point of `cloud` (in input order) in each square voxel of edge voxel_m; the
// kept points stay in input order. Deterministic: voxels are keyed by integer coordinates and
// sorted, never hashed. points_max bounds the result (evenly subsampled beyond it).
PointCloud2 VoxelDownsample(const PointCloud2& cloud, double voxel_m, std::int64_t points_max);

}  // namespace adit::slam
