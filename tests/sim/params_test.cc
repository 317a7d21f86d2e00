// Tests the simulator's params structs: the defaults are valid, every struct prints and
// reads back to the same tree through the strict reader (io/params_yaml.h), an unknown key
// is an error naming file, line and key, and a value out of range fails IsValid naming it.
#include <catch2/catch.hpp>

#include "base/params.h"
#include "io/params_yaml.h"
#include "sim/floor_plan.h"
#include "sim/sensors.h"
#include "sim/vehicle_model.h"
#include "sim/world.h"

namespace adit::sim {
namespace {

template <class T>
void CheckRoundTrip(const char* name) {
  T defaults;
  std::string why;
  INFO(name);
  REQUIRE(defaults.IsValid(&why));
  const std::string text = PrintParamsYaml(DescribeParams(defaults, name));
  T read;
  REQUIRE_FALSE(ReadParamsYaml(text, std::string(name) + ".yaml", DescribeParams(read, name)));
  CHECK(PrintParamsYaml(DescribeParams(read, name)) == text);
}

TEST_CASE("Simulator params: defaults valid and print then read gives the same tree", "[params]") {
  CheckRoundTrip<WorldParams>("world");
  CheckRoundTrip<FloorPlanParams>("floor_plan");
  CheckRoundTrip<LaserParams>("laser");
  CheckRoundTrip<TiltParams>("tilt");
  CheckRoundTrip<OdometryParams>("odometry");
  CheckRoundTrip<GasSensorParams>("gas");
  CheckRoundTrip<VehicleModelParams>("vehicle_model");
}

TEST_CASE("Simulator params: unknown keys and values out of range are named", "[params]") {
  TiltParams tilt;
  const Status unknown = ReadParamsYaml("laser:\n  beams: 181\n  bogus: 1\n", "tilt.yaml", DescribeParams(tilt, "tilt"));
  REQUIRE(unknown);
  CHECK(unknown->message.find("tilt.yaml:3: unknown key 'laser.bogus'") == 0);
  REQUIRE_FALSE(ReadParamsYaml("laser:\n  beams: 1\n", "tilt.yaml", DescribeParams(tilt, "tilt")));
  std::string why;
  CHECK_FALSE(tilt.IsValid(&why));
  CHECK(why == "laser.beams must be in [2, 10000]");
  VehicleModelParams vehicle;
  vehicle.clearance_m = 2.0;  // above the 1 m body
  CHECK_FALSE(vehicle.IsValid(&why));
  CHECK(why == "vehicle_model.clearance_m must be in [0, body.height_m)");
  FloorPlanParams plan;
  plan.ceiling_height_m = 0.0;
  CHECK_FALSE(plan.IsValid(&why));
  CHECK(why == "floor_plan.ceiling_height_m must be in (0, 100]");
}

}  // namespace
}  // namespace adit::sim
