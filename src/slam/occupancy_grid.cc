#include "slam/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "slam/point_cloud2.h"

namespace adit::slam {
namespace {

struct Ray {
  Eigen::Vector2d origin_m;
  Eigen::Vector2d end_m;
  bool hit = false;  // the end is a return (not cut at range_m_max)
};

// Step 1 and the beams of step 2, in the map frame.
std::vector<Ray> CollectRays(const std::vector<PosedScan>& scans, const OccupancyGridParams& params) {
  std::vector<Ray> rays;
  const Pose2* last = nullptr;
  for (const PosedScan& posed : scans) {
    if (last != nullptr) {
      const Pose2 moved = Between(*last, posed.T_map_base);
      if (std::hypot(moved.x_m, moved.y_m) < params.key_distance_m && std::abs(moved.yaw_rad) < params.key_yaw_rad) continue;
    }
    last = &posed.T_map_base;
    const PointCloud2 cloud_base = ScanToPointCloud(*posed.scan, posed.T_base_sensor);
    const Point2 origin = posed.T_map_base * Point2{posed.T_base_sensor.x_m, posed.T_base_sensor.y_m};
    const Eigen::Vector2d origin_m(origin.x_m, origin.y_m);
    for (const Eigen::Vector2d& p : cloud_base.points_m) {
      const Point2 q = posed.T_map_base * Point2{p.x(), p.y()};
      Eigen::Vector2d end_m(q.x_m, q.y_m);
      const double range_m = (end_m - origin_m).norm();
      if (!std::isfinite(range_m)) continue;
      Ray ray{origin_m, end_m, true};
      if (range_m > params.range_m_max) {
        ray.end_m = origin_m + (end_m - origin_m) * (params.range_m_max / range_m);
        ray.hit = false;
      }
      rays.push_back(ray);
    }
  }
  return rays;
}

}  // namespace

bool OccupancyGridParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(resolution_m > 0.0) || !(range_m_max > 0.0) || !(margin_m >= 0.0)) return fail("occupancy grid lengths must be > 0");
  if (!(key_distance_m >= 0.0) || !(key_yaw_rad >= 0.0)) return fail("occupancy grid key thresholds must be >= 0");
  if (log_odds_hit <= 0 || log_odds_free <= 0 || log_odds_clamp <= 0) return fail("occupancy grid log-odds must be > 0");
  if (cells_max < 1) return fail("occupancy grid cells_max must be >= 1");
  return true;
}

Outcome<GridImage> RenderOccupancyGrid(const std::vector<PosedScan>& scans, const OccupancyGridParams& params) {
  const std::vector<Ray> rays = CollectRays(scans, params);
  if (rays.empty()) return Error{"occupancy grid: no returns to draw"};
  double x_min = rays[0].origin_m.x(), x_max = x_min, y_min = rays[0].origin_m.y(), y_max = y_min;
  for (const Ray& ray : rays) {
    for (const Eigen::Vector2d& p : {ray.origin_m, ray.end_m}) {
      x_min = std::min(x_min, p.x()), x_max = std::max(x_max, p.x());
      y_min = std::min(y_min, p.y()), y_max = std::max(y_max, p.y());
    }
  }
  GridImage image;
  image.resolution_m = params.resolution_m;
  image.origin_x_m = std::floor((x_min - params.margin_m) / params.resolution_m) * params.resolution_m;
  image.origin_y_m = std::floor((y_min - params.margin_m) / params.resolution_m) * params.resolution_m;
  const double width = std::ceil((x_max + params.margin_m - image.origin_x_m) / params.resolution_m);
  const double height = std::ceil((y_max + params.margin_m - image.origin_y_m) / params.resolution_m);
  if (width * height > static_cast<double>(params.cells_max)) return Error{"occupancy grid: larger than cells_max"};
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  std::vector<std::int32_t> log_odds(static_cast<std::size_t>(image.width) * image.height, 0);
  std::vector<std::uint8_t> touched(log_odds.size(), 0);
  auto cell_of = [&](const Eigen::Vector2d& p, int* ix, int* iy) {
    *ix = std::clamp(static_cast<int>(std::floor((p.x() - image.origin_x_m) / params.resolution_m)), 0, image.width - 1);
    *iy = std::clamp(static_cast<int>(std::floor((p.y() - image.origin_y_m) / params.resolution_m)), 0, image.height - 1);
  };
  const std::int32_t clamp = static_cast<std::int32_t>(params.log_odds_clamp);
  auto add = [&](int ix, int iy, std::int64_t delta) {
    const std::size_t i = static_cast<std::size_t>(iy) * image.width + ix;
    log_odds[i] = static_cast<std::int32_t>(std::clamp<std::int64_t>(log_odds[i] + delta, -clamp, clamp));
    touched[i] = 1;
  };
  for (const Ray& ray : rays) {
    int x0, y0, x1, y1;
    cell_of(ray.origin_m, &x0, &y0);
    cell_of(ray.end_m, &x1, &y1);
    // Step 2: Bresenham from the origin cell to the end cell, the end excluded.
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
    const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    int error = dx + dy;
    while (x0 != x1 || y0 != y1) {
      add(x0, y0, -params.log_odds_free);
      const int e2 = 2 * error;
      if (e2 >= dy) error += dy, x0 += sx;
      if (e2 <= dx) error += dx, y0 += sy;
    }
    if (ray.hit) add(x1, y1, params.log_odds_hit);
  }
  // Step 3 and the image: top row = largest y.
  image.pixels.assign(log_odds.size(), kPixelUnknown);
  for (int iy = 0; iy < image.height; ++iy) {
    for (int ix = 0; ix < image.width; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * image.width + ix;
      if (!touched[i] || log_odds[i] == 0) continue;
      image.pixels[static_cast<std::size_t>(image.height - 1 - iy) * image.width + ix] =
          log_odds[i] > 0 ? kPixelOccupied : kPixelFree;
    }
  }
  return image;
}

}  // namespace adit::slam
