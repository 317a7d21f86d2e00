#include "slam/correlative_search.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

namespace adit {
namespace {

// Coarsest pyramid level: blocks of 64 x 64 offsets (6.4 m at 0.1 m); wider windows start
// from several blocks.
constexpr int kBranchAndBoundDepthMax = 6;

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

// Branch and bound (header, "With branch_and_bound"). Level h of the pyramid holds, at cell
// (x, y), the largest grid cell of the block [x, x + 2^h) x [y, y + 2^h); cells outside the
// grid count 0, as in ScoreYaw. Every level shares one layout, padded by 2^top - 1 cells
// below the grid so that blocks starting left of or below it are stored too. Grid values
// are 0..255, so a byte per cell.
struct Pyramid {
  int pad = 0;     // 2^top - 1: cell (x, y) is stored at (x + pad, y + pad)
  int width = 0;   // grid.width + pad
  int height = 0;  // grid.height + pad
  std::vector<std::vector<std::uint8_t>> levels;

  std::uint8_t At(int h, int x, int y) const {
    const int ix = x + pad;
    const int iy = y + pad;
    if (ix < 0 || iy < 0 || ix >= width || iy >= height) return 0;
    return levels[static_cast<std::size_t>(h)][static_cast<std::size_t>(iy) * width + ix];
  }
};

Pyramid MakePyramid(const LikelihoodGrid& grid, int top) {
  Pyramid pyramid;
  pyramid.pad = (1 << top) - 1;
  pyramid.width = grid.width + pyramid.pad;
  pyramid.height = grid.height + pyramid.pad;
  const int w = pyramid.width;
  const int hgt = pyramid.height;
  const std::size_t cells = static_cast<std::size_t>(w) * hgt;
  pyramid.levels.resize(static_cast<std::size_t>(top) + 1);
  std::vector<std::uint8_t>& base = pyramid.levels[0];
  base.assign(cells, 0);
  for (int y = 0; y < grid.height; ++y) {
    const std::uint16_t* in = &grid.cells[static_cast<std::size_t>(y) * grid.width];
    std::uint8_t* out = &base[static_cast<std::size_t>(y + pyramid.pad) * w + pyramid.pad];
    for (int x = 0; x < grid.width; ++x) out[x] = static_cast<std::uint8_t>(in[x]);
  }
  std::vector<std::uint8_t> rows(cells);
  for (int h = 1; h <= top; ++h) {
    const int half = 1 << (h - 1);
    const std::vector<std::uint8_t>& below = pyramid.levels[static_cast<std::size_t>(h) - 1];
    // Level h at x = max(below at x, below at x + half), in x and then in y; beyond the
    // stored cells the grid is 0, so the far edge keeps the value below.
    for (int y = 0; y < hgt; ++y) {
      const std::uint8_t* in = &below[static_cast<std::size_t>(y) * w];
      std::uint8_t* out = &rows[static_cast<std::size_t>(y) * w];
      for (int x = 0; x + half < w; ++x) out[x] = std::max(in[x], in[x + half]);
      for (int x = std::max(0, w - half); x < w; ++x) out[x] = in[x];
    }
    std::vector<std::uint8_t>& level = pyramid.levels[static_cast<std::size_t>(h)];
    level.resize(cells);
    for (int y = 0; y < hgt; ++y) {
      const std::uint8_t* in = &rows[static_cast<std::size_t>(y) * w];
      std::uint8_t* out = &level[static_cast<std::size_t>(y) * w];
      if (y + half < hgt) {
        const std::uint8_t* up = &rows[static_cast<std::size_t>(y + half) * w];
        for (int x = 0; x < w; ++x) out[x] = std::max(in[x], up[x]);
      } else {
        std::copy(in, in + w, out);
      }
    }
  }
  return pyramid;
}

struct Node {
  int k = 0;       // yaw step
  int dx0 = 0;     // the block's first offset, in cells
  int dy0 = 0;
  int h = 0;       // the block is 2^h x 2^h offsets (clipped to the window)
  std::uint32_t bound = 0;
};

class BranchAndBound {
 public:
  BranchAndBound(const Pyramid& pyramid, int n, int n_yaw,
                 const std::vector<std::vector<std::pair<int, int>>>& cells_per_yaw)
      : pyramid_(pyramid), n_(n), n_yaw_(n_yaw), cells_per_yaw_(cells_per_yaw) {}

  void Run(int top) {
    std::vector<Node> nodes;
    const int size = 1 << top;
    for (int k = -n_yaw_; k <= n_yaw_; ++k) {
      for (int dy0 = -n_; dy0 <= n_; dy0 += size) {
        for (int dx0 = -n_; dx0 <= n_; dx0 += size) nodes.push_back(Bounded(Node{k, dx0, dy0, top, 0}));
      }
    }
    SortByBound(&nodes);
    for (const Node& node : nodes) Visit(node);
  }

  bool has_best = false;
  std::uint32_t best_score = 0;
  std::int64_t best_offset2 = 0;
  int best_k = 0, best_dx = 0, best_dy = 0;
  std::int64_t offsets_scored = 0;

 private:
  Node Bounded(Node node) {
    std::uint32_t sum = 0;
    for (const auto& [cx, cy] : cells_per_yaw_[node.k + n_yaw_]) sum += pyramid_.At(node.h, cx + node.dx0, cy + node.dy0);
    node.bound = sum;
    ++offsets_scored;
    return node;
  }

  // Highest bound first (then a fixed order): only the speed depends on the order.
  static bool HigherBound(const Node& a, const Node& b) {
    if (a.bound != b.bound) return a.bound > b.bound;
    return std::tie(a.k, a.dy0, a.dx0) < std::tie(b.k, b.dy0, b.dx0);
  }
  static void SortByBound(std::vector<Node>* nodes) { std::sort(nodes->begin(), nodes->end(), HigherBound); }

  static std::int64_t MinSquare(int lo, int hi) {
    if (lo <= 0 && hi >= 0) return 0;
    const std::int64_t a = std::min(std::abs(lo), std::abs(hi));
    return a * a;
  }

  // Could a leaf of this block win (step 3's order) against the best so far?
  bool MayWin(const Node& node) const {
    if (!has_best || node.bound > best_score) return true;
    if (node.bound < best_score) return false;
    const int size = 1 << node.h;
    const std::int64_t offset2_min = MinSquare(node.dx0, std::min(n_, node.dx0 + size - 1)) +
                                     MinSquare(node.dy0, std::min(n_, node.dy0 + size - 1)) +
                                     std::int64_t{node.k} * node.k;
    return offset2_min <= best_offset2;
  }

  void Visit(const Node& node) {
    if (!MayWin(node)) return;
    if (node.h == 0) {
      const std::int64_t offset2 = std::int64_t{node.dx0} * node.dx0 + std::int64_t{node.dy0} * node.dy0 +
                                   std::int64_t{node.k} * node.k;
      const bool better = !has_best || node.bound > best_score ||
                          (node.bound == best_score &&
                           (offset2 < best_offset2 ||
                            (offset2 == best_offset2 &&
                             std::tie(node.k, node.dy0, node.dx0) < std::tie(best_k, best_dy, best_dx))));
      if (better) {
        has_best = true;
        best_score = node.bound;
        best_offset2 = offset2;
        best_k = node.k;
        best_dx = node.dx0;
        best_dy = node.dy0;
      }
      return;
    }
    const int half = 1 << (node.h - 1);
    std::array<Node, 4> children;
    int count = 0;
    for (int cy = 0; cy < 2; ++cy) {
      const int dy0 = node.dy0 + cy * half;
      if (dy0 > n_) continue;
      for (int cx = 0; cx < 2; ++cx) {
        const int dx0 = node.dx0 + cx * half;
        if (dx0 > n_) continue;
        children[count++] = Bounded(Node{node.k, dx0, dy0, node.h - 1, 0});
      }
    }
    for (int i = 1; i < count; ++i) {  // insertion sort of at most 4
      for (int j = i; j > 0 && HigherBound(children[j], children[j - 1]); --j) std::swap(children[j], children[j - 1]);
    }
    for (int i = 0; i < count; ++i) Visit(children[i]);
  }

  const Pyramid& pyramid_;
  const int n_;
  const int n_yaw_;
  const std::vector<std::vector<std::pair<int, int>>>& cells_per_yaw_;
};

// The scan's cells at each yaw of the window (the same arithmetic as ScoreYaw; points far
// outside the grid score nothing and are left out).
std::vector<std::vector<std::pair<int, int>>> CellsPerYaw(const LikelihoodGrid& grid,
                                                          const std::vector<Eigen::Vector2d>& points_m,
                                                          const Pose2& guess, int n_yaw,
                                                          const CorrelativeSearchParams& params) {
  std::vector<std::vector<std::pair<int, int>>> cells(static_cast<std::size_t>(2 * n_yaw + 1));
  const double res_m = params.resolution_m;
  for (int k = -n_yaw; k <= n_yaw; ++k) {
    Pose2 pose = guess;
    pose.yaw_rad = WrapAngle(guess.yaw_rad + k * params.yaw_step_rad);
    const double c = std::cos(pose.yaw_rad);
    const double s = std::sin(pose.yaw_rad);
    std::vector<std::pair<int, int>>& out = cells[static_cast<std::size_t>(k + n_yaw)];
    out.reserve(points_m.size());
    for (const Eigen::Vector2d& p : points_m) {
      const double x_m = pose.x_m + c * p.x() - s * p.y();
      const double y_m = pose.y_m + s * p.x() + c * p.y();
      const double fx = std::floor((x_m - grid.x0_m) / res_m);
      const double fy = std::floor((y_m - grid.y0_m) / res_m);
      if (std::abs(fx) > 1e9 || std::abs(fy) > 1e9) continue;
      out.emplace_back(static_cast<int>(fx), static_cast<int>(fy));
    }
  }
  return cells;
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
  if (params.branch_and_bound) {
    const std::vector<std::vector<std::pair<int, int>>> cells = CellsPerYaw(grid, points_m, T_ref_scan_guess, n_yaw, params);
    int top = 0;
    while ((1 << top) < 2 * n + 1 && top < kBranchAndBoundDepthMax) ++top;
    const Pyramid pyramid = MakePyramid(grid, top);
    BranchAndBound search(pyramid, n, n_yaw, cells);
    search.Run(top);
    result.offsets_scored = search.offsets_scored;
    result.score = static_cast<double>(search.best_score) / (255.0 * static_cast<double>(points_m.size()));
    result.found = search.best_score > 0;
    if (result.found) {
      const double yaw_rad = WrapAngle(T_ref_scan_guess.yaw_rad + search.best_k * params.yaw_step_rad);
      result.T_ref_scan = Pose2{T_ref_scan_guess.x_m + search.best_dx * params.resolution_m,
                                T_ref_scan_guess.y_m + search.best_dy * params.resolution_m, yaw_rad};
    } else {
      result.failure = "correlative search: no scan point lands near the reference";
    }
    return result;
  }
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
  result.offsets_scored = static_cast<std::int64_t>(side) * side * (2 * n_yaw + 1);
  result.score = static_cast<double>(best_score) / (255.0 * static_cast<double>(points_m.size()));
  result.found = best_score > 0;
  if (!result.found) {
    result.T_ref_scan = T_ref_scan_guess;
    result.failure = "correlative search: no scan point lands near the reference";
  }
  return result;
}

}  // namespace adit
