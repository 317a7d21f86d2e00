// A small line chart as an RGB picture: the report's gas readings against distance. Axes
// start at zero when the data are non-negative, end at a "nice" multiple of a 1-2-5 step,
// carry gridlines and 3 x 5 pixel labels at each step, and dashed horizontal lines mark
// given levels (the methane warning and retreat thresholds). Pixel positions are rounded
// from doubles once (IEEE, no contraction), lines walked in integers.
#pragma once

#include <vector>

#include "base/error.h"
#include "render/rgb_image.h"

namespace adit::render {

struct ChartSeries {
  std::vector<double> x;
  std::vector<double> y;  // same length as x; non-finite pairs are skipped
  Rgb colour{200, 60, 20};
};

struct ChartParams {
  int width_px = 720;
  int height_px = 240;
  std::vector<double> y_levels;    // dashed lines across (thresholds)
  Rgb level_colour{200, 40, 40};
};

struct Chart {
  RgbImage image;
  double x_min = 0.0, x_max = 1.0, x_step = 1.0;
  double y_min = 0.0, y_max = 1.0, y_step = 1.0;
};

// An error when no series has a finite point or the size is below 120 x 80 or above 4096.
Outcome<Chart> LineChart(const std::vector<ChartSeries>& series, const ChartParams& params);

// The 1-2-5 step that divides `span` into at most `divisions_max` parts (span > 0).
double NiceStep(double span, int divisions_max);

}  // namespace adit::render
