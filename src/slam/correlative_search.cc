#include "slam/correlative_search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace adit {
namespace {

// Step 1: the likelihood raster of the reference.
struct LikelihoodGrid {
  double x0_m = 0.0;  // world position of cell (0, 0)'s lower-left corner
  double y0_m = 0.0;
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> cells;  // row-major, 0..255
};

struct Box {
  Eigen::Vector2d min_m;
  Eigen::Vector2d max_m;
};

Box BoundingBox(const PointCloud2& cloud) {
  Box box{cloud.points_m[0], cloud.points_m[0]};
  for (const Eigen::Vector2d& p : cloud.points_m) {
    box.min_m = box.min_m.cwiseMin(p);
    box.max_m = box.max_m.cwiseMax(p);
  }
  return box;
}

// The grid covers the reference (plus the kernel) where the scan can land from any pose of
// the window: around the guess, out to the scan's farthest point plus the x-y window.
bool MakeGrid(const PointCloud2& reference, const PointCloud2& scan, const Pose2& guess,
              const CorrelativeSearchParams& params, LikelihoodGrid* grid) {
  const double kernel_m = 3.0 * params.kernel_sigma_m;
  double radius_m = 0.0;
  for (const Eigen::Vector2d& p : scan.points_m) radius_m = std::max(radius_m, p.norm());
  const double reach_m = radius_m + params.window_xy_m + kernel_m + params.resolution_m;
  Box box = BoundingBox(reference);
  box.min_m = box.min_m.array() - kernel_m;
  box.max_m = box.max_m.array() + kernel_m;
  box.min_m = box.min_m.cwiseMax(Eigen::Vector2d(guess.x_m - reach_m, guess.y_m - reach_m));
  box.max_m = box.max_m.cwiseMin(Eigen::Vector2d(guess.x_m + reach_m, guess.y_m + reach_m));
  if (!(box.max_m.x() > box.min_m.x() && box.max_m.y() > box.min_m.y())) return false;
  const double width = std::ceil((box.max_m.x() - box.min_m.x()) / params.resolution_m) + 1.0;
  const double height = std::ceil((box.max_m.y() - box.min_m.y()) / params.resolution_m) + 1.0;
  if (width * height > static_cast<double>(params.cells_max)) return false;
  grid->x0_m = box.min_m.x();
  grid->y0_m = box.min_m.y();
  grid->width = static_cast<int>(width);
  grid->height = static_cast<int>(height);
  grid->cells.assign(static_cast<std::size_t>(grid->width) * grid->height, 0);
  return true;
}

// The quantised kernel lround(255 exp(-x)) for x = d^2 / (2 sigma^2), without an exp per
// cell: a table over x in buckets of 1/1024, each holding the value shared by the whole
// bucket, or -1 where the value changes inside it (or comes within 1e-9 of a rounding
// boundary, where exp's last bit could decide), which then computes exp exactly as before.
// The function decreases with x, so equal rounded values at both ends, clear of the
// boundaries, hold for the whole bucket: the value is the same as the exp's, bit for bit.
class KernelLevels {
 public:
  KernelLevels() {
    table_.resize(static_cast<std::size_t>(std::ceil(kZeroFrom * kPerUnit)) + 1);
    for (std::size_t i = 0; i < table_.size(); ++i) {
      const double hi = 255.0 * std::exp(-static_cast<double>(i) / kPerUnit);        // at the bucket's start
      const double lo = 255.0 * std::exp(-static_cast<double>(i + 1) / kPerUnit);    // at its end
      const long level = std::lround(hi);
      const bool clear = level == std::lround(lo) && lo > level - 0.5 + 1e-9 && hi < level + 0.5 - 1e-9;
      table_[i] = clear ? static_cast<int>(level) : -1;
    }
  }

  std::uint16_t operator()(double x) const {
    if (!(x < kZeroFrom)) return 0;  // 255 exp(-x) < 0.5 by a wide margin
    const int level = table_[static_cast<std::size_t>(x * kPerUnit)];
    if (level >= 0) return static_cast<std::uint16_t>(level);
    return static_cast<std::uint16_t>(std::lround(255.0 * std::exp(-x)));
  }

 private:
  static constexpr double kPerUnit = 1024.0;
  static constexpr double kZeroFrom = 6.2344 + 1e-3;  // ln(510) = 6.2344: the value rounds to 0
  std::vector<int> table_;
};

const KernelLevels& Levels() {
  static const KernelLevels levels;  // the same table for every sigma: it is over x
  return levels;
}

// Each cell keeps the largest kernel value of any reference point: max is order-free.
void StampReference(const PointCloud2& reference, const CorrelativeSearchParams& params,
                    LikelihoodGrid* grid) {
  const double res_m = params.resolution_m;
  const int radius = static_cast<int>(std::ceil(3.0 * params.kernel_sigma_m / res_m));
  const double inv_two_sigma2 = 1.0 / (2.0 * params.kernel_sigma_m * params.kernel_sigma_m);
  const KernelLevels& levels = Levels();
  for (const Eigen::Vector2d& p : reference.points_m) {
    const int cx = static_cast<int>(std::floor((p.x() - grid->x0_m) / res_m));
    const int cy = static_cast<int>(std::floor((p.y() - grid->y0_m) / res_m));
    for (int iy = std::max(0, cy - radius); iy <= std::min(grid->height - 1, cy + radius); ++iy) {
      const double dy_m = grid->y0_m + (iy + 0.5) * res_m - p.y();
      for (int ix = std::max(0, cx - radius); ix <= std::min(grid->width - 1, cx + radius);
           ++ix) {
        const double dx_m = grid->x0_m + (ix + 0.5) * res_m - p.x();
        const std::uint16_t value = levels((dx_m * dx_m + dy_m * dy_m) * inv_two_sigma2);
        std::uint16_t& cell = grid->cells[static_cast<std::size_t>(iy) * grid->width + ix];
        cell = std::max(cell, value);
      }
    }
  }
}

std::vector<Eigen::Vector2d> Subsample(const PointCloud2& scan, std::int64_t points_max) {
  const std::int64_t n = scan.size();
  const std::int64_t stride = std::max<std::int64_t>(1, (n + points_max - 1) / points_max);
  std::vector<Eigen::Vector2d> points_m;
  for (std::int64_t i = 0; i < n; i += stride) points_m.push_back(scan.points_m[i]);
  return points_m;
}

// Step 2 for one yaw: accumulator[(dy + n) * side + (dx + n)] sums the grid under every
// point shifted by (dx, dy) cells.
void ScoreYaw(const LikelihoodGrid& grid, const std::vector<Eigen::Vector2d>& points_m,
              const Pose2& pose, int n, double res_m, std::vector<std::uint32_t>* accumulator) {
  const int side = 2 * n + 1;
  std::fill(accumulator->begin(), accumulator->end(), 0u);
  const double c = std::cos(pose.yaw_rad);
  const double s = std::sin(pose.yaw_rad);
  for (const Eigen::Vector2d& p : points_m) {
    const double x_m = pose.x_m + c * p.x() - s * p.y();
    const double y_m = pose.y_m + s * p.x() + c * p.y();
    const double fx = std::floor((x_m - grid.x0_m) / res_m);
    const double fy = std::floor((y_m - grid.y0_m) / res_m);
    if (std::abs(fx) > 1e9 || std::abs(fy) > 1e9) continue;  // far outside: scores nothing
    const int cx = static_cast<int>(fx);
    const int cy = static_cast<int>(fy);
    const int dx_lo = std::max(-n, -cx);
    const int dx_hi = std::min(n, grid.width - 1 - cx);
    if (dx_lo > dx_hi) continue;
    for (int dy = std::max(-n, -cy); dy <= std::min(n, grid.height - 1 - cy); ++dy) {
      const std::uint16_t* row = &grid.cells[static_cast<std::size_t>(cy + dy) * grid.width];
      std::uint32_t* acc = &(*accumulator)[static_cast<std::size_t>(dy + n) * side + n];
      for (int dx = dx_lo; dx <= dx_hi; ++dx) acc[dx] += row[cx + dx];
    }
  }
}

}  // namespace

std::uint16_t CorrelativeKernelLevel(double x) { return Levels()(x); }

bool CorrelativeSearchParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(resolution_m > 0.0)) return fail("correlative.resolution_m must be > 0");
  if (!(kernel_sigma_m > 0.0)) return fail("correlative.kernel_sigma_m must be > 0");
  if (!(window_xy_m >= 0.0 && window_xy_m / resolution_m <= 1000.0))
    return fail("correlative.window_xy_m must be in [0, 1000 * resolution_m]");
  if (!(yaw_step_rad > 0.0)) return fail("correlative.yaw_step_rad must be > 0");
  if (!(window_yaw_rad >= 0.0 && window_yaw_rad / yaw_step_rad <= 10000.0))
    return fail("correlative.window_yaw_rad must be in [0, 10000 * yaw_step_rad]");
  if (points_max < 1) return fail("correlative.points_max must be >= 1");
  if (cells_max < 1) return fail("correlative.cells_max must be >= 1");
  return true;
}

CorrelativeSearchResult CorrelativeSearch(const PointCloud2& reference, const PointCloud2& scan,
                                          const Pose2& T_ref_scan_guess,
                                          const CorrelativeSearchParams& params) {
  CorrelativeSearchResult result;
  result.T_ref_scan = T_ref_scan_guess;
  if (reference.empty() || scan.empty()) {
    result.failure = "correlative search: empty reference or scan";
    return result;
  }
  LikelihoodGrid grid;
  if (!MakeGrid(reference, scan, T_ref_scan_guess, params, &grid)) {
    result.failure = "correlative search: the likelihood grid would exceed cells_max";
    return result;
  }
  StampReference(reference, params, &grid);
  const std::vector<Eigen::Vector2d> points_m = Subsample(scan, params.points_max);
  const int n = static_cast<int>(std::floor(params.window_xy_m / params.resolution_m));
  const int n_yaw = static_cast<int>(std::floor(params.window_yaw_rad / params.yaw_step_rad));
  const int side = 2 * n + 1;
  std::vector<std::uint32_t> accumulator(static_cast<std::size_t>(side) * side);
  std::uint32_t best_score = 0;
  std::int64_t best_offset2 = -1;  // squared offset in (cell, cell, yaw step) units
  for (int k = -n_yaw; k <= n_yaw; ++k) {
    Pose2 pose = T_ref_scan_guess;
    pose.yaw_rad = WrapAngle(T_ref_scan_guess.yaw_rad + k * params.yaw_step_rad);
    ScoreYaw(grid, points_m, pose, n, params.resolution_m, &accumulator);
    for (int dy = -n; dy <= n; ++dy) {
      for (int dx = -n; dx <= n; ++dx) {
        const std::uint32_t score = accumulator[static_cast<std::size_t>(dy + n) * side + dx + n];
        const std::int64_t offset2 = std::int64_t{dx} * dx + std::int64_t{dy} * dy + std::int64_t{k} * k;
        if (score > best_score || (score == best_score && best_offset2 >= 0 && offset2 < best_offset2) ||
            best_offset2 < 0) {  // step 3
          best_score = score;
          best_offset2 = offset2;
          result.T_ref_scan = Pose2{pose.x_m + dx * params.resolution_m,
                                    pose.y_m + dy * params.resolution_m, pose.yaw_rad};
        }
      }
    }
  }
  result.score = static_cast<double>(best_score) / (255.0 * static_cast<double>(points_m.size()));
  result.found = best_score > 0;
  if (!result.found) {
    result.T_ref_scan = T_ref_scan_guess;
    result.failure = "correlative search: no scan point lands near the reference";
  }
  return result;
}

}  // namespace adit
