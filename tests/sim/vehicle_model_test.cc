// Tests sim/vehicle_model.h: exact arc motion (including the small-angle branch at 0, 1e-8
// and generic angles), command latency and limits, slip, the exact footprint collision
// against walls, a draped beam, rubble, rails, a low roof and a step, and rail contacts.
#include "sim/vehicle_model.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "sim/world_builder.h"

namespace adit::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

World Drift(WorldBuilder& b) {  // a drift 4 m wide, 2.2 m high, x in [-20, 60]
  b.AddDrift({"d", {{-20, 0}, {60, 0}}, {}, 4.0, 2.2});
  b.SetStart({0, 0, 0});
  Outcome<World> world = World::Build(b.Finish());
  REQUIRE(world.ok());
  return std::move(world).value();
}

VehicleModelParams NoSlip() {
  VehicleModelParams p;
  p.slip_sigma = 0.0;
  p.yaw_slip_sigma_rad_per_sqrt_m = 0.0;
  return p;
}

adit::Command Drive(double speed, double curvature) {
  adit::Command c;
  c.speed_mps = speed;
  c.curvature_inv_m = curvature;
  c.stop = false;
  return c;
}

TEST_CASE("MoveAlongArc is exact on straights and circles and the small-angle branch", "[vehicle]") {
  const Pose2 o{1, 2, 0.5};
  const Pose2 straight = MoveAlongArc(o, 3.0, 0.0);
  CHECK(straight.x_m == Approx(1 + 3 * std::cos(0.5)));
  CHECK(straight.y_m == Approx(2 + 3 * std::sin(0.5)));
  const Pose2 quarter = MoveAlongArc(Pose2{0, 0, 0}, kPi / 2, 1.0);  // unit circle, left
  CHECK(quarter.x_m == Approx(1.0).margin(1e-12));
  CHECK(quarter.y_m == Approx(1.0).margin(1e-12));
  CHECK(quarter.yaw_rad == Approx(kPi / 2));
  const Pose2 back = MoveAlongArc(Pose2{0, 0, 0}, -kPi / 2, 1.0);  // reversing on the same arc
  CHECK(back.x_m == Approx(-1.0).margin(1e-12));
  CHECK(back.y_m == Approx(1.0).margin(1e-12));
  for (const double dth : {1e-8, 0.99e-6, 1.01e-6, 0.3}) {
    // Series and closed form agree on both sides of the branch.
    const double s = 2.0, k = dth / s;
    const Pose2 p = MoveAlongArc(Pose2{0, 0, 0}, s, k);
    CHECK(p.x_m == Approx(std::sin(dth) / k).epsilon(1e-13));
    CHECK(p.y_m == Approx(2 * std::pow(std::sin(dth / 2), 2) / k).epsilon(1e-12));  // 1 - cos, without cancellation
  }
}

TEST_CASE("Commands act after the latency and within the limits", "[vehicle]") {
  WorldBuilder b("drift");
  const World world = Drift(b);
  VehicleModelParams params = NoSlip();  // latency 200 ms, accel 0.3, decel 0.5, |v| <= 0.5
  VehicleModel vehicle(params, Pose2{0, 0, 0});
  Rng rng(1);
  vehicle.Command(0, Drive(5.0, 0.0));  // asks for 5 m/s: clamped to 0.5
  TimeUs t = 0;
  for (; t < 190000; t += 10000) vehicle.Step(world, t, 10000, rng);
  CHECK(vehicle.wheel_speed_mps() == 0.0);  // still within the latency
  for (; t < 200000 + 1000000; t += 10000) vehicle.Step(world, t, 10000, rng);
  CHECK(vehicle.wheel_speed_mps() == Approx(0.3).margin(1e-9));  // 1 s at 0.3 m/s^2 from 200 ms
  for (; t < 4000000; t += 10000) vehicle.Step(world, t, 10000, rng);
  CHECK(vehicle.wheel_speed_mps() == Approx(0.5));
  adit::Command stop;  // default: stop
  vehicle.Command(t, stop);
  const TimeUs stop_at = t + 200000;
  for (; t < stop_at + 500000; t += 10000) vehicle.Step(world, t, 10000, rng);
  CHECK(vehicle.wheel_speed_mps() == Approx(0.25).margin(0.006));  // 0.5 s at 0.5 m/s^2
  vehicle.Command(t, Drive(-0.2, 3.0));  // backwards, curvature clamped to 0.8
  for (const TimeUs end = t + 5000000; t < end; t += 10000) vehicle.Step(world, t, 10000, rng);
  CHECK(vehicle.wheel_speed_mps() == Approx(-0.2));
  CHECK(vehicle.curvature_inv_m() == Approx(0.8));
}

TEST_CASE("Slip: the ground moves less than the wheels turn and reproducibly", "[vehicle]") {
  WorldBuilder b("drift");
  const World world = Drift(b);
  VehicleModelParams params = NoSlip();
  params.slip_mean = 0.1;
  params.latency_us = 0;
  VehicleModel vehicle(params, Pose2{0, 0, 0});
  Rng rng(1);
  vehicle.Command(0, Drive(0.3, 0.0));
  double wheel = 0.0, ground = 0.0;
  for (TimeUs t = 0; t < 10000000; t += 20000) {
    const VehicleStep s = vehicle.Step(world, t, 20000, rng);
    wheel += s.wheel_speed_mps * 0.02;
    ground += s.distance_m;
  }
  CHECK(ground == Approx(0.9 * wheel).epsilon(1e-12));
  VehicleModelParams noisy;
  VehicleModel a(noisy, Pose2{}), c(noisy, Pose2{});
  Rng ra(5), rc(5);
  a.Command(0, Drive(0.3, 0.2));
  c.Command(0, Drive(0.3, 0.2));
  for (TimeUs t = 0; t < 3000000; t += 20000) {
    a.Step(world, t, 20000, ra);
    c.Step(world, t, 20000, rc);
  }
  CHECK(a.pose().x_m == c.pose().x_m);
  CHECK(a.pose().yaw_rad == c.pose().yaw_rad);
}

TEST_CASE("Footprint against walls: exact at the touching distance", "[vehicle]") {
  WorldBuilder b("drift");
  const World world = Drift(b);
  const VehicleModelParams p;  // 2.0 x 1.2 m
  CHECK_FALSE(CheckCollision(world, Pose2{0, 0, 0}, p).hit);
  CHECK(CheckCollision(world, Pose2{0, 1.4 + 1e-9, 0}, p).hit);  // side reaches y = 2
  CHECK_FALSE(CheckCollision(world, Pose2{0, 1.4 - 1e-9, 0}, p).hit);
  CHECK(CheckCollision(world, Pose2{0, 1.5, 0}, p).what.find("wall") == 0);
  CHECK_FALSE(CheckCollision(world, Pose2{-19 + 1e-9, 0, 0}, p).hit);  // the dead end at x = -20
  CHECK(CheckCollision(world, Pose2{-19, 0, 0}, p).hit);
  // Turned 90 degrees: 2 m long across a 4 m drift fits; the corner of a yawed body hits.
  CHECK_FALSE(CheckCollision(world, Pose2{0, 0, kPi / 2}, p).hit);
  const double diag = std::hypot(1.0, 0.6), ang = std::atan2(0.6, 1.0);
  CHECK(CheckCollision(world, Pose2{0, 2.0 - diag * std::sin(kPi / 4 + ang) + 1e-6, kPi / 4}, p).hit);
  CHECK_FALSE(CheckCollision(world, Pose2{0, 2.0 - diag * std::sin(kPi / 4 + ang) - 1e-6, kPi / 4}, p).hit);
}

TEST_CASE("Footprint against a beam and rubble and rails and a low roof and a step", "[vehicle]") {
  WorldBuilder b("obstacles");
  b.AddBeam({5, -2, 0}, {5, 2, 2.2}, 0.1);     // draped across the drift
  b.AddBeam({15, -2, 1.3}, {15, 2, 1.3}, 0.1); // across at 1.3 m: passes over the 1 m body
  b.AddRubble({25, 0}, 0.0, 2.0, 3.0, 0.5, 0.0);
  b.AddRails({{30, -2}, {30, 2}}, 0.0);        // across the drift, 0.1 m high
  b.AddLowCeiling({{40, -2}, {42, -2}, {42, 2}, {40, 2}}, 0.9);
  b.AddStep({{50, -2}, {52, -2}, {52, 2}, {50, 2}}, 0.3);
  const World world = Drift(b);
  const VehicleModelParams p;  // clearance 0.15, top 1.0, step 0.2
  CHECK(CheckCollision(world, Pose2{3.9 - 1e-6, 0, 0}, p).hit == false);   // front at 4.9 = beam surface
  CHECK(CheckCollision(world, Pose2{3.9 + 1e-6, 0, 0}, p).what == "obstacle 'beam'");
  CHECK_FALSE(CheckCollision(world, Pose2{15, 0, 0}, p).hit);
  // Rubble: at the body's lowest height 0.15 the mound's section reaches 1 * sqrt(1 - 0.09).
  const double reach = std::sqrt(1.0 - 0.09);
  CHECK_FALSE(CheckCollision(world, Pose2{25 - reach - 1.0 - 1e-6, 0, 0}, p).hit);
  CHECK(CheckCollision(world, Pose2{25 - reach - 1.0 + 1e-6, 0, 0}, p).what == "obstacle 'rubble'");
  CHECK_FALSE(CheckCollision(world, Pose2{30, 0, 0}, p).hit);  // rails pass under the body
  CHECK(CheckCollision(world, Pose2{40 - 1.0 + 1e-6, 0, 0}, p).what.find("roof of 'low ceiling'") == 0);
  CHECK_FALSE(CheckCollision(world, Pose2{40 - 1.0 - 1e-6, 0, 0}, p).hit);
  CHECK(CheckCollision(world, Pose2{49.5, 0, 0}, p).what.find("floor of 'step' rises 0.300 m") == 0);
}

TEST_CASE("Wheels count their contacts with rails", "[vehicle]") {
  WorldBuilder b("rails");
  b.AddRails({{10, -2}, {10, 2}}, 0.0);  // a rail pair across the drift at x = 9.55 and 10.45
  const World world = Drift(b);
  VehicleModelParams params = NoSlip();
  params.latency_us = 0;
  VehicleModel vehicle(params, Pose2{0, 0, 0});
  Rng rng(1);
  vehicle.Command(0, Drive(0.5, 0.0));
  for (TimeUs t = 0; t < 50000000 && vehicle.pose().x_m < 15; t += 20000) {
    REQUIRE_FALSE(vehicle.Step(world, t, 20000, rng).collision.hit);
  }
  CHECK(vehicle.rail_contacts() == 8);  // 4 wheels x 2 rails
  // Along the rails: the wheels (track 1.0 m, patch 0.2 m) sit on rails 0.9 m apart.
  WorldBuilder along("along");
  along.AddRails({{0, 0}, {30, 0}}, 0.0);
  const World world2 = Drift(along);
  const std::vector<bool> on = WheelsOnRails(world2, Pose2{10, 0, 0}, params);
  CHECK(on == std::vector<bool>{true, true, true, true});
  CHECK(WheelsOnRails(world2, Pose2{10, 0.1, 0}, params) == std::vector<bool>{false, true, false, true});  // right wheels only
}

}  // namespace
}  // namespace adit::sim
