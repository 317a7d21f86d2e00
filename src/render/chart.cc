#include "render/chart.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "render/overlay.h"
#include "render/tiny_font.h"

namespace adit::render {
namespace {

constexpr Rgb kPaper{255, 255, 255};
constexpr Rgb kGrid{225, 228, 232};
constexpr Rgb kAxis{60, 60, 60};
constexpr int kScale = 2;                 // font pixel size
constexpr int kLeft = 56, kRight = 12, kTop = 10, kBottom = 26;

struct Range {
  double lo, hi, step;
};

// [0 or the lowest value, the highest value or level], widened to step multiples.
Range AxisRange(double lo, double hi, int divisions_max) {
  if (lo > 0.0) lo = 0.0;
  if (!(hi > lo)) hi = lo + 1.0;
  const double step = NiceStep(hi - lo, divisions_max);
  return {std::floor(lo / step) * step, std::ceil(hi / step) * step, step};
}

std::string Label(double value, double step) {
  const int decimals = step >= 1.0 ? 0 : step >= 0.1 ? 1 : step >= 0.01 ? 2 : 3;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value == 0.0 ? 0.0 : value);
  return buffer;
}

}  // namespace

double NiceStep(double span, int divisions_max) {
  double unit = 1e-9;
  while (unit * 10.0 * divisions_max < span) unit *= 10.0;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (unit * m * divisions_max >= span) return unit * m;
  }
  return unit * 10.0;
}

Outcome<Chart> LineChart(const std::vector<ChartSeries>& series, const ChartParams& params) {
  if (params.width_px < 120 || params.height_px < 80 || params.width_px > 4096 || params.height_px > 4096) {
    return Error{"chart: size " + std::to_string(params.width_px) + " x " + std::to_string(params.height_px) +
                 " is not within 120 x 80 .. 4096 x 4096"};
  }
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const ChartSeries& s : series) {
    if (s.x.size() != s.y.size()) return Error{"chart: a series has different numbers of x and y values"};
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x_lo = std::fmin(x_lo, s.x[i]);
      x_hi = std::fmax(x_hi, s.x[i]);
      y_lo = std::fmin(y_lo, s.y[i]);
      y_hi = std::fmax(y_hi, s.y[i]);
    }
  }
  if (!(x_lo <= x_hi)) return Error{"chart: no finite points to draw"};
  for (double level : params.y_levels) {
    if (std::isfinite(level)) y_hi = std::fmax(y_hi, level);
  }
  const Range xr = AxisRange(x_lo, x_hi, 10), yr = AxisRange(y_lo, y_hi, 5);
  Chart chart{RgbImage(params.width_px, params.height_px, kPaper), xr.lo, xr.hi, xr.step, yr.lo, yr.hi, yr.step};
  RgbImage& image = chart.image;
  const int plot_w = params.width_px - kLeft - kRight, plot_h = params.height_px - kTop - kBottom;
  auto px = [&](double x) { return kLeft + static_cast<int>(std::lround((x - xr.lo) / (xr.hi - xr.lo) * plot_w)); };
  auto py = [&](double y) { return kTop + plot_h - static_cast<int>(std::lround((y - yr.lo) / (yr.hi - yr.lo) * plot_h)); };
  const int x_ticks = static_cast<int>(std::lround((xr.hi - xr.lo) / xr.step));
  const int y_ticks = static_cast<int>(std::lround((yr.hi - yr.lo) / yr.step));
  for (int i = 0; i <= x_ticks; ++i) {
    const double x = xr.lo + i * xr.step;
    DrawPixelLine(px(x), kTop, px(x), kTop + plot_h, 0, kGrid, &image);
    const std::string label = Label(x, xr.step);
    DrawText(label, px(x) - TextWidth(label, kScale) / 2, kTop + plot_h + 6, kScale, kAxis, &image);
  }
  for (int i = 0; i <= y_ticks; ++i) {
    const double y = yr.lo + i * yr.step;
    DrawPixelLine(kLeft, py(y), kLeft + plot_w, py(y), 0, kGrid, &image);
    const std::string label = Label(y, yr.step);
    DrawText(label, kLeft - 6 - TextWidth(label, kScale), py(y) - kGlyphHeight * kScale / 2, kScale, kAxis, &image);
  }
  DrawPixelLine(kLeft, kTop, kLeft, kTop + plot_h, 0, kAxis, &image);
  DrawPixelLine(kLeft, kTop + plot_h, kLeft + plot_w, kTop + plot_h, 0, kAxis, &image);
  for (double level : params.y_levels) {
    if (!std::isfinite(level)) continue;
    for (int x = kLeft; x <= kLeft + plot_w; x += 8) DrawPixelLine(x, py(level), x + 3, py(level), 0, params.level_colour, &image);
  }
  for (const ChartSeries& s : series) {
    bool have_last = false;
    int last_x = 0, last_y = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        have_last = false;
        continue;
      }
      const int x = px(s.x[i]), y = py(s.y[i]);
      if (have_last) DrawPixelLine(last_x, last_y, x, y, 0, s.colour, &image);
      if (!have_last) image.Set(x, y, s.colour);
      last_x = x;
      last_y = y;
      have_last = true;
    }
  }
  return chart;
}

}  // namespace adit::render
