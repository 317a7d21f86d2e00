// Exact ray-cast scans of small worlds made of wall segments, for the scan matcher tests:
// a room with a pillar, an L-shaped corridor, and a straight corridor too long to see the
// ends of (featureless along its axis).
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "base/frame.h"
#include "base/pose2.h"
#include "slam/point_cloud2.h"

namespace adit {
namespace testing {

constexpr double kPi = 3.14159265358979323846;

struct Segment {
  Point2 a;
  Point2 b;
};
using World = std::vector<Segment>;

inline void AddBox(double x0, double y0, double x1, double y1, World* world) {
  world->push_back({{x0, y0}, {x1, y0}});
  world->push_back({{x1, y0}, {x1, y1}});
  world->push_back({{x1, y1}, {x0, y1}});
  world->push_back({{x0, y1}, {x0, y0}});
}

// A 10 m x 7 m room with a 1 m x 0.8 m pillar off-centre: constrains all three directions.
inline World Room() {
  World world;
  AddBox(-4.0, -3.0, 6.0, 4.0, &world);
  AddBox(1.5, 0.8, 2.5, 1.6, &world);
  return world;
}

// A 2 m wide corridor along x that turns left into one along y at x = 1..3.
inline World LCorridor() {
  return {{{-10.0, -1.0}, {3.0, -1.0}}, {{3.0, -1.0}, {3.0, 15.0}},
          {{-10.0, 1.0}, {1.0, 1.0}},   {{1.0, 1.0}, {1.0, 15.0}},
          {{-10.0, -1.0}, {-10.0, 1.0}}};
}

// A 3 m wide corridor along x, 400 m long: with a 30 m laser its ends are never seen.
inline World StraightCorridor() {
  return {{{-200.0, -1.5}, {200.0, -1.5}}, {{-200.0, 1.5}, {200.0, 1.5}}};
}

// Distance along the ray from `origin` in direction (dx, dy) to the first wall, or infinity.
// A ring corridor around a block, 21 x 15 m, with pillars at irregular places so that one
// stretch of corridor is not like another (slam2d_test, scan_refinement_test).
inline World RingWorld() {
  World world;
  AddBox(-10.5, -7.0, 10.5, 8.0, &world);  // outer wall
  AddBox(-6.5, -3.0, 6.5, 4.0, &world);    // the block the corridor runs around
  AddBox(-4.0, -7.0, -3.4, -6.4, &world);
  AddBox(1.0, -3.6, 1.8, -3.0, &world);
  AddBox(4.5, -7.0, 5.5, -6.5, &world);
  AddBox(10.0, -1.0, 10.5, 0.5, &world);
  AddBox(6.5, 2.0, 7.2, 2.4, &world);
  AddBox(2.0, 7.3, 3.5, 8.0, &world);
  AddBox(-3.0, 4.0, -2.5, 4.9, &world);
  AddBox(-10.5, 1.0, -9.6, 1.6, &world);
  AddBox(-7.2, -2.0, -6.5, -1.0, &world);
  return world;
}

inline double CastRay(const World& world, Point2 origin, double dx, double dy) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : world) {
    const double ex = s.b.x_m - s.a.x_m;
    const double ey = s.b.y_m - s.a.y_m;
    const double denom = dx * ey - dy * ex;
    if (std::abs(denom) < 1e-15) continue;
    const double wx = s.a.x_m - origin.x_m;
    const double wy = s.a.y_m - origin.y_m;
    const double t = (wx * ey - wy * ex) / denom;  // along the ray
    const double u = (wx * dy - wy * dx) / denom;  // along the segment
    if (t > 0.0 && u >= 0.0 && u <= 1.0 && t < best) best = t;
  }
  return best;
}

// A scan from `T_world_sensor`: `beams` beams over [-pi/2, pi/2] (the Intel log's SICK).
inline LaserScan CastScan(const World& world, const Pose2& T_world_sensor, int beams = 180,
                          float range_max_m = 30.0f) {
  LaserScan scan;
  scan.angle_min_rad = -kPi / 2.0;
  scan.angle_increment_rad = kPi / (beams - 1);
  scan.range_max_m = range_max_m;
  for (int i = 0; i < beams; ++i) {
    const double angle = T_world_sensor.yaw_rad + scan.angle_min_rad + i * scan.angle_increment_rad;
    const double range_m = CastRay(world, {T_world_sensor.x_m, T_world_sensor.y_m},
                                   std::cos(angle), std::sin(angle));
    scan.ranges_m.push_back(range_m < range_max_m ? static_cast<float>(range_m) : range_max_m);
  }
  return scan;
}

inline PointCloud2 CastCloud(const World& world, const Pose2& T_world_sensor) {
  return ScanToPointCloud(CastScan(world, T_world_sensor), MountPose{});
}

}  // namespace testing
}  // namespace adit

namespace adit {
namespace testing {

// (helper-40) A closed corridor along x, 34 m x 3 m (x -2..32, y -1.5..1.5), with wedges on
// both walls at irregular places (1.2 m along the wall, 0.3 m deep: faces 27 degrees off the
// wall). A 180-degree laser looking +x sees only the faces of boxes that face -x and one
// looking -x only those facing +x, so square boxes would give two passes the opposite ways
// nothing in common along the axis; the wedges' faces are seen from both ways
// (scan_refinement_test's out-and-back run).
inline void AddWedge(double x0, double wall_y, double depth, World* world) {
  world->push_back({{x0, wall_y}, {x0 + 0.6, wall_y + depth}});
  world->push_back({{x0 + 0.6, wall_y + depth}, {x0 + 1.2, wall_y}});
}

inline World OutAndBackCorridor() {
  World world;
  AddBox(-2.0, -1.5, 32.0, 1.5, &world);
  for (double x : {3.0, 9.5, 14.0, 21.0, 27.0}) AddWedge(x, -1.5, 0.3, &world);
  for (double x : {5.5, 12.0, 17.5, 24.0}) AddWedge(x, 1.5, -0.3, &world);
  return world;
}

}  // namespace testing
}  // namespace adit
