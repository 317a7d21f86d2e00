// Exact ray casting against a World (sim/world.h).
//
// 2-D (CastRay2): Amanatides & Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing"
// (Eurographics 1987), on the world's segment grid:
//   1. clip the ray to the grid's box (slab test);
//   2. walk the cells it crosses in order (DDA: the next x or y cell boundary, whichever
//      the ray reaches first);
//   3. in each cell, intersect the ray with the cell's segments analytically (two cross
//      products; one division only for a candidate that beats the best so far);
//   4. stop as soon as the best hit lies before the cell's exit: no later cell can hold
//      a nearer one.
// A ray parallel to a segment does not hit it (grazing along a wall is not a return).
//
// 3-D (CastRay3): the nearest of (a) the walls, by CastRay2 on the ray's plan projection
// with the same parameter t; (b) the floor and ceiling planes of each height region over
// the part of the ray inside the region (Cyrus-Beck clip; a ray entering a region below its
// floor or above its ceiling hits the region's vertical face); (c) each obstacle, by its
// closed-form intersection (slabs, quadratic). Regions and obstacles whose bounding box
// (grown by kCullMargin_m, sim/world.h) the ray's segment misses are skipped untested.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "base/pose2.h"
#include "sim/world.h"

namespace adit::sim {

struct RayHit2 {
  bool hit = false;
  double t = 0.0;             // distance in units of |direction| (metres for a unit direction)
  std::uint32_t segment = 0;  // index into World::walls() when hit
};

// Casts origin + t * (dx, dy), 0 <= t <= t_max; (dx, dy) need not be unit length.
RayHit2 CastRay2(const World& world, const Point2& origin, double dx, double dy, double t_max);

// CastRay2, but the walk along the grid also ends at the first cell that starts beyond
// t_stop. If CastRay2's hit has t * (1 + 1e-6) + 1e-9 <= t_stop, this returns that same
// hit, bit for bit (the walk that finds it never passes t_stop: a wall that near is listed
// in a cell before t_stop, and the margin is far above the rounding of the cell walk);
// otherwise no hit, that same hit, or one beyond t_stop. CastRay3 uses it to end a steep ray's plan walk
// once the floor or ceiling it meets first is passed.
RayHit2 CastRay2Until(const World& world, const Point2& origin, double dx, double dy, double t_max,
                      double t_stop);

enum class HitKind : std::uint8_t { kNone = 0, kWall, kFloor, kCeiling, kRegionFace, kObstacle };

struct RayHit3 {
  HitKind kind = HitKind::kNone;
  double t = 0.0;                                   // metres for a unit direction
  Eigen::Vector3d normal = Eigen::Vector3d::Zero(); // unit, facing the ray's origin
  Material material = Material::kRock;
  std::uint32_t index = 0;  // wall, region or obstacle index, by kind
};

// Casts origin + t * direction (unit), 0 <= t <= t_max.
RayHit3 CastRay3(const World& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                 double t_max);

// CastRay3 without its bounding-box culling (World::region_culls, World::obstacle_boxes):
// the reference the tests compare CastRay3 with, bit for bit.
RayHit3 CastRay3Unculled(const World& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                         double t_max);

// First t in [0, t_max] where the ray meets one shape, or a negative number if none.
// On a hit, *normal is the outward surface normal there. Exposed for the tests.
double IntersectShape(const Shape& shape, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                      double t_max, Eigen::Vector3d* normal);

}  // namespace adit::sim
