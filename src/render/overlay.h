// Drawing on a map picture in map coordinates: a trajectory as a polyline and markers (start,
// end, where the robot was blocked). Each segment is clipped to the picture (Liang-Barsky),
// rounded to pixel centres once, then walked with integer Bresenham steps, so the pixels
// touched are the same on every compiler; non-finite points break the line, never crash.
#pragma once

#include <vector>

#include "render/map_raster.h"

namespace adit::render {

struct PointXY {
  double x_m = 0.0;
  double y_m = 0.0;
};

enum class MarkerShape { kDisc, kSquare, kCross };

// Draws the polyline through `points_m` with a line thickness_px wide (>= 1).
void DrawPolyline(const std::vector<PointXY>& points_m, Rgb colour, int thickness_px, MapPicture* picture);

// A marker of radius_px (>= 1) centred on a map point; drawn partly when near the edge.
void DrawMarker(PointXY at_m, MarkerShape shape, int radius_px, Rgb colour, MapPicture* picture);

// Integer pixel line from (x0, y0) to (x1, y1), both ends included, a disc of radius_px at
// each step (0: single pixels).
void DrawPixelLine(int x0, int y0, int x1, int y1, int radius_px, Rgb colour, RgbImage* image);

}  // namespace adit::render
