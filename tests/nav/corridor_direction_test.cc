// The corridor line: principal axis of recent positions, oriented along the motion.
#include <catch2/catch.hpp>
#include <cmath>

#include "nav/corridor_direction.h"

using adit::Point2;
using adit::nav::CorridorParams;
using adit::nav::EstimateCorridorYaw;

TEST_CASE("corridor: a straight run along y gives +pi/2, backwards along x gives pi") {
  std::vector<Point2> along_y, back_x;
  for (int i = 0; i <= 20; ++i) {
    along_y.push_back({0.0, 0.5 * i});
    back_x.push_back({-0.5 * i, 3.0});
  }
  CHECK(EstimateCorridorYaw(along_y, {}).value() == Approx(M_PI / 2).margin(1e-9));
  CHECK(std::abs(EstimateCorridorYaw(back_x, {}).value()) == Approx(M_PI).margin(1e-9));
}

TEST_CASE("corridor: a swerve round an obstacle barely turns the estimate; the heading would") {
  // Down a corridor along x, then a 0.8 m swerve to the left over the last 2 m, ending at
  // 30 deg to the corridor.
  std::vector<Point2> positions;
  for (int i = 0; i <= 16; ++i) positions.push_back({0.5 * i, 0.0});
  for (int i = 1; i <= 4; ++i) positions.push_back({8.0 + 0.5 * i, 0.2 * i});
  const double yaw = EstimateCorridorYaw(positions, {}).value();
  CHECK(std::abs(yaw) < 0.1);  // the last step's heading is atan(0.2 / 0.5) = 0.38 rad
}

TEST_CASE("corridor: positions spanning less than span_m_min give no estimate") {
  CHECK_FALSE(EstimateCorridorYaw({{0, 0}, {1.0, 0}}, {}).has_value());
  CHECK_FALSE(EstimateCorridorYaw({{0, 0}}, {}).has_value());
  CHECK(EstimateCorridorYaw({{0, 0}, {1.0, 0}, {2.5, 0}}, {}).has_value());
}

TEST_CASE("corridor: only the window counts") {
  // 20 m along x, then 10 m along y: a 10 m window sees only the y leg.
  std::vector<Point2> positions;
  for (int i = 0; i <= 40; ++i) positions.push_back({0.5 * i, 0.0});
  for (int i = 1; i <= 20; ++i) positions.push_back({20.0, 0.5 * i});
  CorridorParams params;
  CHECK(EstimateCorridorYaw(positions, params).value() == Approx(M_PI / 2).margin(0.05));
  params.window_m = 40.0;
  CHECK(EstimateCorridorYaw(positions, params).value() < 1.0);
}
