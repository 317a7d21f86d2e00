// Homing: the retract's last stretch measured by the route's length and against what the
// start looked like.
//
// Why: the route back ends where the pose says the start is, and odometry drifts. Over 100
// seeds, 4 mathies runs drove 306 m in and exited more than 5 m inside the mine (seed 98:
// 10.4 m; session 6's certify). Wall centring holds the vehicle in the drift, but the
// heading's drift turns odometry's whole way out: seed 98 ended with odometry 41 m to the
// side of the start, and the route follower's "start passed" test, a projection on that
// turned heading, fired 10 m early. Two things odometry's heading cannot spoil tell where
// the vehicle is instead:
//   1. Reference: the first front scan and the first rear scan that arrive while the
//      odometer reads less than kStillM, as points in the pose frame through the pose of
//      that step -- the start's own frame, as breadcrumbs[0] is.
//   2. The route's length. At the retract's start the route (breadcrumbs, pose frame) and its
//      length L are kept. How far the vehicle is from the start along it is L minus the
//      odometer's travel since: path length, which a heading's drift does not change
//      (odometry's distance noise is ~0.5 m over 600 m). The breadcrumbs near the start were
//      laid before odometry had drifted, so the route's point at that distance, heading
//      along the route (the vehicle reverses without turning), is a pose in the start's frame.
//      Breadcrumbs ahead of the vehicle when the retract starts (it backed away from them)
//      are left out.
//   3. Hand-over: once that distance is below radius_m, if the pose is more than
//      handover_m or handover_yaw_rad from the route's point, the route's point replaces
//      it: the correction T_start_odom = T_route * T_odom_base^-1 holds from then on, and
//      the core's pose is T_start_odom * T_odom_base (the route follower, the exit rule).
//      Odometry as good as that -- every short mission -- keeps its own pose.
//   4. Matches: from then on, at most once per every_m of travel, the current front and rear
//      scans are matched to the reference (slam/scan_matcher.h): a correlative search over
//      +-window_m and +-window_yaw_rad around the pose, then ICP.
//   5. A match is accepted when ICP converged, no direction is degenerate and at least
//      inlier_fraction_min of the scan's points fit. In a straight drift the side walls fix
//      nothing along it; the face behind the start, or a cross-cut, does -- so a match is
//      accepted only near enough to see one well. An accepted match that moves the pose by
//      more than handover_m or handover_yaw_rad replaces the correction; a smaller one
//      only confirms it (the breadcrumbs themselves are odometry's, good to about that).
// Cost: nothing until the retract's last radius_m; then one match per every_m
// (docs/benchmarks.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/pose2.h"
#include "base/step_output.h"
#include "control/route_follower.h"
#include "slam/point_cloud2.h"

namespace adit {

struct HomingParams {
  bool enabled = true;
  double radius_m = 25.0;           // this near the start along the route: hand over, match
  double every_m = 1.0;             // odometer travel between two matches
  double handover_m = 1.0;          // the pose this far from the route's point is replaced
  double handover_yaw_rad = 0.1;    // ...or this far in heading
  double window_m = 3.0;            // +- this in x and y around the pose (route: ~1 m off)
  double window_yaw_rad = 0.15;     // +- this in yaw (~9 degrees)
  double inlier_fraction_min = 0.6; // the scan's points within 0.1 m of the reference

  template <class V>
  void VisitFields(V& v) {
    v.Field("enabled", enabled, "", "near the start, take the pose from the route's length and the start's scans");
    v.Field("radius_m", radius_m, "m", "hand over and match once this near the start along the route");
    v.Field("every_m", every_m, "m", "odometer travel between two matches");
    v.Field("handover_m", handover_m, "m", "a pose this far from the route's point (or a match) is replaced");
    v.Field("handover_yaw_rad", handover_yaw_rad, "rad", "...or this far in heading");
    v.Field("window_m", window_m, "m", "half-width of the searched x-y window of a match");
    v.Field("window_yaw_rad", window_yaw_rad, "rad", "half-width of the searched yaw window of a match");
    v.Field("inlier_fraction_min", inlier_fraction_min, "", "fewest fitting points for an accepted match");
  }
  bool IsValid(std::string* why) const;
};

class StartHoming {
 public:
  // Below this odometer reading the vehicle is still at the start (step 1).
  static constexpr double kStillM = 0.05;

  explicit StartHoming(const HomingParams& params) : params_(params) {}

  // Whether step 1 still wants a scan of this laser (the caller converts it only then).
  bool WantsStart(bool rear) const { return !(rear ? have_rear_ : have_front_); }
  // Step 1, for every scan (front or rear) of a step with a pose; keeps the first of each.
  void ObserveStart(const PointCloud2& scan_base, bool rear, const Pose2& T_odom_base, double odometer_m);

  // Step 2, when the retract begins: the route so far, ending at the pose then, and the
  // odometer then.
  void BeginRetract(const Route& route, const Pose2& T_odom_base, double odometer_m);

  // Whether steps 3-5 are due now: a route exists, the vehicle is within radius_m of the
  // start and every_m has passed since the last time.
  bool Due(const Pose2& T_odom_base, double odometer_m) const;

  // Steps 3-5 with the current scans in the base frame (either may be empty); the events
  // to report (the hand-over, an accepted match, the first unaccepted one).
  std::vector<Event> Update(const PointCloud2& front_base, const PointCloud2& rear_base, const Pose2& T_odom_base,
                            double odometer_m);

  // T_start_odom * T_odom_base after a hand-over or a match; until then T_odom_base itself,
  // bit for bit (composing with the identity would round the yaw's wrap).
  Pose2 Correct(const Pose2& T_odom_base) const { return corrected_ ? T_start_odom_ * T_odom_base : T_odom_base; }

  // Step 2's pose: the route's point (odometer_m - the odometer at the retract's start) back
  // from its end, heading along the route; the corrected pose without a route.
  Pose2 RoutePose(const Pose2& T_odom_base, double odometer_m) const;
  // How far from the start: along the route before a hand-over or match, else straight.
  double FromStartM(const Pose2& T_odom_base, double odometer_m) const;
  bool corrected() const { return corrected_; }

 private:
  double AlongRouteM(double odometer_m) const;  // step 2's distance from the start, >= 0
  Point2 RoutePoint(double along_m) const;  // arc length from breadcrumbs[0], clamped
  std::optional<Event> Match(const PointCloud2& front_base, const PointCloud2& rear_base, const Pose2& T_odom_base);
  bool Exceeds(const Pose2& delta) const;

  HomingParams params_;
  PointCloud2 reference_;  // step 1: the start's points, pose frame
  bool have_front_ = false;
  bool have_rear_ = false;
  Pose2 start_;            // the pose of the first reference scan
  std::vector<Point2> route_;          // step 2: the breadcrumbs at the retract's start
  std::vector<double> route_along_m_;  // arc length from breadcrumbs[0] to each
  double retract_odometer_m_ = 0.0;
  std::optional<double> last_odometer_m_;  // of the last Update
  bool handed_over_ = false;   // step 3 ran (replaced or not)
  bool corrected_ = false;     // a hand-over or a match has set T_start_odom_
  bool matched_ = false;       // a match was accepted
  int unaccepted_ = 0;         // matches not accepted since the last accepted one
  Pose2 T_start_odom_;
};

}  // namespace adit
