// Where the vehicle is across the drift it stands in, from the side walls the horizontal
// laser sees beside its front: used by the retract to stay centred while it reverses along
// breadcrumbs that odometry drift has shifted (Mathies: 1.3 m of lateral drift in 176 m,
// enough to meet a wall on the way back).
//   1. Side points: real returns in the base frame with along_m_min <= x <= along_m_max and
//      side_m_min <= |y| <= side_m_max -- the wall beside the front bumper, left and right.
//   2. Per side, a least-squares line y = a + b x; it counts when it has points_min points,
//      an RMS residual <= residual_m_max (a cross-cut or a pillar gap breaks the line) and
//      |b| <= slope_max.
//   3. With both lines: the centre line is their mean; offset_m = -(a_l + a_r) / 2 is the
//      vehicle's distance left of it, corridor_yaw_rad = atan((b_l + b_r) / 2) its direction
//      in the base frame, width_m = a_l - a_r.
//      With one line only (a cross-cut or a gap on the other side) and the width of the last
//      two-sided measurement given: the centre is that half-width in from the one wall.
//      Without it, the breadcrumbs -- drifted with the odometry -- would steer the vehicle
//      into the corner where the missing wall resumes (Mathies, the cross-cut at 200 m).
//   4. Reversing along a line parallel to the centre line, target_offset_m left of it (the
//      offset recorded at that breadcrumb on the way in, control/route_follower.h; 0 when
//      none was): curvature = -kp * (offset - target) - kd * corridor_yaw (path_follower's
//      law, backwards). Left of the line gives a negative curvature, which backwards turns
//      the rear to the right.
//   5. Forwards, in explore, only between two walls closer than narrow_width_m_max: the same
//      law driving forwards onto the centre line. The plan's map is 0.1 m cells in the
//      odometry frame of the last sweep; in a 1.5 m passage a 1.2 m vehicle has 0.15 m a
//      side, and a few hundredths of a radian of odometry heading drift since the sweep put
//      it on a wall (narrow_passage seeds 2-5). The walls seen now are exact.
//   6. A narrow passage beside or ahead (MeasureNarrowPassage), for explore when step 5
//      sees none: the same two lines, fitted to the returns narrow_m_min .. narrow_m_max
//      ahead and within narrow_side_m_max to the side -- per side only the innermost return
//      of each narrow_bin_m slice along x (the face beside a mouth, seen square-on, has more
//      returns than the passage's wall seen grazing, and lies outside it), then without
//      those farther than narrow_trim_m from a first fit; at least narrow_points_min on each
//      side, the two lines parallel within narrow_parallel_max. Step 5's window sees the wide
//      drift's walls, or those mixed with the passage's (no line), both before the mouth and
//      near the exit; meanwhile the lattice path arrived a cell off the axis and a bin askew
//      (narrow_passage: 18 of 46 seeds blocked at the mouth, 0.09 m right of the axis heading
//      0.07 rad into the wall), and at the exit turned toward the wide drift's lane with the
//      vehicle still inside (seed 89). The passage's own walls give its axis to a centimetre.
//      They steer only where the path goes through the passage (PathEntersPassage).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/frame.h"
#include "base/pose2.h"

namespace adit {

struct WallCentringParams {
  bool enabled = true;
  double along_m_min = 0.5;     // step 1: from the middle of the vehicle ...
  double along_m_max = 4.0;     // ... to 3 m past the front bumper
  double side_m_min = 0.3;      // inside the vehicle's half-width nothing is a side wall
  double side_m_max = 4.0;      // a drift up to 8 m wide
  std::int64_t points_min = 10; // step 2
  double residual_m_max = 0.1;  // step 2: rough rib, not a cross-cut
  double slope_max = 0.5;       // step 2: within 27 deg of the vehicle's axis
  double kp_per_m2 = 1.0;       // step 4 (critically damped, as nav/path_follower.h)
  double kd_per_m = 2.0;
  double narrow_width_m_max = 1.8;  // step 5: the vehicle (1.2 m) + 0.3 m a side
  double narrow_m_min = 0.5;           // step 6: as step 1, from the middle of the vehicle ...
  double narrow_m_max = 6.0;           // ... to 5 m past the bumper: the PD law needs ~3 m to line up
  double narrow_side_m_max = 1.2;      // a passage up to narrow_width_m_max wide, 0.3 m off centre
  double narrow_bin_m = 0.1;           // the innermost return per slice this long (a face: one or two)
  std::int64_t narrow_points_min = 6;  // a wall 0.6 m aside, 2-5 m ahead, gets ~8 returns at 1 deg
  double narrow_trim_m = 0.08;         // points this far from the first fit are not the wall
  double narrow_parallel_max = 0.1;    // |slope_l - slope_r|: two walls of one passage

  template <class V>
  void VisitFields(V& v) {
    v.Field("enabled", enabled, "", "retract: steer to the centre between the side walls when both are seen");
    v.Field("along_m_min", along_m_min, "m", "side points from this far forward of the centre");
    v.Field("along_m_max", along_m_max, "m", "side points up to this far forward of the centre");
    v.Field("side_m_min", side_m_min, "m", "side points at least this far to the side");
    v.Field("side_m_max", side_m_max, "m", "side points at most this far to the side");
    v.Field("points_min", points_min, "", "points a wall line needs");
    v.Field("residual_m_max", residual_m_max, "m", "largest RMS residual of a wall line");
    v.Field("slope_max", slope_max, "", "largest |slope| of a wall line in the base frame");
    v.Field("kp_per_m2", kp_per_m2, "1/m^2", "curvature per metre off the centre line");
    v.Field("kd_per_m", kd_per_m, "1/m", "curvature per radian of the corridor's direction");
    v.Field("narrow_width_m_max", narrow_width_m_max, "m", "explore: between two walls narrower than this, steer by them");
    v.Field("narrow_m_min", narrow_m_min, "m", "narrow passage ahead: wall points from this far forward of the centre");
    v.Field("narrow_m_max", narrow_m_max, "m", "narrow passage ahead: wall points up to this far forward of the centre");
    v.Field("narrow_side_m_max", narrow_side_m_max, "m", "narrow passage ahead: wall points at most this far to the side");
    v.Field("narrow_bin_m", narrow_bin_m, "m", "narrow passage ahead: the innermost wall point per slice this long");
    v.Field("narrow_points_min", narrow_points_min, "", "narrow passage ahead: slices a wall line needs");
    v.Field("narrow_trim_m", narrow_trim_m, "m", "narrow passage ahead: points farther from the first fit are dropped");
    v.Field("narrow_parallel_max", narrow_parallel_max, "", "narrow passage ahead: largest slope difference of its two walls");
  }
  bool IsValid(std::string* why) const;
};

struct WallCentring {
  double offset_m = 0.0;          // the vehicle left of the centre line
  double corridor_yaw_rad = 0.0;  // the centre line's direction in the base frame
  double width_m = 0.0;
  bool one_sided = false;  // from one wall and the width hint
  // Step 6: the stretch along the base's x over which both walls were measured.
  double along_from_m = 0.0;
  double along_to_m = 0.0;
};

// Steps 1-3, or nullopt when no side has a good line (or only one and no width_hint_m).
std::optional<WallCentring> MeasureWallCentring(const LaserScan& scan, const MountPose& T_base_sensor,
                                                const WallCentringParams& params,
                                                std::optional<double> width_hint_m = std::nullopt);

// Step 6: the centre line of a passage narrower than narrow_width_m_max (and at least
// `vehicle_width_m` wide), from its walls beside and ahead; nullopt when there is none.
std::optional<WallCentring> MeasureNarrowPassage(const LaserScan& scan, const MountPose& T_base_sensor,
                                                 const WallCentringParams& params, double vehicle_width_m);

// Step 6's other half: whether `path_odom` goes through that passage -- its points over the
// stretch where both walls were measured (at least one) all within half the passage's width
// of the centre line. A narrow opening straight ahead that the plan turns away from (a
// cross-cut, a gap between pillars) is not the way, and its walls must not steer.
bool PathEntersPassage(const std::vector<Point2>& path_odom, const Pose2& T_odom_base, const WallCentring& passage);

// Step 4: the curvature that reverses the vehicle onto the line target_offset_m left of the
// centre line.
double ReverseCentringCurvature(const WallCentring& centring, const WallCentringParams& params,
                                double target_offset_m = 0.0);

// Step 5: the curvature that drives the vehicle forwards onto the centre line.
double ForwardCentringCurvature(const WallCentring& centring, const WallCentringParams& params);

}  // namespace adit
