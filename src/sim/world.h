// The simulated mine: walls in plan, a height model for floor and ceiling, and 3-D
// obstacles -- a representation chosen so that every ray cast (sim/ray_cast.h) is an
// analytic intersection, not a march.
//
//   plan     walls are 2-D line segments, extruded vertically without bound; they are the
//            boundary of the free space (rock on one side). A uniform grid over the plan
//            lists, per cell, every segment that touches the cell (conservatively), so a
//            2-D ray visits cells by DDA and tests only their segments.
//   height   convex plan regions, each with a planar floor z = z0 + gx x + gy y and a
//            planar ceiling. Where regions overlap the floor is the highest floor and the
//            ceiling the lowest ceiling: a step is a region with a raised floor, a low
//            ceiling a region with a lowered one, standing water a region whose floor sits
//            a little above the rock floor and has the "no return" or "specular" material.
//   objects  boxes (oriented in yaw: rails, sleepers, props), vertical cylinders (props),
//            capsules (a segment with a radius: a broken beam draped across the drift) and
//            ellipsoids oriented in yaw (a roof-fall rubble pile).
//
// A World is built once from a WorldGeometry (World::Build) and is immutable afterwards.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "base/error.h"
#include "base/pose2.h"

namespace adit::sim {

// What a surface does to a laser beam (sim/sensors.h uses it).
enum class Material : std::uint8_t {
  kRock = 0,      // diffuse return
  kStopping = 1,  // a ventilation stopping (block or brattice wall): diffuse return
  kNoReturn = 2,  // mud or dark water: the beam is absorbed, range 0 ("no valid return")
  kSpecular = 3,  // still water: the beam is mirrored and returns from its reflection
  kSteel = 4,     // rails, beams: diffuse return
  kRubble = 5,    // roof fall: diffuse return
};

const char* MaterialName(Material material);

// Walls are one-sided: the free space lies to the left of a -> b (walls run
// counter-clockwise around the free space, clockwise around a pillar), and a ray meets a
// wall only when it crosses from the left -- which is always the case for the first wall
// met by a ray that starts in free space, so culling the other side loses nothing and
// halves the tests. A wall with free space on both sides (a stopping seen from either
// side, a thin partition) is two_sided.
struct WallSegment {
  Point2 a;
  Point2 b;
  Material material = Material::kRock;
  bool two_sided = false;
};

// z = z0_m + gx * x + gy * y, in the world frame.
struct Plane {
  double z0_m = 0.0;
  double gx = 0.0;  // dz/dx
  double gy = 0.0;  // dz/dy
  double At(double x_m, double y_m) const { return z0_m + gx * x_m + gy * y_m; }
};

struct HeightRegion {
  std::vector<Point2> polygon;  // convex, counter-clockwise, >= 3 vertices
  Plane floor;
  Plane ceiling{2.5, 0.0, 0.0};
  Material floor_material = Material::kRock;
  Material ceiling_material = Material::kRock;
  std::string name;  // for messages: "drift 'main' segment 3", "step", ...
};

// A box yawed about the vertical through its centre.
struct Box {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extent_m = Eigen::Vector3d::Constant(0.5);
  double yaw_rad = 0.0;
};

struct Cylinder {  // vertical axis
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.1;
  double z_min_m = 0.0;
  double z_max_m = 1.0;
};

struct Capsule {  // all points within radius_m of the segment a_m..b_m
  Eigen::Vector3d a_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_m = Eigen::Vector3d::UnitX();
  double radius_m = 0.1;
};

struct Ellipsoid {  // semi-axes along the yawed x, y and the vertical
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d semi_axis_m = Eigen::Vector3d::Constant(1.0);
  double yaw_rad = 0.0;
};

using Shape = std::variant<Box, Cylinder, Capsule, Ellipsoid>;

struct Obstacle {
  Shape shape;
  Material material = Material::kRock;
  bool is_rail = false;  // wheels count contacts with rails (sim/vehicle_model.h)
  std::string name;
};

struct WorldGeometry {
  std::vector<WallSegment> walls;
  std::vector<HeightRegion> regions;
  std::vector<Obstacle> obstacles;
  Pose2 start;            // where the vehicle starts; the closedness check casts from here
  std::string source;     // file or builder name, for messages
};

struct WorldParams {
  double grid_cell_m = 3.0;           // DDA cell ~ a drift width: 2-3 cells and ~5 wall tests per ray (tests/bench)
  double join_tolerance_m = 1e-6;     // wall ends closer than this count as joined
  std::int64_t closure_rays = 3600;   // rays fanned from the start by the closedness check
  double closure_range_m = 1.0e5;     // a ray longer than this has escaped

  template <class V>
  void VisitFields(V& v) {
    v.Field("grid_cell_m", grid_cell_m, "m", "cell of the ray-casting grid");
    v.Field("join_tolerance_m", join_tolerance_m, "m", "wall ends closer than this are joined");
    v.Field("closure_rays", closure_rays, "", "rays fanned from the start to prove the world closed");
    v.Field("closure_range_m", closure_range_m, "m", "a ray longer than this has escaped the world");
  }
  bool IsValid(std::string* why) const;
};

// A wall segment as the ray caster stores it, once per grid cell it touches (twice, once
// per direction, if two-sided): origin and edge vector inline so a cell's tests read one
// contiguous block.
struct PackedSegment {
  double ax, ay, ex, ey;
  std::uint32_t index;  // into World::walls()
};

// Uniform grid over the plan; cell (ix, iy) lists cell_segments[cell_begin[c]..cell_begin[c+1])
// with c = iy * nx + ix.
struct SegmentGrid {
  double x0_m = 0.0, y0_m = 0.0, cell_m = 1.0, inv_cell = 1.0;
  int nx = 0, ny = 0;
  std::vector<std::uint32_t> cell_begin;
  std::vector<PackedSegment> cell_segments;
};

// Bounds the ray caster tests before the exact intersections (sim/ray_cast.h), built once
// by World::Build. Each box is the element's extent grown by kCullMargin_m, so a ray whose
// segment misses the box cannot be given a hit by the exact test: the margin is orders of
// magnitude above the rounding of those tests, and skipping an element changes no bit.
constexpr double kCullMargin_m = 1e-3;

struct CullBox3 {
  Eigen::Vector3d lo_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi_m = Eigen::Vector3d::Zero();
};

// Per height region: its plan bounding box (z unbounded) and the unit normals of its floor
// (facing up) and ceiling (facing down), which every floor or ceiling hit reports.
struct RegionCull {
  double x_lo_m = 0.0, y_lo_m = 0.0, x_hi_m = 0.0, y_hi_m = 0.0;
  Eigen::Vector3d floor_normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d ceiling_normal = -Eigen::Vector3d::UnitZ();
};

class World {
 public:
  // Validates the geometry (finite numbers, convex regions, positive sizes), builds the
  // grid and proves the world closed. Errors name geometry.source and the element.
  static Outcome<World> Build(WorldGeometry geometry, const WorldParams& params = {});

  const std::vector<WallSegment>& walls() const { return geometry_.walls; }
  const std::vector<HeightRegion>& regions() const { return geometry_.regions; }
  const std::vector<Obstacle>& obstacles() const { return geometry_.obstacles; }
  const Pose2& start() const { return geometry_.start; }
  const std::string& source() const { return geometry_.source; }
  const SegmentGrid& grid() const { return grid_; }
  // One per region and one per obstacle, in the same order (empty for a default World).
  const std::vector<RegionCull>& region_culls() const { return region_culls_; }
  const std::vector<CullBox3>& obstacle_boxes() const { return obstacle_boxes_; }
  // Per wall: its unit normal (-(b - a).y, (b - a).x, 0), normalised once here instead of
  // per ray hit (WallNormal).
  const std::vector<Eigen::Vector3d>& wall_normals() const { return wall_normals_; }

  // Floor and ceiling heights at a plan point (highest floor, lowest ceiling of the regions
  // containing it); false if no region contains the point.
  bool FloorAt(double x_m, double y_m, double* floor_z_m, Material* material = nullptr) const;
  bool CeilingAt(double x_m, double y_m, double* ceiling_z_m) const;

 private:
  WorldGeometry geometry_;
  SegmentGrid grid_;
  std::vector<RegionCull> region_culls_;
  std::vector<CullBox3> obstacle_boxes_;
  std::vector<Eigen::Vector3d> wall_normals_;
};

// The unit normal of a wall, to the left of a -> b.
Eigen::Vector3d WallNormal(const WallSegment& s);

// The unit normal of z = plane.At(x, y) facing up (+z).
Eigen::Vector3d PlaneNormalUp(const Plane& plane);
// The axis-aligned box that holds the shape, not yet grown by a margin.
CullBox3 ShapeBounds(const Shape& shape);

bool PointInConvex(const std::vector<Point2>& polygon, double x_m, double y_m);

}  // namespace adit::sim
