#include "sim/ray_cast.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace adit::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Step 1: [t_enter, t_exit] of the ray inside the grid box, false if it misses. inv_d are
// the reciprocals of the direction (infinite for a zero component).
bool ClipToGrid(const SegmentGrid& g, double ox, double oy, double inv_dx, double inv_dy, double t_max,
                double* t_enter, double* t_exit) {
  double lo = 0.0, hi = t_max;
  const double box[2][2] = {{g.x0_m, g.x0_m + g.nx * g.cell_m}, {g.y0_m, g.y0_m + g.ny * g.cell_m}};
  const double o[2] = {ox, oy}, inv[2] = {inv_dx, inv_dy};
  for (int k = 0; k < 2; ++k) {
    if (std::isinf(inv[k])) {
      if (o[k] < box[k][0] || o[k] > box[k][1]) return false;
      continue;
    }
    double t0 = (box[k][0] - o[k]) * inv[k];
    double t1 = (box[k][1] - o[k]) * inv[k];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  *t_enter = lo;
  *t_exit = hi;
  return lo <= hi;
}

}  // namespace

RayHit2 CastRay2(const World& world, const Point2& origin, double dx, double dy, double t_max) {
  return CastRay2Until(world, origin, dx, dy, t_max, kInf);
}

RayHit2 CastRay2Until(const World& world, const Point2& origin, double dx, double dy, double t_max,
                      double t_stop) {
  const SegmentGrid& g = world.grid();
  const double ox = origin.x_m, oy = origin.y_m;
  RayHit2 result;
  const double inv_dx = 1.0 / dx, inv_dy = 1.0 / dy;  // +-inf for a zero component
  // Step 1, skipped for the usual ray that starts inside the grid.
  const double fx = (ox - g.x0_m) * g.inv_cell, fy = (oy - g.y0_m) * g.inv_cell;
  double t_enter = 0.0, t_exit = t_max;
  int ix, iy;
  if (fx >= 0.0 && fy >= 0.0 && fx < g.nx && fy < g.ny) {
    ix = static_cast<int>(fx);
    iy = static_cast<int>(fy);
  } else {
    if (!ClipToGrid(g, ox, oy, inv_dx, inv_dy, t_max, &t_enter, &t_exit)) return result;
    const double px = ox + t_enter * dx, py = oy + t_enter * dy;
    ix = std::clamp(static_cast<int>((px - g.x0_m) * g.inv_cell), 0, g.nx - 1);
    iy = std::clamp(static_cast<int>((py - g.y0_m) * g.inv_cell), 0, g.ny - 1);
  }
  // Step 2: the t of the next x and y cell boundaries and the t between boundaries.
  const int step_x = dx > 0 ? 1 : -1;
  const int step_y = dy > 0 ? 1 : -1;
  const double t_delta_x = g.cell_m * std::abs(inv_dx);
  const double t_delta_y = g.cell_m * std::abs(inv_dy);
  double t_next_x = dx != 0 ? (g.x0_m + (ix + (dx > 0)) * g.cell_m - ox) * inv_dx : kInf;
  double t_next_y = dy != 0 ? (g.y0_m + (iy + (dy > 0)) * g.cell_m - oy) * inv_dy : kInf;
  // The best hit is kept as the fraction best_num / best_den (den > 0) and divided once at
  // the end: t_num / den < best_num / best_den  <=>  t_num * best_den < best_num * den.
  // It starts as t_max / 1, so "no hit before t_max" needs no flag of its own.
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  double best_num = std::min(t_max, t_exit), best_den = 1.0;
  std::uint32_t best_segment = kNone;
  const std::uint32_t* begin = g.cell_begin.data();
  const PackedSegment* segs = g.cell_segments.data();
  int c = iy * g.nx + ix;
  const int step_row = step_y * g.nx;
  for (;;) {
    // Step 3: the cell's segments. With w = a - o: t = (w x e) / (d x e), s = (w x d) / (d x e);
    // tested as fractions without dividing. d x e > 0 means the ray crosses from the
    // wall's free (left) side; the back side and parallel walls fail that test.
    for (const PackedSegment *s = segs + begin[c], *end = segs + begin[c + 1]; s != end; ++s) {
      const double den = dx * s->ey - dy * s->ex;
      const double wx = s->ax - ox, wy = s->ay - oy;
      const double t_num = wx * s->ey - wy * s->ex;
      const double s_num = wx * dy - wy * dx;
      if ((den > 0.0) & (t_num >= 0.0) & (s_num >= 0.0) & (s_num <= den) & (t_num * best_den <= best_num * den)) {
        best_num = t_num;
        best_den = den;
        best_segment = s->index;
      }
    }
    // Step 4: stop once the best hit (or t_max) is no later than this cell's exit.
    const double t_cell_exit = std::min(t_next_x, t_next_y);
    if (best_num <= t_cell_exit * best_den) break;
    if (t_cell_exit > t_stop) break;  // the caller has no use for a wall beyond t_stop
    // Next cell, written with selects instead of branches: which boundary comes first is
    // a coin toss for the branch predictor on a slanted ray.
    const bool along_x = t_next_x < t_next_y;
    ix += along_x ? step_x : 0;
    iy += along_x ? 0 : step_y;
    c += along_x ? step_x : step_row;
    t_next_x += along_x ? t_delta_x : 0.0;
    t_next_y += along_x ? 0.0 : t_delta_y;
    if ((static_cast<unsigned>(ix) >= static_cast<unsigned>(g.nx)) | (static_cast<unsigned>(iy) >= static_cast<unsigned>(g.ny))) break;
  }
  const bool found = best_segment != kNone;
  if (found) {
    result.hit = true;
    result.t = best_num / best_den;
    result.segment = best_segment;
  }
  return result;
}

}  // namespace adit::sim

namespace adit::sim {
namespace {

using Eigen::Vector3d;

// Cyrus-Beck: the t interval of the ray's plan projection inside a convex CCW polygon, and
// the index of the edge it enters through (-1 if it starts inside).
bool ClipToConvex(const std::vector<Point2>& poly, const Vector3d& o, const Vector3d& d, double* t0,
                  double* t1, int* entry_edge) {
  double lo = 0.0, hi = *t1;
  int entry = -1;
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Point2& p = poly[k];
    const Point2& q = poly[k + 1 < n ? k + 1 : 0];  // no integer division: this loop runs per ray and region
    const double ex = q.x_m - p.x_m, ey = q.y_m - p.y_m;
    // Inside is left of the edge: f(t) = e x (o + t d - p) >= 0.
    const double f0 = ex * (o.y() - p.y_m) - ey * (o.x() - p.x_m);
    const double df = ex * d.y() - ey * d.x();
    if (df == 0.0) {
      if (f0 < 0.0) return false;
      continue;
    }
    const double t = -f0 / df;
    if (df > 0.0) {
      if (t > lo) {
        lo = t;
        entry = static_cast<int>(k);
      }
    } else {
      hi = std::min(hi, t);
    }
    if (lo > hi) return false;
  }
  *t0 = lo;
  *t1 = hi;
  *entry_edge = entry;
  return true;
}

Vector3d EdgeNormalTowards(const std::vector<Point2>& poly, int edge) {
  const Point2& p = poly[edge];
  const Point2& q = poly[(edge + 1) % poly.size()];
  // Outward normal of a CCW polygon's edge: the ray comes from outside, so this faces it.
  return Vector3d(q.y_m - p.y_m, -(q.x_m - p.x_m), 0.0).normalized();
}

// Whether o + t d for some t in [0, t_max] lies in the box lo..hi over its first n axes
// (slab test). Used only to skip elements, on boxes grown by kCullMargin_m: a NaN from a
// huge reciprocal is ignored by std::max / std::min, which keeps the element.
// inv_d holds 1 / d per axis, computed once per ray.
bool SegmentMeetsBox(const double* lo, const double* hi, const double* o, const double* d, const double* inv_d,
                     int n, double t_max) {
  double t_lo = 0.0, t_hi = t_max;
  for (int k = 0; k < n; ++k) {
    if (d[k] == 0.0) {
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - o[k]) * inv_d[k], tb = (hi[k] - o[k]) * inv_d[k];
    if (ta > tb) std::swap(ta, tb);
    t_lo = std::max(t_lo, ta);
    t_hi = std::min(t_hi, tb);
    if (t_lo > t_hi) return false;
  }
  return true;
}

bool SegmentMeetsPlanBox(const RegionCull& c, const Vector3d& o, const Vector3d& d, const Vector3d& inv_d,
                         double t_max) {
  const double lo[2] = {c.x_lo_m, c.y_lo_m}, hi[2] = {c.x_hi_m, c.y_hi_m};
  return SegmentMeetsBox(lo, hi, o.data(), d.data(), inv_d.data(), 2, t_max);
}

bool SegmentMeetsBox3(const CullBox3& b, const Vector3d& o, const Vector3d& d, const Vector3d& inv_d,
                      double t_max) {
  return SegmentMeetsBox(b.lo_m.data(), b.hi_m.data(), o.data(), d.data(), inv_d.data(), 3, t_max);
}

// Floor and ceiling of one region along the ray; updates *best. floor_normal (up) and
// ceiling_normal (down) are the region's unit plane normals.
void CastRegion(const HeightRegion& r, const Vector3d& floor_normal, const Vector3d& ceiling_normal,
                std::uint32_t index, const Vector3d& o, const Vector3d& d, RayHit3* best) {
  double t0 = 0.0, t1 = best->t;
  int entry = -1;
  if (!ClipToConvex(r.polygon, o, d, &t0, &t1, &entry)) return;
  // Height above the floor h(t) = h0 + t * dh and below the ceiling k(t) = k0 + t * dk are
  // linear in t because the planes and the ray are.
  const double h0 = o.z() - r.floor.At(o.x(), o.y());
  const double dh = d.z() - (r.floor.gx * d.x() + r.floor.gy * d.y());
  const double k0 = r.ceiling.At(o.x(), o.y()) - o.z();
  const double dk = (r.ceiling.gx * d.x() + r.ceiling.gy * d.y()) - d.z();
  struct Surface { double v0, dv; HitKind kind; Material material; Vector3d normal; };
  const Surface surfaces[2] = {
      {h0, dh, HitKind::kFloor, r.floor_material, floor_normal},
      {k0, dk, HitKind::kCeiling, r.ceiling_material, ceiling_normal}};
  for (const Surface& s : surfaces) {
    const double v_entry = s.v0 + t0 * s.dv;
    double t_hit = -1.0;
    Vector3d normal = s.normal;
    HitKind kind = s.kind;
    if (v_entry < 0.0) {
      // Entering beyond the surface: the region's vertical face (or the origin is buried).
      t_hit = t0;
      if (entry >= 0) {
        normal = EdgeNormalTowards(r.polygon, entry);
        kind = HitKind::kRegionFace;
      }
    } else if (s.dv < 0.0) {
      t_hit = -s.v0 / s.dv;
    }
    if (t_hit >= t0 && t_hit <= t1 && t_hit < best->t) {
      best->kind = kind;
      best->t = t_hit;
      best->normal = normal;
      best->material = kind == HitKind::kRegionFace ? Material::kRock : s.material;
      best->index = index;
    }
  }
}

double IntersectBox(const Box& b, const Vector3d& o, const Vector3d& d, double t_max, Vector3d* normal) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(b.yaw_rad, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d ol = R.transpose() * (o - b.center_m);
  const Vector3d dl = R.transpose() * d;
  double lo = 0.0, hi = t_max;
  int axis = -1;
  double sign = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double h = b.half_extent_m[k];
    if (dl[k] == 0.0) {
      if (std::abs(ol[k]) > h) return -1.0;
      continue;
    }
    double ta = (-h - ol[k]) / dl[k], tb = (h - ol[k]) / dl[k];
    const double s = dl[k] > 0 ? -1.0 : 1.0;  // the face entered faces against the ray
    if (ta > tb) std::swap(ta, tb);
    if (ta > lo) {
      lo = ta;
      axis = k;
      sign = s;
    }
    hi = std::min(hi, tb);
    if (lo > hi) return -1.0;
  }
  Vector3d n_local = Vector3d::Zero();
  if (axis >= 0) n_local[axis] = sign;
  *normal = R * n_local;
  return lo;
}

// Smallest root >= 0 of a t^2 + 2 b t + c = 0 (a > 0), or -1.
double FirstRoot(double a, double b, double c) {
  const double disc = b * b - a * c;
  if (disc < 0.0) return -1.0;
  const double sq = std::sqrt(disc);
  const double t_near = (-b - sq) / a;
  if (t_near >= 0.0) return t_near;
  if (c <= 0.0) return 0.0;  // origin inside
  return -1.0;
}

double IntersectCylinder(const Cylinder& cy, const Vector3d& o, const Vector3d& d, double t_max, Vector3d* normal) {
  double best = -1.0;
  const double ox = o.x() - cy.x_m, oy = o.y() - cy.y_m;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0.0) {
    const double t = FirstRoot(a, ox * d.x() + oy * d.y(), ox * ox + oy * oy - cy.radius_m * cy.radius_m);
    const double z = o.z() + t * d.z();
    if (t >= 0.0 && z >= cy.z_min_m && z <= cy.z_max_m) {
      best = t;
      *normal = Vector3d(ox + t * d.x(), oy + t * d.y(), 0.0).normalized();
    }
  }
  // Caps.
  for (const double zc : {cy.z_min_m, cy.z_max_m}) {
    if (d.z() == 0.0) break;
    const double t = (zc - o.z()) / d.z();
    if (t < 0.0 || (best >= 0.0 && t >= best)) continue;
    const double x = ox + t * d.x(), y = oy + t * d.y();
    if (x * x + y * y <= cy.radius_m * cy.radius_m) {
      best = t;
      *normal = Vector3d(0, 0, zc == cy.z_min_m ? -1.0 : 1.0);
    }
  }
  return best <= t_max ? best : -1.0;
}

// Capsule: the nearest of the side (an infinite cylinder clipped to the segment) and the
// two end spheres (after Inigo Quilez, "intersectors", capsule).
double IntersectCapsule(const Capsule& c, const Vector3d& o, const Vector3d& d, double t_max, Vector3d* normal) {
  const Vector3d ba = c.b_m - c.a_m;
  const Vector3d oa = o - c.a_m;
  const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa);
  const double rdoa = d.dot(oa), oaoa = oa.dot(oa);
  const double r2 = c.radius_m * c.radius_m;
  double best = -1.0;
  const double a = baba - bard * bard;
  if (a > 0.0) {
    const double b = baba * rdoa - baoa * bard;
    const double cc = baba * oaoa - baoa * baoa - r2 * baba;
    const double t = FirstRoot(a, b, cc);
    const double y = baoa + t * bard;
    if (t >= 0.0 && y > 0.0 && y < baba) best = t;
  }
  for (const Vector3d& center : {c.a_m, c.b_m}) {
    const Vector3d oc = o - center;
    const double t = FirstRoot(1.0, oc.dot(d), oc.dot(oc) - r2);
    if (t >= 0.0 && (best < 0.0 || t < best)) best = t;
  }
  if (best < 0.0 || best > t_max) return -1.0;
  const Vector3d p = o + best * d;
  const double u = std::clamp((p - c.a_m).dot(ba) / baba, 0.0, 1.0);
  *normal = (p - (c.a_m + u * ba)).normalized();
  return best;
}

double IntersectEllipsoid(const Ellipsoid& e, const Vector3d& o, const Vector3d& d, double t_max, Vector3d* normal) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(e.yaw_rad, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d inv = e.semi_axis_m.cwiseInverse();
  // In the ellipsoid's frame scaled to a unit sphere the ray stays a ray with the same t.
  const Vector3d os = (R.transpose() * (o - e.center_m)).cwiseProduct(inv);
  const Vector3d ds = (R.transpose() * d).cwiseProduct(inv);
  const double t = FirstRoot(ds.dot(ds), os.dot(ds), os.dot(os) - 1.0);
  if (t < 0.0 || t > t_max) return -1.0;
  const Vector3d ps = os + t * ds;
  *normal = (R * ps.cwiseProduct(inv)).normalized();  // gradient of |S^-1 R^T (p - c)|^2
  return t;
}

}  // namespace

double IntersectShape(const Shape& shape, const Vector3d& origin, const Vector3d& direction, double t_max,
                      Vector3d* normal) {
  if (const Box* b = std::get_if<Box>(&shape)) return IntersectBox(*b, origin, direction, t_max, normal);
  if (const Cylinder* c = std::get_if<Cylinder>(&shape)) return IntersectCylinder(*c, origin, direction, t_max, normal);
  if (const Capsule* c = std::get_if<Capsule>(&shape)) return IntersectCapsule(*c, origin, direction, t_max, normal);
  return IntersectEllipsoid(std::get<Ellipsoid>(shape), origin, direction, t_max, normal);
}

namespace {

// CastRay3 with (cull) or without the bounding-box tests of World::region_culls() and
// World::obstacle_boxes(); both give the same bits (tests/sim/world_test.cc).
RayHit3 CastRay3Impl(const World& world, const Vector3d& origin, const Vector3d& direction, double t_max,
                     bool cull) {
  RayHit3 best;
  best.t = t_max;
  // (a) walls, on the plan projection: the parameter t is shared with the 3-D ray.
  const bool plan_ray = direction.x() != 0.0 || direction.y() != 0.0;
  auto wall_hit = [&](const RayHit2& wall) {
    const WallSegment& s = world.walls()[wall.segment];
    Vector3d n = cull ? world.wall_normals()[wall.segment] : WallNormal(s);
    if (n.dot(direction) > 0) n = -n;
    RayHit3 hit;
    hit.kind = HitKind::kWall;
    hit.t = wall.t;
    hit.normal = n;
    hit.material = s.material;
    hit.index = wall.segment;
    return hit;
  };
  if (plan_ray && !cull) {
    const RayHit2 wall = CastRay2(world, Point2{origin.x(), origin.y()}, direction.x(), direction.y(), t_max);
    if (wall.hit) best = wall_hit(wall);
  }
  // With cull, the walls come last (below), once the nearest floor, ceiling or obstacle
  // bounds how far the plan ray must walk. Same answer: every other candidate's t does not
  // depend on the order (the order only gates candidates against the best so far), the
  // others replace the best only when strictly nearer, so the wall wins iff wall.t <= their
  // best t, and CastRay2Until returns CastRay2's very hit whenever that hit is nearer than
  // t_stop by a margin far above rounding (ray_cast.h).
  // (b) floor and ceiling of every region.
  const auto& regions = world.regions();
  const auto& culls = world.region_culls();
  const Vector3d inv_d = direction.cwiseInverse();  // for the culling slab tests only
  for (std::uint32_t i = 0; i < regions.size(); ++i) {
    if (cull) {
      if (!SegmentMeetsPlanBox(culls[i], origin, direction, inv_d, best.t)) continue;
      CastRegion(regions[i], culls[i].floor_normal, culls[i].ceiling_normal, i, origin, direction, &best);
    } else {
      CastRegion(regions[i], PlaneNormalUp(regions[i].floor), -PlaneNormalUp(regions[i].ceiling), i, origin,
                 direction, &best);
    }
  }
  // (c) obstacles.
  const auto& obstacles = world.obstacles();
  const auto& boxes = world.obstacle_boxes();
  for (std::uint32_t i = 0; i < obstacles.size(); ++i) {
    if (cull && !SegmentMeetsBox3(boxes[i], origin, direction, inv_d, best.t)) continue;
    Vector3d n;
    const double t = IntersectShape(obstacles[i].shape, origin, direction, best.t, &n);
    if (t >= 0.0 && t < best.t) {
      best.kind = HitKind::kObstacle;
      best.t = t;
      best.normal = n;
      best.material = obstacles[i].material;
      best.index = i;
    }
  }
  if (plan_ray && cull) {
    const bool other = best.kind != HitKind::kNone;
    const double t_stop = other ? best.t * (1.0 + 1e-6) + 1e-9 : kInf;
    const RayHit2 wall =
        CastRay2Until(world, Point2{origin.x(), origin.y()}, direction.x(), direction.y(), t_max, t_stop);
    if (wall.hit && (!other || wall.t <= best.t)) best = wall_hit(wall);
  }
  if (best.kind == HitKind::kNone) best.t = t_max;
  return best;
}

}  // namespace

RayHit3 CastRay3(const World& world, const Vector3d& origin, const Vector3d& direction, double t_max) {
  // A default-constructed World has no culls; its (empty) element lists need none.
  return CastRay3Impl(world, origin, direction, t_max,
                      world.region_culls().size() == world.regions().size() &&
                          world.obstacle_boxes().size() == world.obstacles().size() &&
                          world.wall_normals().size() == world.walls().size());
}

RayHit3 CastRay3Unculled(const World& world, const Vector3d& origin, const Vector3d& direction, double t_max) {
  return CastRay3Impl(world, origin, direction, t_max, false);
}

}  // namespace adit::sim
