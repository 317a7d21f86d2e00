// Tests of command limits (control/command_limits.h): clamping to the Groundhog defaults
// (0.5 m/s, 0.8 1/m), NaN and infinity to a full stop, and the speed ramp at 0.25 m/s^2 with
// hand-computed speeds: it limits growth of |speed| only, and reverses through standstill.
#include <catch2/catch.hpp>

#include <limits>

#include "control/command_limits.h"

namespace adit {
namespace {

Command Drive(double speed_mps, double curvature_inv_m) {
  Command command;
  command.speed_mps = speed_mps;
  command.curvature_inv_m = curvature_inv_m;
  command.stop = false;
  return command;
}

TEST_CASE("ClampToVehicle keeps speed and curvature within the vehicle's limits") {
  const VehicleParams vehicle;
  CHECK(ClampToVehicle(Drive(1.0, 2.0), vehicle) == Drive(0.5, 0.8));
  CHECK(ClampToVehicle(Drive(-1.0, -2.0), vehicle) == Drive(-0.5, -0.8));
  CHECK(ClampToVehicle(Drive(0.3, 0.1), vehicle) == Drive(0.3, 0.1));
  Command stopped = Drive(0.3, 0.1);
  stopped.stop = true;
  CHECK(ClampToVehicle(stopped, vehicle).speed_mps == 0.0);
}

TEST_CASE("ClampToVehicle turns NaN or infinity into a full stop, keeping the tilt request") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Command bad = Drive(nan, 0.1);
  bad.tilt_scan_request = true;
  const Command out = ClampToVehicle(bad, VehicleParams{});
  CHECK(out.speed_mps == 0.0);
  CHECK(out.curvature_inv_m == 0.0);
  CHECK(out.stop);
  CHECK(out.tilt_scan_request);
  CHECK(ClampToVehicle(Drive(0.2, std::numeric_limits<double>::infinity()), VehicleParams{}).stop);
}

TEST_CASE("RampSpeed limits growth, never braking, and reverses through zero") {
  CHECK(RampSpeed(0.5, 0.0, 1'000'000, 0.25) == Approx(0.25));
  CHECK(RampSpeed(0.5, 0.25, 400'000, 0.25) == Approx(0.35));
  CHECK(RampSpeed(0.3, 0.25, 400'000, 0.25) == Approx(0.3));    // within reach
  CHECK(RampSpeed(0.1, 0.5, 1'000, 0.25) == 0.1);               // braking: at once
  CHECK(RampSpeed(0.0, 0.5, 0, 0.25) == 0.0);
  CHECK(RampSpeed(-0.3, 0.3, 400'000, 0.25) == Approx(-0.1));   // from standstill backwards
  CHECK(RampSpeed(0.5, 0.2, -5'000, 0.25) == 0.2);              // time going back: no growth
  CHECK(RampSpeed(std::numeric_limits<double>::quiet_NaN(), 0.2, 1'000, 0.25) == 0.0);
}

TEST_CASE("SpeedRamp starts from rest and remembers what it let through") {
  CommandLimitsParams params;
  SpeedRamp ramp;
  CHECK(ramp.Apply(Drive(0.5, 0.0), 7'000'000, params).speed_mps == 0.0);  // dt 0 on the first
  CHECK(ramp.Apply(Drive(0.5, 0.0), 8'000'000, params).speed_mps == Approx(0.25));
  CHECK(ramp.Apply(Drive(0.5, 0.0), 9'000'000, params).speed_mps == Approx(0.5));
  CHECK(ramp.Apply(Drive(0.0, 0.0), 9'100'000, params).speed_mps == 0.0);   // a reflex stop
  CHECK(ramp.Apply(Drive(0.5, 0.0), 9'500'000, params).speed_mps == Approx(0.1));

  params.ramp_enabled = false;
  SpeedRamp off;
  CHECK(off.Apply(Drive(0.5, 0.2), 0, params) == Drive(0.5, 0.2));
}

TEST_CASE("CommandLimitsParams::IsValid") {
  CommandLimitsParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.accel_mps2_max = 0.0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "command_limits.accel_mps2_max must be in (0, 20]");
}

}  // namespace
}  // namespace adit
