// An occupancy grid rendered from scans at their (optimised) poses: the picture of a 2-D map,
// and the PGM a ROS map_server serves. Log-odds per cell (S. Thrun, W. Burgard, D. Fox,
// "Probabilistic Robotics", 2005, sec. 9.2, the inverse sensor model simplified to "free along
// the beam, occupied at its end"):
//   1. Keep scans that moved key_distance_m or turned key_yaw_rad from the last one kept
//      (a standing robot would otherwise count one view hundreds of times).
//   2. For each beam with a real return (0 < r < range_max): cells along the ray, up to
//      min(r, range_m_max), lose log_odds_free (integer DDA walk); the end cell gains
//      log_odds_hit, if r <= range_m_max. Beams at max range clear up to range_m_max.
//   3. Clamp to [-clamp, clamp]; a cell never touched is unknown.
// Integers throughout the accumulation (log-odds in hundredths), so the grid is exact and the
// same on every compiler.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/frame.h"
#include "base/pose2.h"
#include "io/map_writers.h"

namespace adit::slam {

struct OccupancyGridParams {
  double resolution_m = 0.05;       // cell edge: the lasers' ~1-2 cm noise and typical maps
  double range_m_max = 20.0;        // beams are traced this far at most
  double key_distance_m = 0.1;      // step 1
  double key_yaw_rad = 0.05;        // step 1
  std::int64_t log_odds_hit = 90;   // hundredths; p = 0.71 per hit
  std::int64_t log_odds_free = 40;  // hundredths; p = 0.40 per pass
  std::int64_t log_odds_clamp = 500;
  std::int64_t cells_max = 1 << 26; // 64 M cells (256 MiB at 4 B): bounds the raster
  double margin_m = 1.0;            // border around the mapped area

  template <class V>
  void VisitFields(V& v) {
    v.Field("resolution_m", resolution_m, "m", "cell edge of the occupancy grid");
    v.Field("range_m_max", range_m_max, "m", "beams are traced this far at most");
    v.Field("key_distance_m", key_distance_m, "m", "motion between two scans drawn");
    v.Field("key_yaw_rad", key_yaw_rad, "rad", "rotation between two scans drawn");
    v.Field("log_odds_hit", log_odds_hit, "1/100", "log-odds added at a beam's end");
    v.Field("log_odds_free", log_odds_free, "1/100", "log-odds removed along a beam");
    v.Field("log_odds_clamp", log_odds_clamp, "1/100", "log-odds limit either way");
    v.Field("cells_max", cells_max, "", "largest grid drawn, in cells");
    v.Field("margin_m", margin_m, "m", "border around the mapped area");
  }
  bool IsValid(std::string* why) const;
};

struct PosedScan {
  Pose2 T_map_base;
  const LaserScan* scan = nullptr;  // not owned
  MountPose T_base_sensor;
};

// The grid as an image (254 free, 0 occupied, 205 unknown, io/map_writers.h), or an error when
// it would exceed cells_max.
Outcome<GridImage> RenderOccupancyGrid(const std::vector<PosedScan>& scans, const OccupancyGridParams& params);

}  // namespace adit::slam
