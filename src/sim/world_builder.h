// Builds mine worlds (sim/world.h) from parts: drifts along polyline centrelines,
// room-and-pillar sections, stoppings, and the obstacles of the issue (a beam draped
// across the drift, a roof fall, a low ceiling, rails, standing water or mud, a step).
//
// How walls come out right where parts meet: the free space is a union of convex pieces
// (a rectangle per centreline segment, a bevel triangle on the outside of each bend, a
// room rectangle). Each piece proposes wall edges (its sides, its end caps, the bevel);
// Finish() removes the parts of every proposed edge that lie strictly inside another
// piece. What remains is the boundary of the union, so crossings, T-junctions and bends
// need no special case -- as long as parts overlap (a branch starts on the centreline of
// the drift it leaves) rather than merely touch.
#pragma once

#include <string>
#include <vector>

#include "base/pose2.h"
#include "sim/world.h"

namespace adit::sim {

struct DriftSpec {
  std::string name;
  std::vector<Point2> centreline;  // >= 2 points
  std::vector<double> floor_z_m;   // floor elevation per centreline point (empty: all 0)
  double width_m = 4.0;            // Bruceton entries are ~4-6 m wide
  double height_m = 2.2;           // roof above the floor
};

struct RoomAndPillarSpec {
  std::string name;
  Point2 origin;                // lower-left corner of the section
  int pillar_columns = 3;
  int pillar_rows = 2;
  double pillar_x_m = 8.0;      // pillar size along x
  double pillar_y_m = 8.0;      // pillar size along y
  double entry_m = 5.0;         // width of the entries and cross-cuts between pillars
  double floor_z_m = 0.0;
  double height_m = 2.2;
};

class WorldBuilder {
 public:
  explicit WorldBuilder(std::string source) : source_(std::move(source)) {}

  void AddDrift(const DriftSpec& drift);
  void AddRoomAndPillar(const RoomAndPillarSpec& section);
  // A stopping closing the drift at `point`, across the direction `along_rad`: its ends
  // are found on the walls at Finish().
  void AddStopping(const Point2& point, double along_rad);
  // A raised floor (a step up onto a ledge) over a convex CCW polygon.
  void AddStep(const std::vector<Point2>& polygon, double floor_z_m);
  void AddLowCeiling(const std::vector<Point2>& polygon, double ceiling_z_m);
  // Standing water or mud: a floor at surface_z_m with the given material.
  void AddWater(const std::vector<Point2>& polygon, double surface_z_m, Material material);
  // A beam from a to b (3-D) with a radius: draped diagonally from floor to roof.
  void AddBeam(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m);
  // A roof fall: a half-ellipsoid mound standing on floor_z_m.
  void AddRubble(const Point2& center, double floor_z_m, double length_m, double width_m, double height_m,
                 double yaw_rad);
  // Two rails along a polyline: height above floor_z_m, gauge between rail centres.
  void AddRails(const std::vector<Point2>& polyline, double floor_z_m, double gauge_m = 0.9,
                double height_m = 0.1, double rail_width_m = 0.07);
  void AddObstacle(Obstacle obstacle) { geometry_.obstacles.push_back(std::move(obstacle)); }
  void SetStart(const Pose2& start) { geometry_.start = start; }

  // The geometry, ready for World::Build.
  WorldGeometry Finish();

 private:
  struct Piece {
    std::vector<Point2> polygon;  // convex, CCW
    std::vector<bool> edge_is_wall;
  };
  struct Stopping {
    Point2 point;
    double along_rad;
  };

  void AddPiece(std::vector<Point2> polygon, std::vector<bool> edge_is_wall, Plane floor, double height_m,
                const std::string& name);

  std::string source_;
  WorldGeometry geometry_;
  std::vector<Piece> pieces_;
  std::vector<WallSegment> extra_walls_;  // pillars: never clipped
  std::vector<Stopping> stoppings_;
};

// Overlay regions carry this ceiling (or floor) so the drift's own one wins the min (max).
constexpr double kOverlayFar_m = 1.0e4;

}  // namespace adit::sim
