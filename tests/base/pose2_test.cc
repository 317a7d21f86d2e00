// Pose2 laws (manif style): Between(a, a) is the identity, a * a^-1 is the identity,
// composition is associative, angles wrap into [-pi, pi), at 0, 1e-8 and generic angles.
#include <catch2/catch.hpp>

#include <cmath>

#include "base/pose2.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool Near(const Pose2& a, const Pose2& b, double tol = 1e-12) {
  return std::fabs(a.x_m - b.x_m) < tol && std::fabs(a.y_m - b.y_m) < tol &&
         std::fabs(WrapAngle(a.yaw_rad - b.yaw_rad)) < tol;
}

}  // namespace

TEST_CASE("wrap angle lands in [-pi, pi)") {
  CHECK(WrapAngle(0.0) == 0.0);
  CHECK(WrapAngle(1e-8) == Approx(1e-8).margin(1e-20));
  CHECK(WrapAngle(kPi) == Approx(-kPi));
  CHECK(WrapAngle(3 * kPi / 2) == Approx(-kPi / 2));
  CHECK(WrapAngle(-3 * kPi / 2) == Approx(kPi / 2));
  CHECK(WrapAngle(101.0) == Approx(101.0 - 16 * 2 * kPi));
}

TEST_CASE("pose laws hold at zero, tiny and generic angles") {
  for (double yaw : {0.0, 1e-8, 0.7, -2.9, 3.1}) {
    const Pose2 a{1.5, -0.25, yaw};
    const Pose2 b{-3.0, 2.0, yaw * 0.5 + 0.3};
    const Pose2 c{0.1, 0.2, -1.0};
    CHECK(Near(Between(a, a), Pose2{}));
    CHECK(Near(a * a.Inverse(), Pose2{}));
    CHECK(Near(a.Inverse() * a, Pose2{}));
    CHECK(Near((a * b) * c, a * (b * c)));
    CHECK(Near(a * Between(a, b), b));
  }
}

TEST_CASE("a pose maps points from its frame into the parent frame") {
  const Pose2 T_map_base{2.0, 1.0, kPi / 2};
  const Point2 p = T_map_base * Point2{1.0, 0.0};
  CHECK(p.x_m == Approx(2.0));
  CHECK(p.y_m == Approx(2.0));
}

}  // namespace adit
