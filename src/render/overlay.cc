#include "render/overlay.h"

#include <cmath>
#include <cstdlib>

namespace adit::render {
namespace {

void Stamp(int x, int y, int radius_px, Rgb colour, RgbImage* image) {
  for (int dy = -radius_px; dy <= radius_px; ++dy) {
    for (int dx = -radius_px; dx <= radius_px; ++dx) {
      if (dx * dx + dy * dy <= radius_px * radius_px) image->Set(x + dx, y + dy, colour);
    }
  }
}

// Liang-Barsky: clips the segment (x0,y0)-(x1,y1) to [lo, hi_x] x [lo, hi_y]; false when
// nothing is left.
bool Clip(double lo, double hi_x, double hi_y, double* x0, double* y0, double* x1, double* y1) {
  const double dx = *x1 - *x0, dy = *y1 - *y0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {*x0 - lo, hi_x - *x0, *y0 - lo, hi_y - *y0};
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      if (t > t1) return false;
      if (t > t0) t0 = t;
    } else {
      if (t < t0) return false;
      if (t < t1) t1 = t;
    }
  }
  const double ax = *x0 + t0 * dx, ay = *y0 + t0 * dy;
  const double bx = *x0 + t1 * dx, by = *y0 + t1 * dy;
  *x0 = ax;
  *y0 = ay;
  *x1 = bx;
  *y1 = by;
  return true;
}

}  // namespace

void DrawPixelLine(int x0, int y0, int x1, int y1, int radius_px, Rgb colour, RgbImage* image) {
  const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
  const int dy = -std::abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    Stamp(x0, y0, radius_px, colour, image);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void DrawPolyline(const std::vector<PointXY>& points_m, Rgb colour, int thickness_px, MapPicture* picture) {
  const MapFrame& f = picture->frame;
  const int radius_px = thickness_px > 1 ? thickness_px / 2 : 0;
  const double margin = radius_px + 1.0;
  for (std::size_t i = 1; i < points_m.size(); ++i) {
    double x0 = f.Col(points_m[i - 1].x_m), y0 = f.Row(points_m[i - 1].y_m);
    double x1 = f.Col(points_m[i].x_m), y1 = f.Row(points_m[i].y_m);
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) continue;
    if (!Clip(-margin, f.width + margin, f.height + margin, &x0, &y0, &x1, &y1)) continue;
    DrawPixelLine(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)), static_cast<int>(std::floor(x1)),
                  static_cast<int>(std::floor(y1)), radius_px, colour, &picture->image);
  }
  if (points_m.size() == 1) DrawMarker(points_m[0], MarkerShape::kDisc, radius_px > 0 ? radius_px : 1, colour, picture);
}

void DrawMarker(PointXY at_m, MarkerShape shape, int radius_px, Rgb colour, MapPicture* picture) {
  const MapFrame& f = picture->frame;
  const double col = f.Col(at_m.x_m), row = f.Row(at_m.y_m);
  if (radius_px < 1) radius_px = 1;
  const double reach = radius_px + 1.0;
  if (!(col >= -reach && row >= -reach && col <= f.width + reach && row <= f.height + reach)) return;  // NaN too
  const int cx = static_cast<int>(std::floor(col)), cy = static_cast<int>(std::floor(row));
  RgbImage* image = &picture->image;
  switch (shape) {
    case MarkerShape::kDisc:
      Stamp(cx, cy, radius_px, colour, image);
      break;
    case MarkerShape::kSquare:
      for (int dy = -radius_px; dy <= radius_px; ++dy) {
        for (int dx = -radius_px; dx <= radius_px; ++dx) {
          if (std::abs(dx) == radius_px || std::abs(dy) == radius_px) image->Set(cx + dx, cy + dy, colour);
        }
      }
      break;
    case MarkerShape::kCross:
      DrawPixelLine(cx - radius_px, cy - radius_px, cx + radius_px, cy + radius_px, radius_px / 4, colour, image);
      DrawPixelLine(cx - radius_px, cy + radius_px, cx + radius_px, cy - radius_px, radius_px / 4, colour, image);
      break;
  }
}

}  // namespace adit::render
