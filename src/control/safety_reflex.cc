#include "control/safety_reflex.h"

#include <cmath>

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

struct ArcCoordinates {
  double along_m = 0.0;   // arc length from the base origin, + on the side of the base's x
  double across_m = 0.0;  // distance off the arc, + to the left
};

// Step 3's frame: p along and across the circle of curvature k through the base origin,
// tangent to its x axis (centre (0, 1/k)). Curvature is geometric, so the circle is the
// same driving either way.
ArcCoordinates OnArc(const Point2& p, double k) {
  if (std::abs(k) < 1e-6) return ArcCoordinates{p.x_m, p.y_m};  // within 0.1 mm over 10 m
  const double r = 1.0 / k;
  const double dx = p.x_m, dy = p.y_m - r;
  const double start_rad = k > 0.0 ? -0.5 * M_PI : 0.5 * M_PI;  // the origin seen from the centre
  double turn_rad = std::atan2(dy, dx) - start_rad;
  turn_rad = std::atan2(std::sin(turn_rad), std::cos(turn_rad));
  ArcCoordinates a;
  a.along_m = (k > 0.0 ? turn_rad : -turn_rad) * std::abs(r);
  a.across_m = (k > 0.0 ? 1.0 : -1.0) * (std::abs(r) - std::hypot(dx, dy));
  return a;
}

}  // namespace

ReflexResult ApplySafetyReflex(const Command& desired, const std::vector<Point2>& points_base,
                               const VehicleParams& vehicle, const ReflexParams& params) {
  ReflexResult result;
  result.command = desired;
  // NaN speed is not "moving" here; ClampToVehicle has already turned it into a stop.
  if (desired.stop || !(desired.speed_mps > 0.0 || desired.speed_mps < 0.0)) return result;

  const double direction = desired.speed_mps > 0.0 ? 1.0 : -1.0;
  const double half_length_m = 0.5 * vehicle.length_m;
  const double half_width_m = 0.5 * vehicle.width_m + params.side_margin_m;
  result.envelope_length_m = StoppingLength(desired.speed_mps, vehicle, params);

  const double k = std::isfinite(desired.curvature_inv_m) ? desired.curvature_inv_m : 0.0;
  for (const Point2& p : points_base) {
    const ArcCoordinates a = OnArc(p, k);
    const double ahead_m = direction * a.along_m - half_length_m;  // step 1
    const bool inside = ahead_m >= 0.0 && ahead_m <= result.envelope_length_m &&
                        std::abs(a.across_m) <= half_width_m;  // step 3
    if (inside && (!result.fired || ahead_m < result.gap_m)) {
      result.fired = true;
      result.gap_m = ahead_m;
      result.nearest_point_base = p;
    }
  }
  if (result.fired) {
    result.command.speed_mps = 0.0;
    result.command.stop = true;
    result.reason = "return " + Fixed2(result.gap_m) + " m ahead of the " +
                    (direction > 0.0 ? "front" : "rear") + " (y " +
                    Fixed2(result.nearest_point_base.y_m) + " m), inside the " +
                    Fixed2(result.envelope_length_m) + " m stopping envelope at " +
                    Fixed2(desired.speed_mps) + " m/s";
  }
  return result;
}

}  // namespace adit
