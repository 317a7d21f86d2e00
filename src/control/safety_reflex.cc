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

  for (const Point2& p : points_base) {
    const double ahead_m = direction * p.x_m - half_length_m;  // step 1
    const bool inside = ahead_m >= 0.0 && ahead_m <= result.envelope_length_m &&
                        std::abs(p.y_m) <= half_width_m;    // step 3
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
