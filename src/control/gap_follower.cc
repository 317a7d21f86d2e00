#include "control/gap_follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/command_limits.h"
#include "base/reason_text.h"
#include "control/scan_points.h"

namespace adit {

bool GapFollowerParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(free_range_m > 0 && free_range_m <= 100)) return fail("gap_follower.free_range_m must be in (0, 100]");
  if (!(field_of_view_rad > 0 && field_of_view_rad <= 6.3)) return fail("gap_follower.field_of_view_rad must be in (0, 6.3]");
  if (!(clearance_m >= 0 && clearance_m <= 5)) return fail("gap_follower.clearance_m must be in [0, 5]");
  if (!(lookahead_m > 0 && lookahead_m <= 50)) return fail("gap_follower.lookahead_m must be in (0, 50]");
  if (!(cruise_speed_mps > 0 && cruise_speed_mps <= 5)) return fail("gap_follower.cruise_speed_mps must be in (0, 5]");
  if (!(turn_slowdown_m >= 0 && turn_slowdown_m <= 100)) return fail("gap_follower.turn_slowdown_m must be in [0, 100]");
  if (!(stop_range_m >= 0 && stop_range_m < slow_range_m && slow_range_m <= 100))
    return fail("gap_follower: 0 <= stop_range_m < slow_range_m <= 100 must hold");
  return true;
}

namespace {

bool IsFree(float range_m, float range_max_m, const GapFollowerParams& params) {
  if (range_m == 0.0f) return params.no_return_is_free;  // step 1
  if (!(range_m >= 0.0f)) return false;                   // NaN or negative: never open
  return range_m >= params.free_range_m || range_m >= range_max_m;
}

// Step 4: true when gap a beats gap b.
bool Better(const Gap& a, const Gap& b) {
  const int beams_a = a.last_beam - a.first_beam;
  const int beams_b = b.last_beam - b.first_beam;
  if (beams_a != beams_b) return beams_a > beams_b;
  // Mirror-image gaps differ by rounding of the beam angles only: within 1e-9 rad they tie.
  constexpr double kSameDirectionRad = 1e-9;
  if (std::abs(std::abs(a.centre_rad) - std::abs(b.centre_rad)) > kSameDirectionRad) {
    return std::abs(a.centre_rad) < std::abs(b.centre_rad);
  }
  return a.first_beam < b.first_beam;
}

// Step 6: distance from the front to the nearest real return in the vehicle's lane.
double NearestAhead(const LaserScan& scan, const MountPose& T_base_sensor,
                    const VehicleParams& vehicle, const GapFollowerParams& params) {
  double nearest_m = std::numeric_limits<double>::infinity();
  const double half_lane_m = 0.5 * vehicle.width_m + params.clearance_m;
  for (const Point2& p : ScanPointsInBase(scan, T_base_sensor)) {
    const double ahead_m = p.x_m - 0.5 * vehicle.length_m;
    if (ahead_m >= 0.0 && std::abs(p.y_m) <= half_lane_m) nearest_m = std::min(nearest_m, ahead_m);
  }
  return nearest_m;
}

}  // namespace

std::vector<Gap> FindGaps(const LaserScan& scan, const MountPose& T_base_sensor,
                          const VehicleParams& vehicle, const GapFollowerParams& params) {
  const double increment_rad = std::abs(scan.angle_increment_rad);
  const double half_chord = (vehicle.width_m + 2.0 * params.clearance_m) / (2.0 * params.free_range_m);
  const double width_rad_min = 2.0 * std::asin(std::min(1.0, half_chord));  // step 3
  std::vector<Gap> gaps;
  const int beams = static_cast<int>(scan.ranges_m.size());
  int first = -1;
  for (int i = 0; i <= beams; ++i) {
    const bool usable = i < beams && IsFree(scan.ranges_m[i], scan.range_max_m, params) &&
                        std::abs(BeamDirectionInBase(scan, i, T_base_sensor)) <=
                            0.5 * params.field_of_view_rad;  // step 2
    if (usable && first < 0) first = i;
    if (!usable && first >= 0) {
      Gap gap;
      gap.first_beam = first;
      gap.last_beam = i - 1;
      gap.width_rad = static_cast<double>(i - first) * increment_rad;
      // The centre beam direction; for an even count, the mean of the two middle beams.
      const double a = BeamDirectionInBase(scan, (first + i - 1) / 2, T_base_sensor);
      const double b = BeamDirectionInBase(scan, (first + i) / 2, T_base_sensor);
      gap.centre_rad = std::atan2(std::sin(a) + std::sin(b), std::cos(a) + std::cos(b));
      if (gap.width_rad >= width_rad_min) gaps.push_back(gap);
      first = -1;
    }
  }
  return gaps;
}

GapFollowResult FollowWidestGap(const LaserScan& scan, const MountPose& T_base_sensor,
                                const VehicleParams& vehicle, const GapFollowerParams& params) {
  GapFollowResult result;
  result.command = Command{};  // speed 0, stop
  result.nearest_ahead_m = NearestAhead(scan, T_base_sensor, vehicle, params);
  const std::vector<Gap> gaps = FindGaps(scan, T_base_sensor, vehicle, params);
  for (const Gap& gap : gaps) {
    if (!result.gap_found || Better(gap, result.gap)) result.gap = gap;
    result.gap_found = true;
  }
  if (!result.gap_found) {
    result.reason = "no free gap: no run of beams >= " + Fixed2(params.free_range_m) +
                    " m wide enough for the vehicle";
    return result;
  }
  // Step 5: the pure-pursuit arc through the goal point at lookahead_m.
  const double curvature_inv_m = 2.0 * std::sin(result.gap.centre_rad) / params.lookahead_m;
  result.command.curvature_inv_m = curvature_inv_m;
  const double clamped_k = std::min(std::abs(curvature_inv_m), vehicle.curvature_inv_m_max);
  if (result.nearest_ahead_m <= params.stop_range_m) {
    result.reason = "return " + Fixed2(result.nearest_ahead_m) + " m ahead <= " +
                    Fixed2(params.stop_range_m) + " m";
  } else {
    const double room = (result.nearest_ahead_m - params.stop_range_m) /
                        (params.slow_range_m - params.stop_range_m);
    result.command.speed_mps = params.cruise_speed_mps / (1.0 + params.turn_slowdown_m * clamped_k) *
                               std::min(1.0, room);  // step 6; room is +inf on an empty lane
    result.command.stop = false;
  }
  result.command = ClampToVehicle(result.command, vehicle);  // step 7
  return result;
}

}  // namespace adit
