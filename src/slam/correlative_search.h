// Coarse correlative scan matching: an exhaustive search over a window of poses around a
// guess, scoring each by how well the scan's points land on a likelihood grid of the
// reference. It gives the ICP refinement (slam/scan_matcher.h) a starting pose when there is
// no odometry, or when odometry is off by more than ICP's basin of convergence.
//
// Source: E. Olson, "Real-time correlative scan matching", ICRA 2009, sections III-IV (the
// single-resolution form; the window here is small enough not to need the two-level one).
//   1. Grid: a raster of the reference, each cell holding exp(-d^2 / (2 sigma^2)) for the
//      distance d to the nearest reference point (stamped within 3 sigma), quantised to
//      0..255 so sums are exact integers; cropped to where the scan can land.
//   2. For each yaw in the window: rotate the (subsampled) scan once, then for every point
//      add its row of grid cells to an accumulator over all x-y offsets of the window.
//   3. The best accumulator wins; ties go to the smaller offset from the guess, then to the
//      first in loop order, so the answer is unique.
//
// With branch_and_bound, step 2 is replaced by a depth-first branch and bound over the x-y
// window at each yaw (Hess et al., "Real-time loop closure in 2D LIDAR SLAM", ICRA 2016,
// sec. V-C): level h of a grid pyramid holds the largest cell of every 2^h x 2^h block of
// the likelihood grid, so the sum of a point set over level h bounds the score of every
// offset of a 2^h x 2^h block from above, exactly (integers). A block is pruned only when
// its bound is below the best score found so far, and leaves are compared by the same
// total order as step 3, so the answer is the exhaustive search's, bit for bit; it only
// visits fewer offsets, which is what makes a window of many metres affordable.
#pragma once

#include <cstdint>
#include <string>

#include "base/pose2.h"
#include "slam/point_cloud2.h"

namespace adit {

struct CorrelativeSearchParams {
  double resolution_m = 0.1;        // grid cell and x-y step: half of ICP's ~0.2 m basin
  double kernel_sigma_m = 0.1;      // likelihood blur: the scan's own point spacing at ~6 m
  double window_xy_m = 0.6;         // half-width of the x-y window: 0.5 m/s robot, 1 s gap
  double window_yaw_rad = 0.5;      // half-width of the yaw window (~29 degrees)
  double yaw_step_rad = 0.025;      // moves a point at 4 m by one cell
  std::int64_t points_max = 90;     // scan points scored (evenly subsampled): bounds the cost
  std::int64_t cells_max = 1 << 22; // grid size bound (16 MiB at 4 B per cell)
  // Same answer as the exhaustive search, fewer offsets scored (see the top of this file).
  // Off here; the loop matcher turns it on (slam/loop_closure.cc), where the window is wide.
  bool branch_and_bound = false;

  template <class V>
  void VisitFields(V& v) {
    v.Field("resolution_m", resolution_m, "m", "grid cell and x-y step of the window");
    v.Field("kernel_sigma_m", kernel_sigma_m, "m", "blur of the reference likelihood grid");
    v.Field("window_xy_m", window_xy_m, "m", "half-width of the searched x-y window");
    v.Field("window_yaw_rad", window_yaw_rad, "rad", "half-width of the searched yaw window");
    v.Field("yaw_step_rad", yaw_step_rad, "rad", "yaw step of the window");
    v.Field("points_max", points_max, "", "scan points scored, evenly subsampled");
    v.Field("cells_max", cells_max, "", "largest likelihood grid built, in cells");
    v.Field("branch_and_bound", branch_and_bound, "", "exact branch and bound instead of scoring every offset");
  }
  bool IsValid(std::string* why) const;
};

struct CorrelativeSearchResult {
  Pose2 T_ref_scan;         // best pose of the window (the guess if !found)
  double score = 0.0;       // mean likelihood of the scored points at that pose, 0..1
  bool found = false;       // false: inputs empty or the grid would exceed cells_max
  std::int64_t offsets_scored = 0;  // (x, y, yaw) offsets whose score or bound was summed
  std::string failure;      // why not found
};

// Step 1's quantised kernel, lround(255 exp(-x)) for x = d^2 / (2 sigma^2) >= 0, from a
// table (the same values as the exp, without one per cell); exposed for its test.
std::uint16_t CorrelativeKernelLevel(double x);

// Searches poses around T_ref_scan_guess. Points must be finite (slam/point_cloud2.h
// FinitePoints); `params` must be valid.
CorrelativeSearchResult CorrelativeSearch(const PointCloud2& reference, const PointCloud2& scan,
                                          const Pose2& T_ref_scan_guess,
                                          const CorrelativeSearchParams& params);

}  // namespace adit
