// Tests of the safety reflex (control/safety_reflex.h) with hand-placed returns around the
// Groundhog defaults: 2 m long, 1.2 m wide, latency 0.2 s, braking 0.5 m/s^2, margins 0.05 m
// (closest approach to the body) and 0.30 m (front). At 0.5 m/s the stopping length is
// 0.5 * 0.2 + 0.5^2 / (2 * 0.5) + 0.3 = 0.65 m: driving straight, a return dead ahead fires
// when it is nearer the front than 0.65 + 0.05 m.
#include <catch2/catch.hpp>

#include "control/safety_reflex.h"

namespace adit {
namespace {

Command Drive(double speed_mps, double curvature_inv_m = 0.0) {
  Command command;
  command.speed_mps = speed_mps;
  command.curvature_inv_m = curvature_inv_m;
  command.stop = false;
  return command;
}

ReflexResult Reflex(const Command& command, std::vector<Point2> points) {
  return ApplySafetyReflex(command, points, VehicleParams{}, ReflexParams{});
}

// A straight wall along y = y_m from x = 1.0 m (the front bumper) to 4 m, every 2 cm: what
// the front laser sees of a passage's side ahead.
std::vector<Point2> WallAhead(double y_m) {
  std::vector<Point2> wall;
  for (int i = 0; i <= 150; ++i) wall.push_back(Point2{1.0 + 0.02 * i, y_m});
  return wall;
}

TEST_CASE("Stopping length: latency, braking and margin") {
  CHECK(StoppingLength(0.5, VehicleParams{}, ReflexParams{}) == Approx(0.65));
  CHECK(StoppingLength(-0.5, VehicleParams{}, ReflexParams{}) == Approx(0.65));
  CHECK(StoppingLength(0.0, VehicleParams{}, ReflexParams{}) == Approx(0.30));
  CHECK(StoppingLength(0.2, VehicleParams{}, ReflexParams{}) == Approx(0.04 + 0.04 + 0.30));
}

TEST_CASE("A return dead ahead inside the envelope stops the vehicle") {
  const ReflexResult result = Reflex(Drive(0.5, 0.1), {{1.68, 0.0}});
  CHECK(result.fired);
  CHECK(result.command.speed_mps == 0.0);
  CHECK(result.command.stop);
  CHECK(result.command.curvature_inv_m == 0.1);  // only the speed is the reflex's business
  CHECK(result.gap_m == Approx(0.68));
  CHECK(result.reason ==
        "return 0.68 m from the body (x 1.68, y 0.00 m) comes within 0.05 m of it driving the "
        "0.65 m stopping envelope at 0.50 m/s, curvature 0.10 1/m");
}

TEST_CASE("A return dead ahead just beyond the envelope does not") {
  const ReflexResult result = Reflex(Drive(0.5), {{1.72, 0.0}});
  CHECK_FALSE(result.fired);
  CHECK(result.command == Drive(0.5));
  CHECK(result.envelope_length_m == Approx(0.65));
}

TEST_CASE("Behind the vehicle is ignored driving forwards, and stops it reversing") {
  CHECK_FALSE(Reflex(Drive(0.5), {{-1.2, 0.0}}).fired);
  const ReflexResult reversing = Reflex(Drive(-0.5), {{-1.2, 0.0}});
  CHECK(reversing.fired);
  CHECK(reversing.command.speed_mps == 0.0);
  CHECK(reversing.gap_m == Approx(0.2));
  CHECK(reversing.reason.find("reversing") != std::string::npos);
  CHECK_FALSE(Reflex(Drive(-0.5), {{1.2, 0.0}}).fired);  // ahead of the front while reversing
}

TEST_CASE("A passage's walls 0.06 m beside the body do not stop a straight drive") {
  // The narrow_passage case: 1.5 m wide, vehicle 1.2 m, 0.03 m off centre.
  std::vector<Point2> walls = WallAhead(0.66);
  for (const Point2& p : WallAhead(-0.84)) walls.push_back(p);
  CHECK_FALSE(Reflex(Drive(0.5), walls).fired);
  // Nearer than the margin: it does.
  CHECK(Reflex(Drive(0.5), WallAhead(0.64)).fired);
}

TEST_CASE("Turning toward a wall alongside fires; turning away does not") {
  // Left (+y) is the turn to positive curvature.
  CHECK(Reflex(Drive(0.5, 0.5), WallAhead(0.70)).fired);
  CHECK_FALSE(Reflex(Drive(0.5, -0.5), WallAhead(0.70)).fired);
  CHECK_FALSE(Reflex(Drive(0.5, 0.0), WallAhead(0.70)).fired);
}

TEST_CASE("A sharp turn swings the rear corner out: a return beside the rear fires") {
  // Turning left on 1 m radius, the rear-right corner (-1, -0.6) moves to -y.
  const std::vector<Point2> beside_rear = {{-0.8, -0.70}};
  CHECK(Reflex(Drive(0.5, 1.0), beside_rear).fired);
  CHECK_FALSE(Reflex(Drive(0.5, 0.0), beside_rear).fired);
  CHECK_FALSE(Reflex(Drive(0.5, -1.0), beside_rear).fired);  // that turn swings it away
}

TEST_CASE("Zero speed or a stop command passes unchanged") {
  const ReflexResult still = Reflex(Drive(0.0), {{1.1, 0.0}});
  CHECK_FALSE(still.fired);
  CHECK(still.command == Drive(0.0));
  CHECK(still.envelope_length_m == 0.0);
  Command stop;  // default: stop
  CHECK(ApplySafetyReflex(stop, {{1.1, 0.0}}, VehicleParams{}, ReflexParams{}).command == stop);
}

TEST_CASE("The return met first along the arc is reported; ties go to the nearer, then the first") {
  const ReflexResult result = Reflex(Drive(0.5), {{1.5, 0.0}, {1.2, 0.3}, {1.2, -0.3}, {1.1, 2.0}});
  CHECK(result.fired);
  CHECK(result.nearest_point_base.x_m == 1.2);
  CHECK(result.nearest_point_base.y_m == 0.3);
  CHECK(result.gap_m == Approx(0.2));
}

TEST_CASE("Faster means a longer envelope") {
  CHECK_FALSE(Reflex(Drive(0.2), {{1.5, 0.0}}).fired);  // L(0.2) = 0.38 m, fires below 1.43 m
  CHECK(Reflex(Drive(0.5), {{1.5, 0.0}}).fired);        // L(0.5) = 0.65 m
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
