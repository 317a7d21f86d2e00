// The CPU raster of 2-D maps: an occupancy grid (slam/occupancy_grid.h), a terrain map
// (terrain/terrain_map.h) or one heading layer of a C-space (plan/cspace.h) to an RGB
// picture with a fixed colour map, each cell a scale x scale block of pixels. Integers only
// from cell to colour (ramps by integer division), so the bytes are the same on every
// compiler and golden-testable (tests/render/map_raster_test.cc).
//
// Picture orientation is map_server's: row 0 is the largest y, column 0 the smallest x.
#pragma once

#include <cstdint>

#include "base/error.h"
#include "io/map_writers.h"
#include "plan/cspace.h"
#include "render/rgb_image.h"
#include "terrain/terrain_map.h"

namespace adit::render {

// Where a picture's pixels sit in the map frame: pixel (col, row) covers
// x in [origin_x_m + col * pixel_m, + pixel_m) and, counting rows from the bottom,
// y in [origin_y_m + (height - 1 - row) * pixel_m, + pixel_m).
struct MapFrame {
  int width = 0;
  int height = 0;
  double pixel_m = 1.0;
  double origin_x_m = 0.0;  // map-frame corner of the bottom-left pixel
  double origin_y_m = 0.0;

  // Continuous pixel coordinates of a map point (column right, row down), pixel centres at
  // +0.5: what overlays clip and draw with.
  double Col(double x_m) const { return (x_m - origin_x_m) / pixel_m; }
  double Row(double y_m) const { return height - (y_m - origin_y_m) / pixel_m; }
};

struct MapPicture {
  RgbImage image;
  MapFrame frame;
};

// The fixed colour map (docs/render.md has the legend).
namespace colours {
constexpr Rgb kUnknown{176, 186, 201};       // blue-grey: not observed, never "free"
constexpr Rgb kUntraversable{178, 34, 34};   // terrain: step or low roof
constexpr Rgb kTerrainCheap{64, 168, 80};    // terrain cost 0
constexpr Rgb kTerrainDear{238, 196, 40};    // terrain cost cost_max
constexpr Rgb kCollision{110, 20, 28};       // C-space: footprint hits a blocked cell
constexpr Rgb kCSpaceCheap{236, 240, 246};   // C-space cost 0
constexpr Rgb kCSpaceDear{36, 64, 150};      // C-space cost cost_norm
constexpr Rgb kTrajectory{0, 112, 224};
constexpr Rgb kStart{0, 160, 60};
constexpr Rgb kEnd{20, 20, 20};
constexpr Rgb kBlocked{230, 40, 20};
}  // namespace colours

// c0 + (c1 - c0) * num / den per channel, num clamped to [0, den]; integer division.
Rgb Ramp(Rgb c0, Rgb c1, std::int64_t num, std::int64_t den);

// Largest picture drawn, in pixels: bounds the memory a scale factor can ask for.
constexpr std::int64_t kPixelsMax = 1 << 26;

// Occupancy grey 0..255 as grey, except 205 (kPixelUnknown) which is colours::kUnknown.
Outcome<MapPicture> RasterOccupancy(const GridImage& grid, int scale);

// Unknown, untraversable, or a green-to-yellow ramp over cost / cost_max.
Outcome<MapPicture> RasterTerrain(const terrain::TerrainMap& map, std::int64_t cost_max, int scale);

// Heading layer `heading` (any heading index; the C-space folds it, plan/cspace.h):
// collision dark red, otherwise a white-to-blue ramp over cost / cost_norm.
Outcome<MapPicture> RasterCSpace(const plan::CSpace& cspace, std::int64_t heading, int scale);

}  // namespace adit::render
