#include "base/pose2.h"

namespace adit {

double WrapAngle(double angle_rad) {
  constexpr double kPi = 3.14159265358979323846;
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

Pose2 Pose2::operator*(const Pose2& other) const {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  return Pose2{x_m + c * other.x_m - s * other.y_m, y_m + s * other.x_m + c * other.y_m,
               WrapAngle(yaw_rad + other.yaw_rad)};
}

Point2 Pose2::operator*(const Point2& point) const {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  return Point2{x_m + c * point.x_m - s * point.y_m, y_m + s * point.x_m + c * point.y_m};
}

Pose2 Pose2::Inverse() const {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  return Pose2{-(c * x_m + s * y_m), -(-s * x_m + c * y_m), WrapAngle(-yaw_rad)};
}

Pose2 Between(const Pose2& a, const Pose2& b) { return a.Inverse() * b; }

Pose2 MoveAlongArc(const Pose2& pose, double s, double k) {
  const double th = pose.yaw_rad, dth = s * k;
  double fx, fy;  // displacement in the frame of the start heading
  if (std::abs(dth) < 1e-6) {
    // Series of sin(dth)/k and (1 - cos(dth))/k: error below 1e-19 m for |dth| < 1e-6.
    fx = s * (1.0 - dth * dth / 6.0);
    fy = s * (dth / 2.0 - dth * dth * dth / 24.0);
  } else {
    // (1 - cos) written as 2 sin^2(dth/2): no cancellation for small turns.
    const double half = std::sin(0.5 * dth);
    fx = std::sin(dth) / k;
    fy = 2.0 * half * half / k;
  }
  return Pose2{pose.x_m + std::cos(th) * fx - std::sin(th) * fy, pose.y_m + std::sin(th) * fx + std::cos(th) * fy,
               WrapAngle(th + dth)};
}

}  // namespace adit
