#include "nav/cheapest_lane.h"

#include <cmath>
#include <vector>

namespace adit::nav {

bool LaneParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(reach_m >= 0.0 && reach_m <= 10.0)) return fail("lane.reach_m must be in [0, 10]");
  if (!(length_m >= 0.0 && length_m <= 10.0)) return fail("lane.length_m must be in [0, 10]");
  if (!(tie_ratio >= 0.0 && tie_ratio <= 10.0)) return fail("lane.tie_ratio must be in [0, 10]");
  return true;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// The heading bin nearest yaw_rad.
std::int64_t NearestHeading(double yaw_rad, std::int64_t headings) {
  const double bin_rad = 2.0 * kPi / static_cast<double>(headings);
  const std::int64_t k = static_cast<std::int64_t>(std::llround(yaw_rad / bin_rad)) % headings;
  return k < 0 ? k + headings : k;
}

// Step 1: the mean cost per metre along the lane `offset_m` across, over the along_cells
// cells up to the goal; a negative value when any of them is in collision or off the map.
double LanePrice(const plan::CSpace& cs, const plan::AStarParams& astar, const Point2& goal, double yaw_rad,
                 std::int64_t heading, double offset_m, int along_cells) {
  const double ax = std::cos(yaw_rad), ay = std::sin(yaw_rad);  // along the corridor
  const double px = -ay, py = ax;                                // to its left
  const plan::LatticeMove metre{0, 0, 0, 1.0};
  double sum = 0.0;
  for (int j = -along_cells; j <= 0; ++j) {
    const double s_m = j * cs.cell_m;
    const double x_m = goal.x_m + s_m * ax + offset_m * px, y_m = goal.y_m + s_m * ay + offset_m * py;
    const int ix = static_cast<int>(std::floor((x_m - cs.origin_x_m) / cs.cell_m));
    const int iy = static_cast<int>(std::floor((y_m - cs.origin_y_m) / cs.cell_m));
    if (!cs.Contains(ix, iy) || cs.At(heading, ix, iy) == plan::kInfinite) return -1.0;
    sum += plan::MoveCost(cs, astar, metre, heading, ix, iy);
  }
  return sum / static_cast<double>(along_cells + 1);
}

}  // namespace

Point2 CheapestLane(const plan::CSpace& cs, const plan::AStarParams& astar, const Point2& goal,
                    const Point2& vehicle, double corridor_yaw_rad, const LaneParams& params) {
  const int lanes_each_side = static_cast<int>(std::floor(params.reach_m / cs.cell_m + 1e-9));
  if (lanes_each_side <= 0 || cs.headings <= 0) return goal;
  const int along_cells = static_cast<int>(std::floor(params.length_m / cs.cell_m + 1e-9));
  const std::int64_t heading = NearestHeading(corridor_yaw_rad, cs.headings);
  std::vector<double> price;
  double cheapest = -1.0;
  for (int i = -lanes_each_side; i <= lanes_each_side; ++i) {
    price.push_back(LanePrice(cs, astar, goal, corridor_yaw_rad, heading, i * cs.cell_m, along_cells));
    if (price.back() >= 0.0 && (cheapest < 0.0 || price.back() < cheapest)) cheapest = price.back();
  }
  if (cheapest < 0.0) return goal;
  // Step 2: runs of equally cheap lanes; keep the one nearest the vehicle's lane (first on
  // a tie). Distances in metres across the corridor from the goal, left positive.
  const double vehicle_offset_m = -(vehicle.x_m - goal.x_m) * std::sin(corridor_yaw_rad) +
                                  (vehicle.y_m - goal.y_m) * std::cos(corridor_yaw_rad);
  auto cheap = [&](int i) { return price[i + lanes_each_side] >= 0.0 && price[i + lanes_each_side] <= cheapest * (1.0 + params.tie_ratio); };
  int best_first = 0, best_last = 0;
  double best_distance_m = -1.0;
  for (int i = -lanes_each_side; i <= lanes_each_side; ++i) {
    if (!cheap(i) || (i > -lanes_each_side && cheap(i - 1))) continue;  // not a run's first lane
    int last = i;
    while (last + 1 <= lanes_each_side && cheap(last + 1)) ++last;
    const double first_m = i * cs.cell_m, last_m = last * cs.cell_m;
    const double distance_m = vehicle_offset_m < first_m ? first_m - vehicle_offset_m
                              : vehicle_offset_m > last_m ? vehicle_offset_m - last_m
                                                          : 0.0;
    if (best_distance_m < 0.0 || distance_m < best_distance_m) {
      best_first = i;
      best_last = last;
      best_distance_m = distance_m;
    }
  }
  const double offset_m = 0.5 * (best_first + best_last) * cs.cell_m;
  return Point2{goal.x_m - offset_m * std::sin(corridor_yaw_rad), goal.y_m + offset_m * std::cos(corridor_yaw_rad)};
}

}  // namespace adit::nav
