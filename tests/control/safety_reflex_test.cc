// Tests of the safety reflex (control/safety_reflex.h) with hand-placed returns around the
// Groundhog defaults: 2 m long, 1.2 m wide, latency 0.2 s, braking 0.5 m/s^2, margins 0.10 m
// (side) and 0.30 m (front). At 0.5 m/s the stopping length is
// 0.5 * 0.2 + 0.5^2 / (2 * 0.5) + 0.3 = 0.65 m, so driving straight the envelope ahead is
// x in [1.00, 1.65] m, |y| <= 0.70 m; backwards it is x in [-1.65, -1.00] m. The last case
// drives an arc.
#include <catch2/catch.hpp>

#include <cmath>

#include "control/safety_reflex.h"

namespace adit {
namespace {

Command Drive(double speed_mps) {
  Command command;
  command.speed_mps = speed_mps;
  command.curvature_inv_m = 1e-7;  // below the straight-line threshold (1e-6 1/m); passed through
  command.stop = false;
  return command;
}

ReflexResult Reflex(double speed_mps, std::vector<Point2> points) {
  return ApplySafetyReflex(Drive(speed_mps), points, VehicleParams{}, ReflexParams{});
}

TEST_CASE("Stopping length: latency, braking and margin") {
  CHECK(StoppingLength(0.5, VehicleParams{}, ReflexParams{}) == Approx(0.65));
  CHECK(StoppingLength(-0.5, VehicleParams{}, ReflexParams{}) == Approx(0.65));
  CHECK(StoppingLength(0.0, VehicleParams{}, ReflexParams{}) == Approx(0.30));
  CHECK(StoppingLength(0.2, VehicleParams{}, ReflexParams{}) == Approx(0.04 + 0.04 + 0.30));
}

TEST_CASE("An obstacle just inside the envelope stops the vehicle") {
  const ReflexResult result = Reflex(0.5, {{1.64, 0.0}});
  CHECK(result.fired);
  CHECK(result.command.speed_mps == 0.0);
  CHECK(result.command.stop);
  CHECK(result.command.curvature_inv_m == 1e-7);  // only the speed is the reflex's business
  CHECK(result.gap_m == Approx(0.64));
  CHECK(result.reason ==
        "return 0.64 m ahead of the front (y 0.00 m), inside the 0.65 m stopping envelope at "
        "0.50 m/s");
}

TEST_CASE("An obstacle just outside the envelope does not") {
  const ReflexResult result = Reflex(0.5, {{1.66, 0.0}});
  CHECK_FALSE(result.fired);
  CHECK(result.command == Drive(0.5));
  CHECK(result.envelope_length_m == Approx(0.65));
}

TEST_CASE("Behind the vehicle is ignored driving forwards, and stops it reversing") {
  CHECK_FALSE(Reflex(0.5, {{-1.2, 0.0}}).fired);
  const ReflexResult reversing = Reflex(-0.5, {{-1.2, 0.0}});
  CHECK(reversing.fired);
  CHECK(reversing.command.speed_mps == 0.0);
  CHECK(reversing.gap_m == Approx(0.2));
  CHECK(reversing.reason ==
        "return 0.20 m ahead of the rear (y 0.00 m), inside the 0.65 m stopping envelope at "
        "-0.50 m/s");
  CHECK_FALSE(Reflex(-0.5, {{1.2, 0.0}}).fired);  // ahead of the front while reversing
}

TEST_CASE("Side clearance: half width 0.6 m plus 0.10 m margin") {
  CHECK(Reflex(0.5, {{1.3, 0.69}}).fired);
  CHECK(Reflex(0.5, {{1.3, -0.69}}).fired);
  CHECK_FALSE(Reflex(0.5, {{1.3, 0.71}}).fired);
  CHECK_FALSE(Reflex(0.5, {{0.5, 0.65}}).fired);  // beside the body, not ahead of it
}

TEST_CASE("Zero speed or a stop command passes unchanged") {
  const ReflexResult still = Reflex(0.0, {{1.1, 0.0}});
  CHECK_FALSE(still.fired);
  CHECK(still.command == Drive(0.0));
  CHECK(still.envelope_length_m == 0.0);
  Command stop;  // default: stop
  CHECK(ApplySafetyReflex(stop, {{1.1, 0.0}}, VehicleParams{}, ReflexParams{}).command == stop);
}

TEST_CASE("The nearest intruding return is reported; ties go to the first") {
  const ReflexResult result = Reflex(0.5, {{1.5, 0.0}, {1.2, 0.3}, {1.2, -0.3}, {1.1, 2.0}});
  CHECK(result.fired);
  CHECK(result.nearest_point_base.x_m == 1.2);
  CHECK(result.nearest_point_base.y_m == 0.3);
  CHECK(result.gap_m == Approx(0.2));
}

TEST_CASE("Faster means a longer envelope") {
  CHECK_FALSE(Reflex(0.2, {{1.5, 0.0}}).fired);  // L(0.2) = 0.38 m
  CHECK(Reflex(0.5, {{1.5, 0.0}}).fired);        // L(0.5) = 0.65 m
}

TEST_CASE("ReflexParams::IsValid rejects negative margins") {
  ReflexParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.side_margin_m = -0.1;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "reflex.side_margin_m must be in [0, 5]");
}

}  // namespace
}  // namespace adit

namespace adit {
namespace {

TEST_CASE("The envelope follows the commanded arc") {
  Command turning_right;
  turning_right.speed_mps = 0.5;
  turning_right.curvature_inv_m = -0.5;  // a 2 m radius to the right
  turning_right.stop = false;
  // Straight ahead of the left front corner (inside the straight box): off the arc, which
  // has turned 0.3 m to the right by then.
  CHECK_FALSE(ApplySafetyReflex(turning_right, {{1.2, 0.62}}, VehicleParams{}, ReflexParams{}).fired);
  // On the arc 0.2 m past the bumper: (2 sin(0.6), -2 (1 - cos(0.6))) is 1.2 m along it.
  const ReflexResult on = ApplySafetyReflex(turning_right, {{2.0 * std::sin(0.6), -2.0 * (1.0 - std::cos(0.6))}},
                                            VehicleParams{}, ReflexParams{});
  CHECK(on.fired);
  CHECK(on.gap_m == Approx(0.2));
  // Backwards the same circle: behind and to the right is where it goes.
  turning_right.speed_mps = -0.5;
  CHECK(ApplySafetyReflex(turning_right, {{-2.0 * std::sin(0.6), -2.0 * (1.0 - std::cos(0.6))}}, VehicleParams{},
                          ReflexParams{}).fired);
  CHECK_FALSE(ApplySafetyReflex(turning_right, {{-1.2, 0.62}}, VehicleParams{}, ReflexParams{}).fired);
}

}  // namespace
}  // namespace adit
