// Tests of the safety reflex (control/safety_reflex.h) with hand-placed returns around the
// Groundhog defaults: 2 m long, 1.2 m wide, latency 0.2 s, braking 0.5 m/s^2, margins 0.15 m
// (side) and 0.30 m (front). At 0.5 m/s the stopping length is
// 0.5 * 0.2 + 0.5^2 / (2 * 0.5) + 0.3 = 0.65 m, so the envelope ahead is x in [1.00, 1.65] m,
// |y| <= 0.75 m; backwards it is x in [-1.65, -1.00] m.
#include <catch2/catch.hpp>

#include "control/safety_reflex.h"

namespace adit {
namespace {

Command Drive(double speed_mps) {
  Command command;
  command.speed_mps = speed_mps;
  command.curvature_inv_m = 0.1;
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
  CHECK(result.command.curvature_inv_m == 0.1);  // only the speed is the reflex's business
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

TEST_CASE("Side clearance: half width 0.6 m plus 0.15 m margin") {
  CHECK(Reflex(0.5, {{1.3, 0.74}}).fired);
  CHECK(Reflex(0.5, {{1.3, -0.74}}).fired);
  CHECK_FALSE(Reflex(0.5, {{1.3, 0.76}}).fired);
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
