#include "sim/world.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/ray_cast.h"

namespace adit::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool Finite(const Point2& p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m); }

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

std::string At(const Point2& p) { return "(" + Num(p.x_m) + ", " + Num(p.y_m) + ")"; }

Status CheckRegion(const HeightRegion& region, std::size_t i, const std::string& source) {
  const std::string where = source + ": region " + std::to_string(i) +
                            (region.name.empty() ? "" : " '" + region.name + "'");
  const auto& poly = region.polygon;
  if (poly.size() < 3) return Error{where + ": polygon needs >= 3 vertices"};
  for (std::size_t k = 0; k < poly.size(); ++k) {
    if (!Finite(poly[k])) return Error{where + ": vertex " + std::to_string(k) + " is not finite"};
    const Point2& p = poly[k];
    const Point2& q = poly[(k + 1) % poly.size()];
    const Point2& r = poly[(k + 2) % poly.size()];
    const double turn = (q.x_m - p.x_m) * (r.y_m - q.y_m) - (q.y_m - p.y_m) * (r.x_m - q.x_m);
    if (turn < 0.0) return Error{where + ": polygon is not convex counter-clockwise at vertex " + At(q)};
  }
  for (const Plane* plane : {&region.floor, &region.ceiling}) {
    if (!std::isfinite(plane->z0_m) || !std::isfinite(plane->gx) || !std::isfinite(plane->gy)) {
      return Error{where + ": floor or ceiling plane is not finite"};
    }
  }
  for (const Point2& p : poly) {
    if (!(region.ceiling.At(p.x_m, p.y_m) > region.floor.At(p.x_m, p.y_m))) {
      return Error{where + ": ceiling is not above the floor at " + At(p)};
    }
  }
  return std::nullopt;
}

bool ShapeValid(const Shape& shape) {
  if (const Box* b = std::get_if<Box>(&shape)) {
    return b->center_m.allFinite() && (b->half_extent_m.array() > 0).all() && std::isfinite(b->yaw_rad);
  }
  if (const Cylinder* c = std::get_if<Cylinder>(&shape)) {
    return std::isfinite(c->x_m) && std::isfinite(c->y_m) && c->radius_m > 0 && c->z_max_m > c->z_min_m;
  }
  if (const Capsule* c = std::get_if<Capsule>(&shape)) {
    return c->a_m.allFinite() && c->b_m.allFinite() && c->radius_m > 0;
  }
  const Ellipsoid& e = std::get<Ellipsoid>(shape);
  return e.center_m.allFinite() && (e.semi_axis_m.array() > 0).all() && std::isfinite(e.yaw_rad);
}

// Segment-vs-cell overlap: bounding boxes overlap (by construction of the caller's loop)
// and the cell is not wholly on one side of the segment's line (separating axis).
bool SegmentTouchesCell(const WallSegment& s, double cx, double cy, double half, double pad) {
  const double nx = -(s.b.y_m - s.a.y_m);
  const double ny = s.b.x_m - s.a.x_m;
  const double dist = nx * (cx - s.a.x_m) + ny * (cy - s.a.y_m);
  const double reach = (half + pad) * (std::abs(nx) + std::abs(ny));
  return std::abs(dist) <= reach;
}

// Cells covered by segment s, inclusive index ranges.
void CellRange(const SegmentGrid& g, const WallSegment& s, double pad, int* x0, int* x1, int* y0, int* y1) {
  auto cell = [&](double v, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) * g.inv_cell)), 0, n - 1);
  };
  *x0 = cell(std::min(s.a.x_m, s.b.x_m) - pad, g.x0_m, g.nx);
  *x1 = cell(std::max(s.a.x_m, s.b.x_m) + pad, g.x0_m, g.nx);
  *y0 = cell(std::min(s.a.y_m, s.b.y_m) - pad, g.y0_m, g.ny);
  *y1 = cell(std::max(s.a.y_m, s.b.y_m) + pad, g.y0_m, g.ny);
}

template <class Fn>
void ForEachCell(const SegmentGrid& g, const WallSegment& s, Fn&& fn) {
  const double pad = 1e-9 * g.cell_m;
  int x0, x1, y0, y1;
  CellRange(g, s, pad, &x0, &x1, &y0, &y1);
  const double half = 0.5 * g.cell_m;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const double cx = g.x0_m + (ix + 0.5) * g.cell_m;
      const double cy = g.y0_m + (iy + 0.5) * g.cell_m;
      if (SegmentTouchesCell(s, cx, cy, half, pad)) fn(iy * g.nx + ix);
    }
  }
}

Outcome<SegmentGrid> BuildGrid(const std::vector<WallSegment>& walls, const WorldParams& params,
                               const std::string& source) {
  double x_min = std::numeric_limits<double>::infinity(), y_min = x_min;
  double x_max = -x_min, y_max = -x_min;
  for (const WallSegment& s : walls) {
    x_min = std::min({x_min, s.a.x_m, s.b.x_m});
    x_max = std::max({x_max, s.a.x_m, s.b.x_m});
    y_min = std::min({y_min, s.a.y_m, s.b.y_m});
    y_max = std::max({y_max, s.a.y_m, s.b.y_m});
  }
  SegmentGrid g;
  g.cell_m = params.grid_cell_m;
  g.inv_cell = 1.0 / g.cell_m;
  g.x0_m = x_min - g.cell_m;
  g.y0_m = y_min - g.cell_m;
  const double nx = std::ceil((x_max - g.x0_m) * g.inv_cell) + 1.0;
  const double ny = std::ceil((y_max - g.y0_m) * g.inv_cell) + 1.0;
  if (nx * ny > 64.0e6) {
    return Error{source + ": world spans " + Num(x_max - x_min) + " x " + Num(y_max - y_min) +
                 " m; the ray grid would exceed 64 million cells of " + Num(g.cell_m) + " m"};
  }
  g.nx = static_cast<int>(nx);
  g.ny = static_cast<int>(ny);
  const std::size_t cells = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  std::vector<std::uint32_t> counts(cells + 1, 0);
  for (const WallSegment& s : walls) ForEachCell(g, s, [&](int c) { counts[c + 1] += s.two_sided ? 2 : 1; });
  for (std::size_t c = 0; c < cells; ++c) counts[c + 1] += counts[c];
  g.cell_segments.resize(counts[cells]);
  std::vector<std::uint32_t> fill(counts.begin(), counts.end() - 1);
  for (std::uint32_t i = 0; i < walls.size(); ++i) {
    const WallSegment& s = walls[i];
    const PackedSegment packed{s.a.x_m, s.a.y_m, s.b.x_m - s.a.x_m, s.b.y_m - s.a.y_m, i};
    const PackedSegment reversed{s.b.x_m, s.b.y_m, s.a.x_m - s.b.x_m, s.a.y_m - s.b.y_m, i};
    ForEachCell(g, s, [&](int c) {
      g.cell_segments[fill[c]++] = packed;
      if (s.two_sided) g.cell_segments[fill[c]++] = reversed;
    });
  }
  g.cell_begin = std::move(counts);
  return g;
}

double DistanceToSegment(const Point2& p, const WallSegment& s) {
  const double ex = s.b.x_m - s.a.x_m, ey = s.b.y_m - s.a.y_m;
  const double len_sq = ex * ex + ey * ey;
  double u = len_sq > 0 ? ((p.x_m - s.a.x_m) * ex + (p.y_m - s.a.y_m) * ey) / len_sq : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return std::hypot(p.x_m - (s.a.x_m + u * ex), p.y_m - (s.a.y_m + u * ey));
}

// Closedness, part 1: every wall end lies on another wall (a joint or a T), so the walls
// have no free ends through which the free space could leak. Uses the grid to find
// neighbours.
Status CheckJoined(const World& world, const WorldParams& params) {
  const auto& walls = world.walls();
  const SegmentGrid& g = world.grid();
  for (std::uint32_t i = 0; i < walls.size(); ++i) {
    for (const Point2& end : {walls[i].a, walls[i].b}) {
      const int ix = std::clamp(static_cast<int>(std::floor((end.x_m - g.x0_m) * g.inv_cell)), 0, g.nx - 1);
      const int iy = std::clamp(static_cast<int>(std::floor((end.y_m - g.y0_m) * g.inv_cell)), 0, g.ny - 1);
      const int c = iy * g.nx + ix;
      bool joined = false;
      for (std::uint32_t k = g.cell_begin[c]; k < g.cell_begin[c + 1] && !joined; ++k) {
        const std::uint32_t j = g.cell_segments[k].index;
        joined = j != i && DistanceToSegment(end, walls[j]) <= params.join_tolerance_m;
      }
      if (!joined) {
        return Error{world.source() + ": world is not closed: wall " + std::to_string(i) + " from " +
                     At(walls[i].a) + " to " + At(walls[i].b) + " has a free end at " + At(end)};
      }
    }
  }
  return std::nullopt;
}

// Closedness, part 2: a fan of rays from the start all hit a wall (the start is inside).
Status CheckStartEnclosed(const World& world, const WorldParams& params) {
  const Pose2& s = world.start();
  for (std::int64_t k = 0; k < params.closure_rays; ++k) {
    const double a = 2.0 * kPi * (static_cast<double>(k) + 0.5) / static_cast<double>(params.closure_rays);
    const RayHit2 hit = CastRay2(world, Point2{s.x_m, s.y_m}, std::cos(a), std::sin(a), params.closure_range_m);
    if (!hit.hit) {
      return Error{world.source() + ": world is not closed: a ray from the start " + At({s.x_m, s.y_m}) +
                   " at bearing " + Num(a) + " rad escapes without hitting a wall"};
    }
  }
  return std::nullopt;
}

// The margin for a box around coordinates of magnitude up to `scale_m`: kCullMargin_m plus
// a relative part, so a world far from its origin keeps the same safety.
double CullMargin(double scale_m) { return kCullMargin_m + 1e-9 * scale_m; }

RegionCull MakeRegionCull(const HeightRegion& r) {
  RegionCull c;
  c.x_lo_m = c.x_hi_m = r.polygon[0].x_m;
  c.y_lo_m = c.y_hi_m = r.polygon[0].y_m;
  for (const Point2& p : r.polygon) {
    c.x_lo_m = std::min(c.x_lo_m, p.x_m);
    c.x_hi_m = std::max(c.x_hi_m, p.x_m);
    c.y_lo_m = std::min(c.y_lo_m, p.y_m);
    c.y_hi_m = std::max(c.y_hi_m, p.y_m);
  }
  const double m = CullMargin(std::max({std::abs(c.x_lo_m), std::abs(c.x_hi_m), std::abs(c.y_lo_m), std::abs(c.y_hi_m)}));
  c.x_lo_m -= m, c.y_lo_m -= m, c.x_hi_m += m, c.y_hi_m += m;
  c.floor_normal = PlaneNormalUp(r.floor);
  c.ceiling_normal = -PlaneNormalUp(r.ceiling);
  return c;
}

CullBox3 GrownShapeBounds(const Shape& shape) {
  CullBox3 b = ShapeBounds(shape);
  const double m = CullMargin(std::max(b.lo_m.cwiseAbs().maxCoeff(), b.hi_m.cwiseAbs().maxCoeff()));
  b.lo_m.array() -= m;
  b.hi_m.array() += m;
  return b;
}

// Half extents along the world axes of a yawed box or ellipsoid with local half extents h.
Eigen::Vector3d YawedHalfExtent(double yaw_rad, const Eigen::Vector3d& h) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return R.cwiseAbs() * h;
}

}  // namespace

Eigen::Vector3d WallNormal(const WallSegment& s) {
  Eigen::Vector3d n(-(s.b.y_m - s.a.y_m), s.b.x_m - s.a.x_m, 0.0);
  n.normalize();
  return n;
}

Eigen::Vector3d PlaneNormalUp(const Plane& plane) { return Eigen::Vector3d(-plane.gx, -plane.gy, 1.0).normalized(); }

CullBox3 ShapeBounds(const Shape& shape) {
  CullBox3 b;
  if (const Box* x = std::get_if<Box>(&shape)) {
    const Eigen::Vector3d e = YawedHalfExtent(x->yaw_rad, x->half_extent_m);
    b.lo_m = x->center_m - e;
    b.hi_m = x->center_m + e;
  } else if (const Cylinder* c = std::get_if<Cylinder>(&shape)) {
    b.lo_m = Eigen::Vector3d(c->x_m - c->radius_m, c->y_m - c->radius_m, c->z_min_m);
    b.hi_m = Eigen::Vector3d(c->x_m + c->radius_m, c->y_m + c->radius_m, c->z_max_m);
  } else if (const Capsule* c = std::get_if<Capsule>(&shape)) {
    b.lo_m = c->a_m.cwiseMin(c->b_m).array() - c->radius_m;
    b.hi_m = c->a_m.cwiseMax(c->b_m).array() + c->radius_m;
  } else {
    const Ellipsoid& e = std::get<Ellipsoid>(shape);
    const Eigen::Vector3d h = YawedHalfExtent(e.yaw_rad, e.semi_axis_m);
    b.lo_m = e.center_m - h;
    b.hi_m = e.center_m + h;
  }
  return b;
}

const char* MaterialName(Material material) {
  switch (material) {
    case Material::kRock: return "rock";
    case Material::kStopping: return "stopping";
    case Material::kNoReturn: return "no_return";
    case Material::kSpecular: return "specular";
    case Material::kSteel: return "steel";
    case Material::kRubble: return "rubble";
  }
  return "unknown";
}

bool WorldParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(grid_cell_m >= 0.05 && grid_cell_m <= 100)) return fail("world.grid_cell_m must be in [0.05, 100]");
  if (!(join_tolerance_m > 0 && join_tolerance_m <= 0.01)) return fail("world.join_tolerance_m must be in (0, 0.01]");
  if (!(closure_rays >= 8 && closure_rays <= 1000000)) return fail("world.closure_rays must be in [8, 1e6]");
  if (!(closure_range_m > 0)) return fail("world.closure_range_m must be > 0");
  return true;
}

bool PointInConvex(const std::vector<Point2>& polygon, double x_m, double y_m) {
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Point2& p = polygon[k];
    const Point2& q = polygon[(k + 1) % n];
    if ((q.x_m - p.x_m) * (y_m - p.y_m) - (q.y_m - p.y_m) * (x_m - p.x_m) < 0.0) return false;
  }
  return true;
}

Outcome<World> World::Build(WorldGeometry geometry, const WorldParams& params) {
  std::string why;
  if (!params.IsValid(&why)) return Error{geometry.source + ": " + why};
  const std::string& src = geometry.source;
  if (geometry.walls.empty()) return Error{src + ": world has no walls, so it is not closed"};
  for (std::size_t i = 0; i < geometry.walls.size(); ++i) {
    const WallSegment& s = geometry.walls[i];
    if (!Finite(s.a) || !Finite(s.b)) return Error{src + ": wall " + std::to_string(i) + " is not finite"};
    if (s.a.x_m == s.b.x_m && s.a.y_m == s.b.y_m) {
      return Error{src + ": wall " + std::to_string(i) + " has zero length at " + At(s.a)};
    }
  }
  for (std::size_t i = 0; i < geometry.regions.size(); ++i) {
    if (Status st = CheckRegion(geometry.regions[i], i, src)) return *st;
  }
  for (std::size_t i = 0; i < geometry.obstacles.size(); ++i) {
    if (!ShapeValid(geometry.obstacles[i].shape)) {
      return Error{src + ": obstacle " + std::to_string(i) + " '" + geometry.obstacles[i].name +
                   "' has a non-finite or non-positive size"};
    }
  }
  Outcome<SegmentGrid> grid = BuildGrid(geometry.walls, params, src);
  if (!grid.ok()) return grid.error();
  World world;
  world.geometry_ = std::move(geometry);
  world.grid_ = std::move(grid).value();
  for (const HeightRegion& r : world.geometry_.regions) world.region_culls_.push_back(MakeRegionCull(r));
  for (const Obstacle& o : world.geometry_.obstacles) world.obstacle_boxes_.push_back(GrownShapeBounds(o.shape));
  for (const WallSegment& s : world.geometry_.walls) world.wall_normals_.push_back(WallNormal(s));
  if (Status st = CheckJoined(world, params)) return *st;
  if (Status st = CheckStartEnclosed(world, params)) return *st;
  return world;
}

bool World::FloorAt(double x_m, double y_m, double* floor_z_m, Material* material) const {
  bool found = false;
  for (const HeightRegion& r : geometry_.regions) {
    if (!PointInConvex(r.polygon, x_m, y_m)) continue;
    const double z = r.floor.At(x_m, y_m);
    if (!found || z > *floor_z_m) {
      *floor_z_m = z;
      if (material != nullptr) *material = r.floor_material;
    }
    found = true;
  }
  return found;
}

bool World::CeilingAt(double x_m, double y_m, double* ceiling_z_m) const {
  bool found = false;
  for (const HeightRegion& r : geometry_.regions) {
    if (!PointInConvex(r.polygon, x_m, y_m)) continue;
    const double z = r.ceiling.At(x_m, y_m);
    if (!found || z < *ceiling_z_m) *ceiling_z_m = z;
    found = true;
  }
  return found;
}

}  // namespace adit::sim
