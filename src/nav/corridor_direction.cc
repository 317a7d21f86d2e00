#include "nav/corridor_direction.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace adit::nav {

bool CorridorParams::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(window_m > 0.0 && std::isfinite(window_m))) return fail("window_m must be > 0");
  if (!(span_m_min > 0.0 && span_m_min <= window_m)) return fail("span_m_min must be in (0, window_m]");
  return true;
}

std::optional<double> EstimateCorridorYaw(const std::vector<Point2>& positions, const CorridorParams& params) {
  if (positions.size() < 2) return std::nullopt;
  // 1. Walk back from the newest until window_m of path length.
  std::size_t first = positions.size() - 1;
  double length_m = 0.0;
  while (first > 0 && length_m < params.window_m) {
    length_m += std::hypot(positions[first].x_m - positions[first - 1].x_m, positions[first].y_m - positions[first - 1].y_m);
    --first;
  }
  const Point2& oldest = positions[first];
  const Point2& newest = positions.back();
  const double dx_m = newest.x_m - oldest.x_m, dy_m = newest.y_m - oldest.y_m;
  if (std::hypot(dx_m, dy_m) < params.span_m_min) return std::nullopt;  // 2.
  // 3. Principal axis, about the mean (positions relative to the oldest: no cancellation).
  const double n = static_cast<double>(positions.size() - first);
  double mx = 0.0, my = 0.0;
  for (std::size_t i = first; i < positions.size(); ++i) {
    mx += positions[i].x_m - oldest.x_m;
    my += positions[i].y_m - oldest.y_m;
  }
  mx /= n;
  my /= n;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (std::size_t i = first; i < positions.size(); ++i) {
    const Eigen::Vector2d d(positions[i].x_m - oldest.x_m - mx, positions[i].y_m - oldest.y_m - my);
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
  Eigen::Vector2d axis = solver.eigenvectors().col(1);  // eigenvalues ascend
  // 4. Along the motion.
  if (axis.x() * dx_m + axis.y() * dy_m < 0.0) axis = -axis;
  return std::atan2(axis.y(), axis.x());
}

}  // namespace adit::nav
