#include "control/safety_reflex.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/reason_text.h"

namespace adit {

bool ReflexParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(side_margin_m >= 0 && side_margin_m <= 5)) return fail("reflex.side_margin_m must be in [0, 5]");
  if (!(front_margin_m >= 0 && front_margin_m <= 10)) return fail("reflex.front_margin_m must be in [0, 10]");
  return true;
}

double StoppingLength(double speed_mps, const VehicleParams& vehicle, const ReflexParams& params) {
  const double v = std::abs(speed_mps);
  return v * vehicle.latency_s + v * v / (2.0 * vehicle.decel_mps2) + params.front_margin_m;
}

namespace {

// The base pose after driving signed arc length s_m on curvature k_inv_m (step 2).
Pose2 PoseOnArc(double s_m, double k_inv_m) {
  const double turn_rad = k_inv_m * s_m;
  if (std::abs(turn_rad) < 1e-9) return Pose2{s_m, 0.5 * k_inv_m * s_m * s_m, turn_rad};
  return Pose2{std::sin(turn_rad) / k_inv_m, (1.0 - std::cos(turn_rad)) / k_inv_m, turn_rad};
}

// A body pose of step 2 with its heading's cosine and sine, computed once per pose rather
// than once per return (they were 40 % of a closed-loop run's CPU).
struct BodyPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double c = 1.0;  // cos(yaw)
  double s = 0.0;  // sin(yaw)
  static BodyPose Of(const Pose2& pose) { return {pose.x_m, pose.y_m, std::cos(pose.yaw_rad), std::sin(pose.yaw_rad)}; }
};

// Distance from p to the body rectangle at `pose` (step 3): > 0 outside, <= 0 on or inside.
// With `bound_m`: when the distance is certainly >= bound_m, returns a value >= bound_m
// without the square root (hypot(a, b) >= max(a, b) for a, b >= 0, also when rounded), so
// a caller that only compares with bound_m sees the same answer, and hypot -- 28 % of a
// run's CPU -- runs only for returns near the body.
double ClearanceFromBody(const Point2& p, const BodyPose& pose, double half_length_m, double half_width_m,
                         double bound_m = std::numeric_limits<double>::infinity()) {
  const double dx = p.x_m - pose.x_m, dy = p.y_m - pose.y_m;
  const double along_m = std::abs(pose.c * dx + pose.s * dy) - half_length_m;
  const double across_m = std::abs(-pose.s * dx + pose.c * dy) - half_width_m;
  if (along_m <= 0.0 && across_m <= 0.0) return std::max(along_m, across_m);
  const double outside_along_m = std::max(along_m, 0.0), outside_across_m = std::max(across_m, 0.0);
  if (std::max(outside_along_m, outside_across_m) >= bound_m) return std::max(outside_along_m, outside_across_m);
  return std::hypot(outside_along_m, outside_across_m);
}

}  // namespace

ReflexResult ApplySafetyReflex(const Command& desired, const std::vector<Point2>& points_base,
                               const VehicleParams& vehicle, const ReflexParams& params) {
  ReflexResult result;
  result.command = desired;
  // NaN speed is not "moving" here; ClampToVehicle has already turned it into a stop.
  if (desired.stop || !(desired.speed_mps > 0.0 || desired.speed_mps < 0.0)) return result;

  const double direction = desired.speed_mps > 0.0 ? 1.0 : -1.0;
  const double k_inv_m = std::isfinite(desired.curvature_inv_m) ? desired.curvature_inv_m : 0.0;
  const double half_length_m = 0.5 * vehicle.length_m;
  const double half_width_m = 0.5 * vehicle.width_m;
  result.envelope_length_m = StoppingLength(desired.speed_mps, vehicle, params);

  // Step 2's samples: at most kStepM apart, so a return cannot slip between two poses by
  // more than a few millimetres of clearance.
  constexpr double kStepM = 0.02;
  // Step 4's "closer than now": more than range noise's share of a return's wobble between
  // two samples, so a wall alongside at a constant distance never fires.
  constexpr double kApproachM = 0.005;
  const int samples = std::max(1, static_cast<int>(std::ceil(result.envelope_length_m / kStepM)));
  std::vector<BodyPose> poses;
  poses.reserve(static_cast<std::size_t>(samples));
  for (int i = 1; i <= samples; ++i) {
    poses.push_back(BodyPose::Of(PoseOnArc(direction * result.envelope_length_m * i / samples, k_inv_m)));
  }
  const BodyPose here = BodyPose::Of(Pose2{0.0, 0.0, 0.0});
  // Every body of step 2 lies within reach_m of the vehicle's centre now: its centre is at
  // most the farthest sample away, its corners half a diagonal from that. A return farther
  // than reach_m + side_margin_m (and a micrometre for round-off) cannot come within the
  // margin of any of them, so it is skipped before any arithmetic per sample -- most of a
  // scan's returns are walls and faces farther than that.
  double reach_m = std::hypot(half_length_m, half_width_m);
  double farthest_m = 0.0;
  for (const BodyPose& pose : poses) farthest_m = std::max(farthest_m, std::hypot(pose.x_m, pose.y_m));
  reach_m += farthest_m + params.side_margin_m + 1e-6;
  const double reach_sq_m2 = reach_m * reach_m;

  double first_contact_m = 0.0;  // arc length at which the fired return first intrudes
  for (const Point2& p : points_base) {
    if (p.x_m * p.x_m + p.y_m * p.y_m > reach_sq_m2) continue;
    const double now_m = ClearanceFromBody(p, here, half_length_m, half_width_m);
    // Step 4 compares then_m only with this bound (both conditions are "<"), so a value
    // known to be >= it is as good as the exact one.
    const double bound_m = std::min(params.side_margin_m, now_m - kApproachM);
    for (int i = 0; i < samples; ++i) {
      const double then_m = ClearanceFromBody(p, poses[static_cast<std::size_t>(i)], half_length_m, half_width_m, bound_m);
      // Step 4: closer than the margin, and closer than now (a wall alongside is not hit).
      if (!(then_m < params.side_margin_m && then_m < now_m - kApproachM)) continue;
      const double along_m = result.envelope_length_m * (i + 1) / samples;
      if (!result.fired || along_m < first_contact_m || (along_m == first_contact_m && now_m < result.gap_m)) {
        result.fired = true;
        first_contact_m = along_m;
        result.gap_m = now_m;
        result.nearest_point_base = p;
      }
      break;
    }
  }
  if (result.fired) {
    result.command.speed_mps = 0.0;
    result.command.stop = true;
    result.reason = "return " + Fixed2(result.gap_m) + " m from the body (x " + Fixed2(result.nearest_point_base.x_m) + ", y " + Fixed2(result.nearest_point_base.y_m) +
                    " m) comes within " + Fixed2(params.side_margin_m) + " m of it " +
                    (direction > 0.0 ? "driving" : "reversing") + " the " +
                    Fixed2(result.envelope_length_m) + " m stopping envelope at " + Fixed2(desired.speed_mps) +
                    " m/s, curvature " + Fixed2(k_inv_m) + " 1/m";
  }
  return result;
}

}  // namespace adit
