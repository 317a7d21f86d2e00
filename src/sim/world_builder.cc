#include "sim/world_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adit::sim {
namespace {

double Cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

double SignedArea(const std::vector<Point2>& poly) {
  double area = 0.0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Point2& p = poly[k];
    const Point2& q = poly[(k + 1) % poly.size()];
    area += Cross(p.x_m, p.y_m, q.x_m, q.y_m);
  }
  return 0.5 * area;
}

// The closed parameter interval [u0, u1] of segment p + u (q - p), u in [0, 1], inside a
// convex CCW polygon; false if the segment misses it or only runs along its boundary.
bool SegmentInsideInterval(const Point2& p, const Point2& q, const std::vector<Point2>& poly, double* u0,
                           double* u1) {
  constexpr double kOnEdge = 1e-9;  // an edge lying on the polygon's boundary is not inside
  double lo = 0.0, hi = 1.0;
  const double dx = q.x_m - p.x_m, dy = q.y_m - p.y_m;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Point2& a = poly[k];
    const Point2& b = poly[(k + 1) % poly.size()];
    const double ex = b.x_m - a.x_m, ey = b.y_m - a.y_m;
    const double scale = std::hypot(ex, ey);
    const double f0 = Cross(ex, ey, p.x_m - a.x_m, p.y_m - a.y_m) / scale;
    const double df = Cross(ex, ey, dx, dy) / scale;
    if (std::abs(df) * 1.0 <= 1e-12) {
      if (f0 <= kOnEdge) return false;
      continue;
    }
    const double u = -f0 / df;
    if (df > 0) lo = std::max(lo, u);
    else hi = std::min(hi, u);
    if (lo >= hi) return false;
  }
  *u0 = lo;
  *u1 = hi;
  return hi - lo > 1e-12;
}

Plane SlopedPlane(const Point2& a, const Point2& b, double za, double zb) {
  const double len = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
  const double ux = (b.x_m - a.x_m) / len, uy = (b.y_m - a.y_m) / len;
  const double slope = (zb - za) / len;
  return Plane{za - slope * (a.x_m * ux + a.y_m * uy), slope * ux, slope * uy};
}

// Nearest wall hit from p along (dx, dy) by brute force (Finish runs before any grid).
bool NearestWall(const std::vector<WallSegment>& walls, const Point2& p, double dx, double dy, Point2* hit) {
  double best = std::numeric_limits<double>::infinity();
  for (const WallSegment& s : walls) {
    const double ex = s.b.x_m - s.a.x_m, ey = s.b.y_m - s.a.y_m;
    const double den = Cross(dx, dy, ex, ey);
    if (den == 0.0) continue;
    const double wx = s.a.x_m - p.x_m, wy = s.a.y_m - p.y_m;
    const double t = Cross(wx, wy, ex, ey) / den;
    const double u = Cross(wx, wy, dx, dy) / den;
    if (t >= 0 && u >= 0 && u <= 1 && t < best) best = t;
  }
  if (!std::isfinite(best)) return false;
  *hit = Point2{p.x_m + best * dx, p.y_m + best * dy};
  return true;
}

std::vector<Point2> Rectangle(const Point2& a, const Point2& b, double half_width_m) {
  const double len = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
  const double nx = -(b.y_m - a.y_m) / len * half_width_m, ny = (b.x_m - a.x_m) / len * half_width_m;
  // CCW: right side of a, right side of b, left side of b, left side of a.
  return {{a.x_m - nx, a.y_m - ny}, {b.x_m - nx, b.y_m - ny}, {b.x_m + nx, b.y_m + ny}, {a.x_m + nx, a.y_m + ny}};
}

}  // namespace

void WorldBuilder::AddPiece(std::vector<Point2> polygon, std::vector<bool> edge_is_wall, Plane floor,
                            double height_m, const std::string& name) {
  if (SignedArea(polygon) < 0) {
    std::reverse(polygon.begin(), polygon.end());
    // Edge k ran from vertex k to k+1; after reversal it runs from n-2-k to n-1-k.
    std::vector<bool> flipped(edge_is_wall.size());
    const std::size_t n = polygon.size();
    for (std::size_t k = 0; k < n; ++k) flipped[(2 * n - 2 - k) % n] = edge_is_wall[k];
    edge_is_wall = flipped;
  }
  HeightRegion region;
  region.polygon = polygon;
  region.floor = floor;
  region.ceiling = Plane{floor.z0_m + height_m, floor.gx, floor.gy};
  region.name = name;
  geometry_.regions.push_back(region);
  pieces_.push_back(Piece{std::move(polygon), std::move(edge_is_wall)});
}

void WorldBuilder::AddDrift(const DriftSpec& drift) {
  const auto& c = drift.centreline;
  const std::size_t n = c.size();
  auto z = [&](std::size_t i) { return drift.floor_z_m.empty() ? 0.0 : drift.floor_z_m[i]; };
  const double h = 0.5 * drift.width_m;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    // Sides are walls; an end is a wall only at the polyline's ends (a dead end), and even
    // then Finish() removes it where it lies inside another drift (an open junction).
    AddPiece(Rectangle(c[i], c[i + 1], h), {true, i + 2 == n, true, i == 0},
             SlopedPlane(c[i], c[i + 1], z(i), z(i + 1)), drift.height_m,
             drift.name + " segment " + std::to_string(i));
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    // The bevel on the outside of the bend at c[i].
    const double d1x = c[i].x_m - c[i - 1].x_m, d1y = c[i].y_m - c[i - 1].y_m;
    const double d2x = c[i + 1].x_m - c[i].x_m, d2y = c[i + 1].y_m - c[i].y_m;
    const double turn = Cross(d1x, d1y, d2x, d2y);
    if (std::abs(turn) < 1e-12 * std::hypot(d1x, d1y) * std::hypot(d2x, d2y)) continue;
    const double side = turn > 0 ? -h : h;  // the outside: right of a left turn
    const double l1 = std::hypot(d1x, d1y), l2 = std::hypot(d2x, d2y);
    const Point2 p1{c[i].x_m - d1y / l1 * side, c[i].y_m + d1x / l1 * side};
    const Point2 p2{c[i].x_m - d2y / l2 * side, c[i].y_m + d2x / l2 * side};
    AddPiece({c[i], p1, p2}, {false, true, false}, Plane{z(i), 0, 0}, drift.height_m,
             drift.name + " bend " + std::to_string(i));
  }
}

void WorldBuilder::AddRoomAndPillar(const RoomAndPillarSpec& s) {
  const double w = s.pillar_columns * s.pillar_x_m + (s.pillar_columns + 1) * s.entry_m;
  const double l = s.pillar_rows * s.pillar_y_m + (s.pillar_rows + 1) * s.entry_m;
  const Point2& o = s.origin;
  AddPiece({o, {o.x_m + w, o.y_m}, {o.x_m + w, o.y_m + l}, {o.x_m, o.y_m + l}}, {true, true, true, true},
           Plane{s.floor_z_m, 0, 0}, s.height_m, s.name);
  for (int r = 0; r < s.pillar_rows; ++r) {
    for (int col = 0; col < s.pillar_columns; ++col) {
      const double x0 = o.x_m + s.entry_m + col * (s.pillar_x_m + s.entry_m);
      const double y0 = o.y_m + s.entry_m + r * (s.pillar_y_m + s.entry_m);
      const Point2 p[4] = {{x0, y0}, {x0 + s.pillar_x_m, y0}, {x0 + s.pillar_x_m, y0 + s.pillar_y_m},
                           {x0, y0 + s.pillar_y_m}};
      // Clockwise round the pillar, so the free space is on each wall's left.
      for (int k = 0; k < 4; ++k) extra_walls_.push_back(WallSegment{p[(k + 1) % 4], p[k], Material::kRock, false});
    }
  }
}

void WorldBuilder::AddStopping(const Point2& point, double along_rad) {
  stoppings_.push_back(Stopping{point, along_rad});
}

void WorldBuilder::AddStep(const std::vector<Point2>& polygon, double floor_z_m) {
  geometry_.regions.push_back(HeightRegion{polygon, Plane{floor_z_m, 0, 0}, Plane{kOverlayFar_m, 0, 0},
                                           Material::kRock, Material::kRock, "step"});
}

void WorldBuilder::AddLowCeiling(const std::vector<Point2>& polygon, double ceiling_z_m) {
  geometry_.regions.push_back(HeightRegion{polygon, Plane{-kOverlayFar_m, 0, 0}, Plane{ceiling_z_m, 0, 0},
                                           Material::kRock, Material::kRock, "low ceiling"});
}

void WorldBuilder::AddWater(const std::vector<Point2>& polygon, double surface_z_m, Material material) {
  geometry_.regions.push_back(HeightRegion{polygon, Plane{surface_z_m, 0, 0}, Plane{kOverlayFar_m, 0, 0},
                                           material, Material::kRock, "water"});
}

void WorldBuilder::AddBeam(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m) {
  geometry_.obstacles.push_back(Obstacle{Capsule{a, b, radius_m}, Material::kSteel, false, "beam"});
}

void WorldBuilder::AddRubble(const Point2& center, double floor_z_m, double length_m, double width_m,
                             double height_m, double yaw_rad) {
  // Centred on the floor: the part below the floor is hidden by it.
  const Ellipsoid mound{Eigen::Vector3d(center.x_m, center.y_m, floor_z_m),
                        Eigen::Vector3d(0.5 * length_m, 0.5 * width_m, height_m), yaw_rad};
  geometry_.obstacles.push_back(Obstacle{mound, Material::kRubble, false, "rubble"});
}

void WorldBuilder::AddRails(const std::vector<Point2>& polyline, double floor_z_m, double gauge_m,
                            double height_m, double rail_width_m) {
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i) {
    const Point2& a = polyline[i];
    const Point2& b = polyline[i + 1];
    const double len = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    const double yaw = std::atan2(b.y_m - a.y_m, b.x_m - a.x_m);
    for (const double side : {-0.5 * gauge_m, 0.5 * gauge_m}) {
      const double cx = 0.5 * (a.x_m + b.x_m) - std::sin(yaw) * side;
      const double cy = 0.5 * (a.y_m + b.y_m) + std::cos(yaw) * side;
      const Box rail{Eigen::Vector3d(cx, cy, floor_z_m + 0.5 * height_m),
                     Eigen::Vector3d(0.5 * len, 0.5 * rail_width_m, 0.5 * height_m), yaw};
      geometry_.obstacles.push_back(Obstacle{rail, Material::kSteel, true, "rail"});
    }
  }
}

WorldGeometry WorldBuilder::Finish() {
  std::vector<WallSegment> walls;
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const Piece& piece = pieces_[i];
    const std::size_t n = piece.polygon.size();
    for (std::size_t k = 0; k < n; ++k) {
      if (!piece.edge_is_wall[k]) continue;
      const Point2& p = piece.polygon[k];
      const Point2& q = piece.polygon[(k + 1) % n];
      std::vector<std::pair<double, double>> removed;
      for (std::size_t j = 0; j < pieces_.size(); ++j) {
        double u0, u1;
        if (j != i && SegmentInsideInterval(p, q, pieces_[j].polygon, &u0, &u1)) removed.emplace_back(u0, u1);
      }
      std::sort(removed.begin(), removed.end());
      double u = 0.0;  // keep the complement of the union of removed intervals
      auto emit = [&](double a, double b) {
        if (b - a <= 1e-9) return;
        walls.push_back(WallSegment{{p.x_m + a * (q.x_m - p.x_m), p.y_m + a * (q.y_m - p.y_m)},
                                    {p.x_m + b * (q.x_m - p.x_m), p.y_m + b * (q.y_m - p.y_m)},
                                    Material::kRock, false});  // CCW piece edge: free on the left
      };
      for (const auto& [a, b] : removed) {
        emit(u, a);
        u = std::max(u, b);
      }
      emit(u, 1.0);
    }
  }
  walls.insert(walls.end(), extra_walls_.begin(), extra_walls_.end());
  // Stoppings span the drift between the nearest walls on either side.
  std::vector<WallSegment> stoppings;
  for (const Stopping& s : stoppings_) {
    const double dx = -std::sin(s.along_rad), dy = std::cos(s.along_rad);
    Point2 left, right;
    if (NearestWall(walls, s.point, dx, dy, &left) && NearestWall(walls, s.point, -dx, -dy, &right)) {
      stoppings.push_back(WallSegment{right, left, Material::kStopping, true});  // seen from both sides
    }
  }
  walls.insert(walls.end(), stoppings.begin(), stoppings.end());
  geometry_.walls = std::move(walls);
  geometry_.source = source_;
  return geometry_;
}

}  // namespace adit::sim
