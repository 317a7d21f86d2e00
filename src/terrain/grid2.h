// A dense row-major 2-D grid of cells in the map frame: cell (ix, iy) covers
// [origin_x_m + ix * cell_m, origin_x_m + (ix + 1) * cell_m) and likewise in y, so its centre
// is at origin + (i + 0.5) * cell_m. Row-major (index = iy * width + ix) because every
// consumer here (terrain regions, row prefix sums of the C-space) walks along x.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "base/check.h"

namespace adit::terrain {

template <class T>
class Grid2 {
 public:
  Grid2() = default;
  Grid2(int width, int height, double cell_m, double origin_x_m, double origin_y_m, const T& fill)
      : width_(width), height_(height), cell_m_(cell_m), origin_x_m_(origin_x_m),
        origin_y_m_(origin_y_m), cells_(static_cast<std::size_t>(width) * height, fill) {
    ADIT_CHECK(width >= 0 && height >= 0 && cell_m > 0);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  double cell_m() const { return cell_m_; }
  double origin_x_m() const { return origin_x_m_; }
  double origin_y_m() const { return origin_y_m_; }
  std::size_t size() const { return cells_.size(); }

  bool Contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }
  std::size_t Index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix);
  }
  const T& At(int ix, int iy) const { ADIT_CHECK(Contains(ix, iy)); return cells_[Index(ix, iy)]; }
  T& At(int ix, int iy) { ADIT_CHECK(Contains(ix, iy)); return cells_[Index(ix, iy)]; }
  const T& operator[](std::size_t i) const { return cells_[i]; }
  T& operator[](std::size_t i) { return cells_[i]; }

  // The cell containing map point (x_m, y_m); false when outside the grid or not finite.
  bool CellOf(double x_m, double y_m, int* ix, int* iy) const {
    const double fx = std::floor((x_m - origin_x_m_) / cell_m_);
    const double fy = std::floor((y_m - origin_y_m_) / cell_m_);
    if (!(fx >= 0 && fy >= 0 && fx < width_ && fy < height_)) return false;
    *ix = static_cast<int>(fx);
    *iy = static_cast<int>(fy);
    return true;
  }
  double CenterX(int ix) const { return origin_x_m_ + (ix + 0.5) * cell_m_; }
  double CenterY(int iy) const { return origin_y_m_ + (iy + 0.5) * cell_m_; }

 private:
  int width_ = 0;
  int height_ = 0;
  double cell_m_ = 1.0;
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
  std::vector<T> cells_;
};

}  // namespace adit::terrain
