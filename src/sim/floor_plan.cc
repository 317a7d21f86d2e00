#include "sim/floor_plan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace adit::sim {
namespace {

using Corner = std::pair<int, int>;  // (i, j): x = i pixels, y = j pixels from the bottom

struct Raster {
  int w = 0, h = 0;
  std::vector<std::uint8_t> free;  // by (col, row-from-bottom)
  bool Free(int c, int r) const { return c >= 0 && r >= 0 && c < w && r < h && free[r * w + c] != 0; }
};

// Step 1.
Outcome<Raster> CheckPixels(const Image& grey, const std::string& source) {
  Raster raster;
  raster.w = grey.width;
  raster.h = grey.height;
  raster.free.assign(static_cast<std::size_t>(grey.width) * grey.height, 0);
  for (int row = 0; row < grey.height; ++row) {
    for (int col = 0; col < grey.width; ++col) {
      const int v = grey.At(col, row);
      auto where = [&] { return source + ": pixel (" + std::to_string(col) + ", " + std::to_string(row) + "): "; };
      if (v != 0 && v != 255) {
        return Error{where() + "value " + std::to_string(v) + " is neither 0 (rock) nor 255 (free)"};
      }
      if (v == 0) continue;
      if (col == 0 || row == 0 || col + 1 == grey.width || row + 1 == grey.height) {
        return Error{where() + "free pixel on the image border: the world is not closed"};
      }
      raster.free[static_cast<std::size_t>(grey.height - 1 - row) * grey.width + col] = 1;
    }
  }
  return raster;
}

// Step 2: directed boundary edges with free space on the left, linked into loops. A corner
// has at most two outgoing edges (a saddle); there the walk turns left, which keeps two
// diagonal free pixels apart, and the corner is marked to be kept by step 3.
struct Loop {
  std::vector<Corner> corners;  // closed: last joins first
  std::vector<bool> fixed;
};

std::vector<Loop> TraceLoops(const Raster& r) {
  const int cw = r.w + 1;
  auto id = [cw](int i, int j) { return static_cast<std::size_t>(j) * cw + i; };
  // out[v]: directions (0 E, 1 N, 2 W, 3 S) of the edges leaving corner v; -1 unused.
  std::vector<std::array<std::int8_t, 2>> out(static_cast<std::size_t>(cw) * (r.h + 1), {-1, -1});
  std::vector<std::uint8_t> saddle(out.size(), 0);
  auto add = [&](int i, int j, int dir) {
    auto& o = out[id(i, j)];
    o[o[0] < 0 ? 0 : 1] = static_cast<std::int8_t>(dir);
    if (o[1] >= 0) saddle[id(i, j)] = 1;
  };
  for (int row = 0; row < r.h; ++row) {
    for (int col = 0; col < r.w; ++col) {
      if (!r.Free(col, row)) continue;
      if (!r.Free(col, row - 1)) add(col, row, 0);
      if (!r.Free(col + 1, row)) add(col + 1, row, 1);
      if (!r.Free(col, row + 1)) add(col + 1, row + 1, 2);
      if (!r.Free(col - 1, row)) add(col, row + 1, 3);
    }
  }
  const int di[4] = {1, 0, -1, 0}, dj[4] = {0, 1, 0, -1};
  std::vector<Loop> loops;
  for (int j = 0; j <= r.h; ++j) {
    for (int i = 0; i <= r.w; ++i) {
      while (out[id(i, j)][0] >= 0) {
        Loop loop;
        int ci = i, cj = j, dir = -1;
        // Every corner has as many edges in as out, so the walk can only stop at its start.
        for (auto* o = &out[id(ci, cj)]; (*o)[0] >= 0; o = &out[id(ci, cj)]) {
          const int k = ((*o)[1] >= 0 && dir >= 0 && (*o)[1] == (dir + 1) % 4) ? 1 : 0;
          const int next = (*o)[k];
          if (k == 0) (*o)[0] = (*o)[1];
          (*o)[1] = -1;
          if (next != dir) {  // only corners where the boundary turns
            loop.corners.push_back({ci, cj});
            loop.fixed.push_back(saddle[id(ci, cj)] != 0);
          }
          dir = next;
          ci += di[dir];
          cj += dj[dir];
        }
        loops.push_back(std::move(loop));
      }
    }
  }
  return loops;
}

double DistanceToLine(const Corner& p, const Corner& a, const Corner& b) {
  const double ex = b.first - a.first, ey = b.second - a.second;
  const double px = p.first - a.first, py = p.second - a.second;
  const double len = std::hypot(ex, ey);
  if (len == 0.0) return std::hypot(px, py);
  return std::abs(ex * py - ey * px) / len;
}

// Step 3: Douglas-Peucker on corners[first..last] (indices modulo n); marks kept corners.
void Simplify(const std::vector<Corner>& c, std::size_t first, std::size_t last, double tol,
              std::vector<bool>* keep) {
  const std::size_t n = c.size();
  std::vector<std::pair<std::size_t, std::size_t>> stack{{first, last}};  // bounded by n
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    double worst = -1.0;
    std::size_t worst_k = a;
    for (std::size_t k = a + 1; k < b; ++k) {
      const double d = DistanceToLine(c[k % n], c[a % n], c[b % n]);
      if (d > worst) {
        worst = d;
        worst_k = k;
      }
    }
    if (worst > tol) {
      (*keep)[worst_k % n] = true;
      stack.push_back({a, worst_k});
      stack.push_back({worst_k, b});
    }
  }
}

std::vector<Corner> SimplifyLoop(const Loop& loop, double tol) {
  const std::size_t n = loop.corners.size();
  std::vector<bool> keep = loop.fixed;
  std::vector<std::size_t> anchors;
  for (std::size_t k = 0; k < n; ++k) if (keep[k]) anchors.push_back(k);
  if (anchors.empty()) {
    // No saddle: anchor at corner 0 and the corner farthest from it.
    std::size_t far = 0;
    double far_d = -1.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double d = std::hypot(loop.corners[k].first - loop.corners[0].first,
                                  loop.corners[k].second - loop.corners[0].second);
      if (d > far_d) { far_d = d; far = k; }
    }
    anchors = {0, far};
  }
  for (std::size_t a : anchors) keep[a] = true;
  for (std::size_t k = 0; k < anchors.size(); ++k) {
    const std::size_t a = anchors[k];
    const std::size_t b = k + 1 < anchors.size() ? anchors[k + 1] : anchors[0] + n;
    Simplify(loop.corners, a, b, tol, &keep);
  }
  std::vector<Corner> kept;
  for (std::size_t k = 0; k < n; ++k) if (keep[k]) kept.push_back(loop.corners[k]);
  return kept;
}

}  // namespace

bool FloorPlanParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(resolution_m_per_px > 0.001 && resolution_m_per_px <= 10)) return fail("floor_plan.resolution_m_per_px must be in (0.001, 10]");
  if (!std::isfinite(origin_x_m) || !std::isfinite(origin_y_m) || !std::isfinite(floor_z_m)) return fail("floor_plan.origin_x_m, origin_y_m and floor_z_m must be finite");
  if (!(ceiling_height_m > 0 && ceiling_height_m <= 100)) return fail("floor_plan.ceiling_height_m must be in (0, 100]");
  if (!(simplify_px >= 0 && simplify_px <= 1.0)) return fail("floor_plan.simplify_px must be in [0, 1]");
  if (!std::isfinite(start_x_m) || !std::isfinite(start_y_m) || !std::isfinite(start_yaw_rad)) return fail("floor_plan.start_* must be finite");
  return true;
}

Point2 PixelCenter(const FloorPlanParams& p, int image_height, int col, int row) {
  return Point2{p.origin_x_m + (col + 0.5) * p.resolution_m_per_px,
                p.origin_y_m + (image_height - row - 0.5) * p.resolution_m_per_px};
}

Outcome<WorldGeometry> FloorPlanGeometry(const Image& grey, const FloorPlanParams& params,
                                         const std::string& source) {
  std::string why;
  if (!params.IsValid(&why)) return Error{source + ": " + why};
  if (grey.channels != 1 || grey.width < 3 || grey.height < 3) return Error{source + ": floor plan must be a grey image of at least 3 x 3 pixels"};
  Outcome<Raster> raster = CheckPixels(grey, source);
  if (!raster.ok()) return raster.error();
  const Raster& r = raster.value();
  const double res = params.resolution_m_per_px;
  const int start_col = static_cast<int>(std::floor((params.start_x_m - params.origin_x_m) / res));
  const int start_row_up = static_cast<int>(std::floor((params.start_y_m - params.origin_y_m) / res));
  if (!r.Free(start_col, start_row_up)) {
    return Error{source + ": pixel (" + std::to_string(start_col) + ", " + std::to_string(r.h - 1 - start_row_up) +
                 "): the start (" + std::to_string(params.start_x_m) + ", " + std::to_string(params.start_y_m) +
                 ") m is not on a free pixel"};
  }
  WorldGeometry g;
  g.source = source;
  g.start = Pose2{params.start_x_m, params.start_y_m, params.start_yaw_rad};
  auto to_world = [&](const Corner& c) {
    return Point2{params.origin_x_m + c.first * res, params.origin_y_m + c.second * res};
  };
  for (const Loop& loop : TraceLoops(r)) {
    const std::vector<Corner> kept = params.simplify_px > 0 ? SimplifyLoop(loop, params.simplify_px) : loop.corners;
    for (std::size_t k = 0; k < kept.size(); ++k) {
      g.walls.push_back(WallSegment{to_world(kept[k]), to_world(kept[(k + 1) % kept.size()]), Material::kRock, false});
    }
  }
  const double x1 = params.origin_x_m + r.w * res, y1 = params.origin_y_m + r.h * res;
  HeightRegion all;
  all.polygon = {{params.origin_x_m, params.origin_y_m}, {x1, params.origin_y_m}, {x1, y1}, {params.origin_x_m, y1}};
  all.floor = Plane{params.floor_z_m, 0, 0};
  all.ceiling = Plane{params.floor_z_m + params.ceiling_height_m, 0, 0};
  all.name = "floor plan";
  g.regions.push_back(all);
  return g;
}

Outcome<World> LoadFloorPlan(const std::string& path, const FloorPlanParams& params,
                             const WorldParams& world_params) {
  Outcome<Image> image = ReadPng(path, 1);
  if (!image.ok()) return image.error();
  Outcome<WorldGeometry> geometry = FloorPlanGeometry(image.value(), params, path);
  if (!geometry.ok()) return geometry.error();
  return World::Build(std::move(geometry).value(), world_params);
}

}  // namespace adit::sim
