// A world from a floor-plan raster: white (255) pixels are free drift, black (0) pixels
// rock, extruded between a flat floor and a flat roof.
//
// Steps:
//   1. read the PNG as 8-bit grey; every pixel must be 0 or 255 (anything else is an
//      error naming the pixel), and no free pixel may touch the border (the world would
//      not be closed);
//   2. trace the boundary between free and rock pixels into closed loops of pixel edges
//      (free space on the left), keeping saddle corners where two loops touch;
//   3. simplify each loop by Douglas-Peucker with a tolerance of simplify_px (default one
//      pixel, so no wall strays more than a pixel from the raster's edge), which turns the
//      staircase of a slanted drift back into one straight wall: the corners of a digital
//      straight line lie on two parallel lines up to 1 px apart (1/sqrt(1+m^2) for slope
//      m), so a smaller tolerance keeps every step of a gently slanted drift;
//   4. scale to metres: pixel (col, row) covers x in [col, col+1] * res, y in
//      [H-row-1, H-row] * res, plus the origin -- y points up, rows go down.
// Errors read "FILE: why" or "FILE: pixel (x, y): why".
#pragma once

#include <cstdint>
#include <string>

#include "base/error.h"
#include "base/pose2.h"
#include "sim/png_image.h"
#include "sim/world.h"

namespace adit::sim {

struct FloorPlanParams {
  double resolution_m_per_px = 0.25;  // Bruceton raster: 0.25 m/px (fixtures/worlds/bruceton.md)
  double origin_x_m = 0.0;            // world x of the raster's left edge
  double origin_y_m = 0.0;            // world y of the raster's bottom edge
  double floor_z_m = 0.0;             // extrusion: the floor
  double ceiling_height_m = 2.2;      // extrusion: roof above floor; Bruceton entries ~2 m
  double simplify_px = 1.0;           // Douglas-Peucker tolerance, pixels (see step 3)
  double start_x_m = 0.0;             // vehicle start; must be on a free pixel
  double start_y_m = 0.0;
  double start_yaw_rad = 0.0;

  template <class V>
  void VisitFields(V& v) {
    v.Field("resolution_m_per_px", resolution_m_per_px, "m/px", "size of one raster pixel");
    v.Field("origin_x_m", origin_x_m, "m", "world x of the raster's left edge");
    v.Field("origin_y_m", origin_y_m, "m", "world y of the raster's bottom edge");
    v.Field("floor_z_m", floor_z_m, "m", "floor height of every free pixel");
    v.Field("ceiling_height_m", ceiling_height_m, "m", "roof height above the floor");
    v.Field("simplify_px", simplify_px, "px", "wall simplification tolerance (0: exact pixel edges)");
    v.Field("start_x_m", start_x_m, "m", "vehicle start x");
    v.Field("start_y_m", start_y_m, "m", "vehicle start y");
    v.Field("start_yaw_rad", start_yaw_rad, "rad", "vehicle start heading");
  }
  bool IsValid(std::string* why) const;
};

// Steps 1-3 on an image in memory; `source` names it in errors.
Outcome<WorldGeometry> FloorPlanGeometry(const Image& grey, const FloorPlanParams& params,
                                         const std::string& source);

// Reads the PNG at `path` and builds the World.
Outcome<World> LoadFloorPlan(const std::string& path, const FloorPlanParams& params,
                             const WorldParams& world_params = {});

// World coordinates of a pixel's centre.
Point2 PixelCenter(const FloorPlanParams& params, int image_height, int col, int row);

}  // namespace adit::sim
