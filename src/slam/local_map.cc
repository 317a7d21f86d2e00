#include "slam/local_map.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "base/check.h"

namespace adit::slam {

PointCloud2 VoxelDownsample(const PointCloud2& cloud, double voxel_m, std::int64_t points_max) {
  ADIT_CHECK(voxel_m > 0.0 && points_max > 0);
  struct Keyed {
    std::int64_t ix, iy;
    std::int64_t index;
  };
  std::vector<Keyed> keyed;
  keyed.reserve(cloud.points_m.size());
  for (std::size_t i = 0; i < cloud.points_m.size(); ++i) {
    const Eigen::Vector2d& p = cloud.points_m[i];
    keyed.push_back({static_cast<std::int64_t>(std::floor(p.x() / voxel_m)),
                     static_cast<std::int64_t>(std::floor(p.y() / voxel_m)), static_cast<std::int64_t>(i)});
  }
  // Sorting by (voxel, input index) makes the first point of each voxel the survivor.
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return std::tie(a.ix, a.iy, a.index) < std::tie(b.ix, b.iy, b.index);
  });
  std::vector<std::int64_t> kept;
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].ix != keyed[i - 1].ix || keyed[i].iy != keyed[i - 1].iy) kept.push_back(keyed[i].index);
  }
  std::sort(kept.begin(), kept.end());
  const std::int64_t n = static_cast<std::int64_t>(kept.size());
  const std::int64_t out_n = std::min(n, points_max);
  PointCloud2 out;
  out.points_m.reserve(out_n);
  for (std::int64_t k = 0; k < out_n; ++k) {
    // Even subsampling in integers: index k * n / out_n, exact.
    out.points_m.push_back(cloud.points_m[kept[k * n / out_n]]);
  }
  return out;
}

}  // namespace adit::slam
