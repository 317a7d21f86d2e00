// Tests that a seeded simulation gives the same bytes: 500 steps of driving in the Bruceton
// world with a noisy horizontal scan per step, then a tilt sweep, hashed (FNV-1a over the
// float ranges and the poses). The hash is golden: g++ 12 and clang 14 (Debian 12, glibc
// libm) give the same value; a change of it must be deliberate and said in the commit.
#include <catch2/catch.hpp>
#include <cstdint>

#include "sim/floor_plan.h"
#include "sim/sensors.h"
#include "sim/vehicle_model.h"

namespace adit::sim {
namespace {

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ULL;
  void Mix(const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      h ^= static_cast<const unsigned char*>(p)[i];
      h *= 1099511628211ULL;
    }
  }
};

std::uint64_t Run(std::uint64_t seed) {
  FloorPlanParams params;
  const Point2 start = PixelCenter(params, 1612, 438, 1580);  // SR portal
  params.start_x_m = start.x_m;
  params.start_y_m = start.y_m;
  const Outcome<World> loaded = LoadFloorPlan(std::string(ADIT_SOURCE_DIR) + "/fixtures/worlds/bruceton.png", params);
  REQUIRE(loaded.ok());
  const World& world = loaded.value();
  Rng rng(seed);
  VehicleModel car(VehicleModelParams{}, Pose2{start.x_m, start.y_m, 1.5708});
  adit::Command drive;
  drive.stop = false;
  drive.speed_mps = 0.4;
  drive.curvature_inv_m = 0.05;
  car.Command(0, drive);
  Fnv1a hash;
  for (int k = 0; k < 500; ++k) {
    const VehicleStep step = car.Step(world, k * 20000, 20000, rng);
    REQUIRE_FALSE(step.collision.hit);
    const Isometry3 T = VehiclePose3(world, step.T_world_base, 2.0, 1.2) *
                        MountToIsometry(DefaultMount(SensorKind::kLaserHorizontal));
    const LaserScan scan = SimulateScan(world, T, LaserParams{}, 1, rng);
    hash.Mix(scan.ranges_m.data(), scan.ranges_m.size() * sizeof(float));
    hash.Mix(&step.T_world_base, sizeof(step.T_world_base));
  }
  const Isometry3 T_tilt = VehiclePose3(world, car.pose(), 2.0, 1.2) * MountToIsometry(DefaultMount(SensorKind::kLaserTilt));
  for (const Frame& f : SimulateTiltSweep(world, T_tilt, TiltParams{}, 4, 0, rng)) {
    const LaserScan& scan = std::get<TiltScan>(f.data).scan;
    hash.Mix(scan.ranges_m.data(), scan.ranges_m.size() * sizeof(float));
  }
  return hash.h;
}

TEST_CASE("A seeded run gives the golden bytes", "[determinism]") {
  const std::uint64_t first = Run(12345);
  CHECK(first == Run(12345));
  CHECK(first == 0x917cd0cdb6f6c0a7ULL);
  CHECK(Run(12346) != first);
}

}  // namespace
}  // namespace adit::sim
