// Tests sim/sensors.h against analytic cases: a wall plane at a known distance (each beam
// reads d / cos a), a corner, the roof and floor seen by the vertical laser, a tilt sweep
// over a flat floor, water that absorbs or mirrors; the noise statistics; odometry noise
// growth and bias; the gas field and its gradient.
#include "sim/sensors.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "sim/world_builder.h"

namespace adit::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A straight drift along x: walls at y = +-half_width, ends at x = +-50, floor 0, roof height.
World Drift(double half_width, double height, WorldBuilder* extra = nullptr) {
  WorldBuilder b("drift");
  b.AddDrift({"d", {{-50, 0}, {50, 0}}, {}, 2 * half_width, height});
  b.SetStart({0, 0, 0});
  WorldGeometry g = b.Finish();
  if (extra != nullptr) {
    WorldGeometry more = extra->Finish();
    g.regions.insert(g.regions.end(), more.regions.begin(), more.regions.end());
    g.obstacles.insert(g.obstacles.end(), more.obstacles.begin(), more.obstacles.end());
  }
  Outcome<World> world = World::Build(std::move(g));
  REQUIRE(world.ok());
  return std::move(world).value();
}

Isometry3 At(double x, double y, double z, double roll, double pitch, double yaw) {
  return MountToIsometry(MountPose{x, y, z, roll, pitch, yaw});
}

LaserParams Exact() {
  LaserParams p;
  p.range_sigma_m = 0.0;
  return p;
}

double BeamAngle(const LaserScan& scan, std::size_t i) { return scan.angle_min_rad + i * scan.angle_increment_rad; }

TEST_CASE("Horizontal laser facing a wall: each beam reads d / cos a", "[sensors]") {
  const World world = Drift(4.0, 3.0);
  Rng rng(1);
  const LaserScan scan = SimulateScan(world, At(0, 0, 0.5, 0, 0, kPi / 2), Exact(), 7, rng);
  REQUIRE(scan.ranges_m.size() == 181);
  CHECK(scan.sensor_id == 7);
  CHECK(scan.angle_increment_rad == Approx(kPi / 180));
  int checked = 0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = BeamAngle(scan, i);
    if (std::abs(a) > 80.5 * kPi / 180) continue;  // those reach the drift's ends
    CHECK(scan.ranges_m[i] == Approx(4.0 / std::cos(a)).epsilon(1e-6));
    ++checked;
  }
  CHECK(checked == 161);
}

TEST_CASE("Horizontal laser in a corner: r = min of dx / cos a and dy / sin a", "[sensors]") {
  WorldGeometry g;
  g.source = "corner";
  g.walls = {{{-10, -10}, {3, -10}}, {{3, -10}, {3, 2}}, {{3, 2}, {-10, 2}}, {{-10, 2}, {-10, -10}}};
  g.regions.push_back(HeightRegion{{{-10, -10}, {3, -10}, {3, 2}, {-10, 2}}, Plane{-1, 0, 0}, Plane{2, 0, 0},
                                   Material::kRock, Material::kRock, "room"});
  const World world = World::Build(g).value();
  Rng rng(1);
  const LaserScan scan = SimulateScan(world, At(0, 0, 0.5, 0, 0, 0), Exact(), 1, rng);
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = BeamAngle(scan, i);
    const double to_x = std::cos(a) > 1e-12 ? 3.0 / std::cos(a) : 1e9;
    const double to_y = a > 0 ? 2.0 / std::sin(a) : (a < 0 ? 10.0 / -std::sin(a) : 1e9);
    CHECK(scan.ranges_m[i] == Approx(std::min(to_x, to_y)).epsilon(1e-6));
  }
}

TEST_CASE("Vertical laser sees the roof at (H - z) / sin a and the floor at z / sin|a|", "[sensors]") {
  const World world = Drift(4.0, 3.0);
  Rng rng(1);
  const Isometry3 T = At(0, 0, 0, 0, 0, 0) * MountToIsometry(DefaultMount(SensorKind::kLaserVertical));
  const LaserScan scan = SimulateScan(world, T, Exact(), 2, rng);
  const double z = DefaultMount(SensorKind::kLaserVertical).z_m;  // 0.7 m
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = BeamAngle(scan, i);
    if (std::abs(a) < 10 * kPi / 180) continue;  // those reach the end wall
    const double expected = a > 0 ? (3.0 - z) / std::sin(a) : z / std::sin(-a);
    // The mount rolls the plane so that +a points up: a check of the convention too.
    CHECK(scan.ranges_m[i] == Approx(expected).epsilon(1e-6));
  }
}

TEST_CASE("On a slope the vehicle pitches and the vertical laser follows the floor", "[sensors]") {
  WorldBuilder b("ramp");
  b.AddDrift({"d", {{-50, 0}, {50, 0}}, {-5.0, 5.0}, 8.0, 3.0});  // rises 0.1 m per m
  b.SetStart({0, 0, 0});
  const World world = World::Build(b.Finish()).value();
  const Isometry3 T_world_base = VehiclePose3(world, Pose2{10, 0, 0}, 2.0, 1.2);
  CHECK(T_world_base.translation().z() == Approx(1.0));
  const Eigen::Vector3d nose = T_world_base.linear() * Eigen::Vector3d::UnitX();
  CHECK(std::atan2(nose.z(), nose.x()) == Approx(std::atan(0.1)));  // nose up the slope
  // A vertical-laser beam parallel to the floor (a = 0 in the pitched sensor frame) runs
  // 0.7 m above the floor, so it meets only the end wall x = 50, at (50 - x) / cos(pitch).
  Rng rng(1);
  const Isometry3 T = T_world_base * MountToIsometry(DefaultMount(SensorKind::kLaserVertical));
  const double pitch = std::atan(0.1);
  CHECK(T.translation().x() == Approx(10 + std::cos(pitch) - 0.7 * std::sin(pitch)));
  const LaserScan scan = SimulateScan(world, T, Exact(), 2, rng);
  CHECK(scan.ranges_m[90] == Approx((50 - T.translation().x()) / std::cos(pitch)).epsilon(1e-6));
}

TEST_CASE("Upward laser measures the drift's cross-section", "[sensors]") {
  const World world = Drift(2.0, 3.0);
  Rng rng(1);
  const Isometry3 T = MountToIsometry(DefaultMount(SensorKind::kLaserUpward));  // at z = 1.0
  const LaserScan scan = SimulateScan(world, T, Exact(), 3, rng);
  CHECK(scan.ranges_m[90] == Approx(2.0).epsilon(1e-6));   // straight up: roof 3 - 1
  CHECK(scan.ranges_m[180] == Approx(2.0).epsilon(1e-6));  // +90: the left wall at y = 2
  CHECK(scan.ranges_m[0] == Approx(2.0).epsilon(1e-6));    // -90: the right wall
  CHECK(scan.ranges_m[135] == Approx(2.0 * std::sqrt(2.0)).epsilon(1e-6));  // 45 deg: the roof corner
}

TEST_CASE("A tilt sweep of a flat floor: every floor return lies on z = 0", "[sensors]") {
  const World world = Drift(45.0, 40.0);
  TiltParams params;
  params.laser.range_sigma_m = 0.0;
  params.tilt_steps = 16;
  params.tilt_min_rad = 0.2;
  params.tilt_max_rad = 0.8;
  const Isometry3 T_world_sensor = VehiclePose3(world, Pose2{0, 0, 0.3}, 2.0, 1.2) *
                                   MountToIsometry(DefaultMount(SensorKind::kLaserTilt));
  Rng rng(5);
  const std::vector<Frame> frames = SimulateTiltSweep(world, T_world_sensor, params, 4, 1000, rng);
  REQUIRE(frames.size() == 16);
  CHECK(frames[15].time_us == 1000 + 15 * 13333);
  int floor_points = 0;
  for (const Frame& f : frames) {
    const TiltScan& line = std::get<TiltScan>(f.data);
    for (std::size_t i = 0; i < line.scan.ranges_m.size(); ++i) {
      const double a = BeamAngle(line.scan, i), r = line.scan.ranges_m[i];
      const Eigen::Vector3d d_sensor = Eigen::AngleAxisd(line.tilt_rad, Eigen::Vector3d::UnitY()) *
                                       Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
      const Eigen::Vector3d p = T_world_sensor * (r * d_sensor);
      if (std::abs(a) < 60 * kPi / 180) {  // these beams reach the floor within the walls
        CHECK(std::abs(p.z()) < 2e-5);
        CHECK(r == Approx(0.9 / (std::sin(line.tilt_rad) * std::cos(a))).epsilon(1e-6));
        ++floor_points;
      }
    }
  }
  CHECK(floor_points == 16 * 119);  // beams -59..59 degrees
}

TEST_CASE("Lasers see a beam across the drift and a rubble pile at their exact distances", "[sensors]") {
  WorldBuilder obstacles("obstacles");
  obstacles.AddBeam({5, -4, 0.5}, {5, 4, 0.5}, 0.1);  // level with the horizontal laser
  obstacles.AddRubble({-8, 0}, 0.0, 2.0, 4.0, 0.5, 0.0);
  const World world = Drift(4.0, 3.0, &obstacles);
  Rng rng(1);
  const LaserScan scan = SimulateScan(world, At(0, 0, 0.5, 0, 0, 0), Exact(), 1, rng);
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = BeamAngle(scan, i);
    if (std::abs(a) < 35 * kPi / 180) CHECK(scan.ranges_m[i] == Approx(4.9 / std::cos(a)).epsilon(1e-6));
  }
  // Backwards at z = 0.25: the mound's section there reaches 1 * sqrt(1 - 0.25) from x = -8.
  CHECK(BeamRange(world, {0, 0, 0.25}, {-1, 0, 0}, 80) == Approx(8.0 - std::sqrt(0.75)).epsilon(1e-12));
  CHECK(BeamRange(world, {0, 0, 0.6}, {-1, 0, 0}, 80) == Approx(50.0).epsilon(1e-12));  // over it: the end wall
}

TEST_CASE("Mud gives no return and still water mirrors the beam", "[sensors]") {
  WorldBuilder mud("mud");
  mud.AddWater({{1, -4}, {8, -4}, {8, 4}, {1, 4}}, 0.05, Material::kNoReturn);
  mud.AddWater({{-8, -4}, {-1, -4}, {-1, 4}, {-8, 4}}, 0.05, Material::kSpecular);
  const World world = Drift(4.0, 3.0, &mud);
  const Eigen::Vector3d o(0, 0, 1.0);
  const double down = -kPi / 6;  // 30 degrees below the horizon
  CHECK(BeamRange(world, o, Eigen::Vector3d(std::cos(down), 0, std::sin(down)), 80) == 0.0);
  // Mirrored at z = 0.05 towards the roof: (1 - 0.05) / sin 30 + (3 - 0.05) / sin 30.
  const double r = BeamRange(world, o, Eigen::Vector3d(-std::cos(down), 0, std::sin(down)), 80);
  CHECK(r == Approx(0.95 / 0.5 + 2.95 / 0.5).epsilon(1e-9));
  // The plain floor beside the water: 1 / sin 30.
  CHECK(BeamRange(world, o, Eigen::Vector3d(0, std::cos(down), std::sin(down)), 80) == Approx(2.0).epsilon(1e-12));
  // Nothing within range reads range_max.
  CHECK(BeamRange(world, o, Eigen::Vector3d(1, 0, 0), 20) == 20.0);
}

TEST_CASE("Range noise is unbiased with the configured sigma and seeded", "[sensors]") {
  const World world = Drift(4.0, 3.0);
  LaserParams params;  // sigma 1 cm
  Rng rng(77);
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int s = 0; s < 60; ++s) {
    const LaserScan scan = SimulateScan(world, At(0, 0, 0.5, 0, 0, kPi / 2), params, 1, rng);
    for (std::size_t i = 30; i <= 150; ++i) {
      const double e = scan.ranges_m[i] - 4.0 / std::cos(BeamAngle(scan, i));
      sum += e;
      sum_sq += e * e;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
  CHECK(std::abs(mean) < 5e-4);               // 5 standard errors of 0.01 / sqrt(7260)
  CHECK(sd == Approx(0.01).epsilon(0.05));
  Rng a(3), b(3), c(4);
  const Isometry3 T = At(0, 0, 0.5, 0, 0, 1.0);
  CHECK(SimulateScan(world, T, params, 1, a).ranges_m == SimulateScan(world, T, params, 1, b).ranges_m);
  CHECK(SimulateScan(world, T, params, 1, a).ranges_m != SimulateScan(world, T, params, 1, c).ranges_m);
}

TEST_CASE("Odometry: exact without noise and random-walk growth and bias with it", "[sensors]") {
  OdometryParams exact;
  exact.distance_sigma_m_per_sqrt_m = 0.0;
  exact.yaw_sigma_rad_per_sqrt_m = 0.0;
  Rng rng(9);
  OdometryModel ideal(exact, 5);
  Pose2 prev{10, 5, 1.0};
  for (int k = 1; k <= 100; ++k) {
    const Pose2 now{10 + 0.1 * k * std::cos(1.0), 5 + 0.1 * k * std::sin(1.0), 1.0 + 0.01 * k};
    ideal.Update(prev, now, {}, rng);
    prev = now;
  }
  // Odometry starts at its own origin: its pose is the motion since the start.
  const Pose2 moved = Between(Pose2{10, 5, 1.0}, prev);
  CHECK(ideal.T_odom_base().x_m == Approx(moved.x_m).margin(1e-9));
  CHECK(ideal.T_odom_base().y_m == Approx(moved.y_m).margin(1e-9));
  CHECK(ideal.T_odom_base().yaw_rad == Approx(moved.yaw_rad).margin(1e-9));

  // 100 m straight in 10 cm steps, 200 runs: distance error sd = 0.02 * sqrt(100) = 0.2 m.
  OdometryParams noisy;
  double sum_sq = 0.0;
  for (int run = 0; run < 200; ++run) {
    OdometryModel odo(noisy, 5);
    for (int k = 0; k < 1000; ++k) odo.Update(Pose2{0.1 * k, 0, 0}, Pose2{0.1 * (k + 1), 0, 0}, {}, rng);
    const double e = std::hypot(odo.T_odom_base().x_m, odo.T_odom_base().y_m) - 100.0;
    sum_sq += e * e;
  }
  CHECK(std::sqrt(sum_sq / 200) == Approx(0.2).epsilon(0.2));
  OdometryModel biased(exact, 5);
  biased.Update(Pose2{0, 0, 0}, Pose2{10, 0, 0}, OdometryBias{0.05, 0.01}, rng);
  CHECK(biased.T_odom_base().x_m == Approx(10.5));
  CHECK(biased.T_odom_base().yaw_rad == Approx(0.1));
}

TEST_CASE("Gas field: a methane pocket with a Gaussian gradient", "[sensors]") {
  GasField field;
  field.pockets.push_back(GasPocket{{20, 0}, 5.0, 2.0, 30.0, 1.0});
  const GasReading centre = field.At({20, 0});
  CHECK(centre.ch4_pct == Approx(2.0));
  CHECK(centre.co_ppm == Approx(30.0));
  CHECK(centre.o2_pct == Approx(19.9));
  CHECK(field.At({25, 0}).ch4_pct == Approx(2.0 * std::exp(-0.5)));
  double last = 0.0;
  for (double x = 0; x <= 20; x += 1.0) {  // rises all the way to the centre
    const double ch4 = field.At({x, 0}).ch4_pct;
    CHECK(ch4 > last);
    last = ch4;
  }
  GasSensorParams params;
  Rng rng(2);
  const GasReading far = SimulateGas(field, {-200, 0}, params, 6, rng);
  CHECK(far.sensor_id == 6);
  CHECK(far.ch4_pct >= 0.0);  // clamped: noise cannot make a negative concentration
  CHECK(far.o2_pct == Approx(20.9).margin(0.3));
}

}  // namespace
}  // namespace adit::sim
