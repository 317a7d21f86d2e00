// Odometry from commands (core/command_odometry.h): latency, the speed ramp, straight and
// arc motion, and the stop.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/command_odometry.h"

namespace adit {
namespace {

Command Drive(double speed_mps, double curvature_inv_m) {
  Command c;
  c.stop = false;
  c.speed_mps = speed_mps;
  c.curvature_inv_m = curvature_inv_m;
  return c;
}

TEST_CASE("a command moves the pose only after the latency, then ramps to its speed") {
  VehicleParams vehicle;  // latency 0.2 s, decel 0.5 m/s^2, 0.5 m/s top speed
  CommandOdometry odo(vehicle);
  odo.Advance(0);
  odo.Command(0, Drive(0.4, 0.0));
  CHECK(odo.Advance(100'000).x_m == 0.0);  // within the latency
  CHECK(odo.Advance(200'000).x_m == 0.0);
  // Ramp 0 -> 0.4 m/s at 0.5 m/s^2 takes 0.8 s (0.16 m); then 0.4 m/s.
  for (TimeUs t = 210'000; t <= 3'200'000; t += 10'000) odo.Advance(t);
  CHECK(odo.speed_mps() == Approx(0.4));
  const Odometry at = odo.Advance(3'200'000);
  CHECK(at.x_m == Approx(0.16 + 0.4 * 2.2).margin(1e-6));
  CHECK(at.y_m == Approx(0.0).margin(1e-12));
}

TEST_CASE("an arc ends where the circle says, and a stop brings the speed to zero") {
  VehicleParams vehicle;
  vehicle.latency_s = 0.0;
  vehicle.decel_mps2 = 1000.0;  // no ramp to speak of
  CommandOdometry odo(vehicle);
  odo.Advance(0);
  const double k = 0.5;  // 2 m radius
  odo.Command(0, Drive(0.5, k));
  Odometry end;
  for (TimeUs t = 10'000; t <= 4'000'000; t += 10'000) end = odo.Advance(t);
  // ~2 m along a 2 m radius circle: 1 rad, ending at (2 sin 1, 2 (1 - cos 1)).
  // The first 10 ms step ramps 0 -> 0.5 m/s and moves at the mean speed: 2.5 mm short.
  const double s = 0.5 * 4.0 - 0.5 * 0.5 * 0.01;
  CHECK(end.yaw_rad == Approx(s * k).margin(1e-6));
  CHECK(end.x_m == Approx(std::sin(s * k) / k).margin(1e-6));
  CHECK(end.y_m == Approx((1.0 - std::cos(s * k)) / k).margin(1e-6));
  odo.Command(4'000'000, Command{});  // stop
  odo.Advance(4'100'000);
  CHECK(odo.speed_mps() == 0.0);
  const Odometry still = odo.Advance(5'000'000);
  CHECK(still.x_m == odo.Advance(6'000'000).x_m);
}

TEST_CASE("reversing drives the pose backwards") {
  VehicleParams vehicle;
  vehicle.latency_s = 0.0;
  CommandOdometry odo(vehicle);
  odo.Advance(0);
  odo.Command(0, Drive(-0.3, 0.0));
  Odometry end;
  for (TimeUs t = 10'000; t <= 2'000'000; t += 10'000) end = odo.Advance(t);
  CHECK(end.x_m < -0.4);
  CHECK(end.yaw_rad == 0.0);
}

}  // namespace
}  // namespace adit
