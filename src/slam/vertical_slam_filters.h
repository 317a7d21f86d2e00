// The two lasers clean each other's scans (CMU-CS-02-185, Thrun et al., "A system for
// volumetric robotic mapping of abandoned mines": "horizontal data removes artifacts from the
// vertical scans and vice versa"). Pure functions of one scan of each laser.
//
// Frames. The vertical laser's plane is the base x-z plane (its mount rolled 90 degrees, as
// sim::DefaultMount(kLaserVertical)); its returns are plane points (u, w) = (base x, base z):
// u forward, w up. The horizontal laser's plane is level in the base frame at height
// h = its mount z.
//
// Wall-grazing filter (horizontal -> vertical), FindWallCrossing + DropBeyond:
//   1. Walk the horizontal returns in beam order; where two neighbours lie on either side
//      of the vertical plane's trace (base y = the vertical laser's y), ahead of the
//      vehicle and closer than max(crossing_gap_m_max, crossing_gap_ratio x range) apart
//      (grazing returns on one wall are metres apart), the wall crosses the plane there.
//   2. The nearest such crossing is the wall the vertical plane meets; its direction is the
//      principal axis of the horizontal returns within wall_fit_radius_m of the crossing.
//   3. If the wall meets the plane at less than wall_incidence_rad_min it is grazed: its
//      crossing slides by (lateral motion) / tan(incidence), so a vertical scan matcher would
//      read a "face" that moves with every sideways motion or turn as forward motion. The
//      vertical returns from it on (u >= crossing - wall_margin_m) are dropped. A face the
//      plane meets square on (a dead end, a stopping) stays: it fixes the forward distance.
//
// Floor-hit filter (vertical -> horizontal), FindPlaneCut + FilterHorizontalScan:
//   1. Walk the vertical returns in beam order; where two neighbours lie on either side of
//      the horizontal laser's height h, and the surface between them is shallow (slope
//      below surface_slope_max: floor or roof, not a wall face), the floor or the roof
//      crosses the horizontal plane at that u. (b) Where the last chord of a floor rises
//      towards h (of a roof falls towards it) and the next beam has already left that
//      surface -- pitched nose up, the beam after the last floor return meets the roof --
//      the crossing is the chord extended to h, at most extrapolate_m_max on.
//   2. The nearest such u ahead is the cut: beyond it the horizontal plane runs inside the
//      rock, so its returns there are floor or roof seen edge-on (the vehicle pitched at a
//      grade change), which 2-D matching would read as a wall across the drift.
//   3. Horizontal beams whose return lies at base x >= cut - floor_margin_m are set to 0
//      ("no valid return", base/frame.h), so any 2-D consumer (Slam2d) takes the scan as is.
//      Assumes the floor is level across the drift, as a grade is.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "base/frame.h"
#include "slam/point_cloud2.h"

namespace adit::slam {

struct VerticalFilterParams {
  bool wall_filter = true;                 // drop vertical returns from grazed walls
  double wall_incidence_rad_min = 1.05;    // ~60 deg: below, the crossing slides >= 0.58 x lateral motion
  double wall_margin_m = 0.3;              // drop this far before the crossing (noise, wall roughness)
  double crossing_gap_m_max = 1.0;         // neighbours farther apart straddle a gap, not a wall...
  double crossing_gap_ratio = 0.5;         // ... unless within this fraction of their range (grazing)
  double across_gap_ratio = 0.05;          // a chord across the plane longer than this x range (and 1 m): a gap
  double extrapolate_wall_ratio = 4.0;     // a side wall extended to the trace at most to this x its last return
  double wall_fit_radius_m = 1.5;          // horizontal returns fitting the wall's direction
  bool floor_filter = true;                // drop horizontal returns that hit floor or roof
  double surface_slope_max = 0.5;          // |dw/du| of floor or roof (27 deg); steeper is a face
  double surface_gap_m_max = 10.0;         // neighbours farther apart straddle a gap (far floor: ~10 m)
  double extrapolate_m_max = 40.0;         // a surface heading for the plane, extended at most this far
  double extrapolate_chord_m_min = 2.0;    // from a chord this long at least (1 cm noise: slope < 1 %)
  double floor_margin_m = 0.5;             // drop horizontal returns this far before the cut

  template <class V>
  void VisitFields(V& v) {
    v.Field("wall_filter", wall_filter, "", "drop vertical returns from walls the plane grazes");
    v.Field("wall_incidence_rad_min", wall_incidence_rad_min, "rad", "a wall meeting the plane at less is grazed");
    v.Field("wall_margin_m", wall_margin_m, "m", "vertical returns dropped this far before the wall");
    v.Field("crossing_gap_m_max", crossing_gap_m_max, "m", "horizontal neighbours farther apart straddle a gap");
    v.Field("crossing_gap_ratio", crossing_gap_ratio, "", "... unless closer than this fraction of their range");
    v.Field("across_gap_ratio", across_gap_ratio, "", "a chord across the plane longer than this x range: a gap");
    v.Field("extrapolate_wall_ratio", extrapolate_wall_ratio, "", "farthest wall extension, x the last return's x");
    v.Field("wall_fit_radius_m", wall_fit_radius_m, "m", "returns fitting the grazed wall's direction");
    v.Field("floor_filter", floor_filter, "", "drop horizontal returns that hit floor or roof");
    v.Field("surface_slope_max", surface_slope_max, "", "steepest floor or roof; steeper is a face");
    v.Field("surface_gap_m_max", surface_gap_m_max, "m", "vertical neighbours farther apart straddle a gap");
    v.Field("extrapolate_m_max", extrapolate_m_max, "m", "farthest a floor or roof chord is extended to the plane");
    v.Field("extrapolate_chord_m_min", extrapolate_chord_m_min, "m", "shortest chord that is extended");
    v.Field("floor_margin_m", floor_margin_m, "m", "horizontal returns dropped this far before the cut");
  }
  bool IsValid(std::string* why) const;
};

constexpr double kNoCut_m = std::numeric_limits<double>::infinity();

// The real returns (0 < range < range_max, finite) of a vertical-laser scan as plane points
// (u, w) in beam order. Fails (false, *why set) if the scan plane is not the base x-z plane.
bool VerticalScanToPlane(const LaserScan& scan, const MountPose& T_base_sensor, PointCloud2* plane_points,
                         std::string* why);

// Whether the mount puts the scan plane level in the base frame (the horizontal laser).
bool IsLevelMount(const MountPose& T_base_sensor, std::string* why);

struct WallCrossing {
  bool found = false;
  double forward_m = kNoCut_m;   // u of the nearest wall crossing the vertical plane
  double incidence_rad = 0.0;    // angle between that wall and the plane, in [0, pi/2]
  bool grazed = false;           // incidence below wall_incidence_rad_min
};

// Steps 1-3 of the wall-grazing filter; `horizontal_base` is a horizontal scan's returns in
// the base frame in beam order (ScanToPointCloud), `plane_y_m` the vertical laser's base y.
WallCrossing FindWallCrossing(const PointCloud2& horizontal_base, double plane_y_m,
                              const VerticalFilterParams& params);

// `plane_points` without the returns at u >= cut_m; returns how many were dropped.
int DropBeyond(double cut_m, PointCloud2* plane_points);

// Step 1-2 of the floor-hit filter: the nearest u ahead where floor or roof crosses the
// height `plane_height_m`, or kNoCut_m.
double FindPlaneCut(const PointCloud2& plane_points, double plane_height_m, const VerticalFilterParams& params);

struct HorizontalFilterResult {
  LaserScan scan;        // the input with dropped beams set to 0 ("no valid return")
  int dropped = 0;       // beams dropped as floor or roof hits
  double cut_m = kNoCut_m;
  std::string not_applied;  // empty when the filter ran; else why the scan is unchanged
};

// Step 3: drops the beams of `scan` whose return lies at base x >= cut_m - floor_margin_m.
HorizontalFilterResult FilterHorizontalScan(const LaserScan& scan, const MountPose& T_base_sensor, double cut_m,
                                            const VerticalFilterParams& params);

}  // namespace adit::slam
