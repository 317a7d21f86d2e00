// The direction of the corridor the vehicle is in, from a least-squares line through its
// recent positions (the Groundhog navigator's linear estimator): the goal of each plan is
// set ahead along it, so after swerving round an obstacle the vehicle keeps to the corridor
// instead of turning into the cross-cut it happens to face.
//   1. Take the positions within window_m of path length back from the newest.
//   2. If they span less than span_m_min (just started, or standing), there is no estimate:
//      the caller uses the vehicle's heading.
//   3. Fit the total-least-squares line: the principal axis of the positions' 2 x 2
//      covariance (the eigenvector of the larger eigenvalue). A least-squares fit of y on x
//      would fail on a corridor along y; the principal axis does not care about the frame.
//   4. Orient it along the motion: the sign that makes it agree with newest - oldest.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/pose2.h"

namespace adit::nav {

struct CorridorParams {
  double window_m = 10.0;   // two scan intervals: long enough to average out a swerve
  double span_m_min = 2.0;  // one vehicle length

  template <class V>
  void VisitFields(V& v) {
    v.Field("window_m", window_m, "m", "path length of recent positions the corridor line is fitted to");
    v.Field("span_m_min", span_m_min, "m", "positions spanning less than this give no estimate");
  }
  bool IsValid(std::string* why) const;
};

// Steps 1-4 over positions oldest first; yaw of the corridor in their frame, or nullopt.
std::optional<double> EstimateCorridorYaw(const std::vector<Point2>& positions, const CorridorParams& params);

}  // namespace adit::nav
