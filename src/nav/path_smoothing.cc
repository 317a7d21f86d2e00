#include "nav/path_smoothing.h"

#include <algorithm>
#include <cstddef>

namespace adit::nav {

std::vector<Point2> SmoothPath(const std::vector<Point2>& path, int half_window) {
  const int n = static_cast<int>(path.size());
  std::vector<Point2> smoothed = path;
  for (int i = 1; i + 1 < n; ++i) {
    const int w = std::min({half_window, i, n - 1 - i});
    double x_m = 0.0, y_m = 0.0;
    for (int j = i - w; j <= i + w; ++j) {
      x_m += path[static_cast<std::size_t>(j)].x_m;
      y_m += path[static_cast<std::size_t>(j)].y_m;
    }
    smoothed[static_cast<std::size_t>(i)] = Point2{x_m / (2 * w + 1), y_m / (2 * w + 1)};
  }
  return smoothed;
}

}  // namespace adit::nav
