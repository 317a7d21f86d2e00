#include "render/map_raster.h"

#include <algorithm>
#include <string>

namespace adit::render {
namespace {

std::uint8_t RampChannel(int c0, int c1, std::int64_t num, std::int64_t den) {
  return static_cast<std::uint8_t>(c0 + (c1 - c0) * num / den);
}

Status CheckSize(int width, int height, int scale, const char* what) {
  if (width <= 0 || height <= 0) return Error{std::string(what) + ": the map has no cells"};
  if (scale < 1 || scale > 64) return Error{std::string(what) + ": scale " + std::to_string(scale) + " is not in 1..64"};
  const std::int64_t pixels = std::int64_t{width} * height * scale * scale;
  if (pixels > kPixelsMax) {
    return Error{std::string(what) + ": " + std::to_string(pixels) + " pixels exceed the limit of " +
                 std::to_string(kPixelsMax)};
  }
  return std::nullopt;
}

// Paints cell (ix, iy) of a grid whose row iy = 0 is the smallest y.
void PaintCell(int ix, int iy, int grid_height, int scale, Rgb colour, RgbImage* image) {
  const int row0 = (grid_height - 1 - iy) * scale;
  for (int r = 0; r < scale; ++r) {
    for (int c = 0; c < scale; ++c) image->Set(ix * scale + c, row0 + r, colour);
  }
}

MapPicture Blank(int width, int height, int scale, double cell_m, double origin_x_m, double origin_y_m) {
  MapPicture picture;
  picture.image = RgbImage(width * scale, height * scale, colours::kUnknown);
  picture.frame = {width * scale, height * scale, cell_m / scale, origin_x_m, origin_y_m};
  return picture;
}

}  // namespace

Rgb Ramp(Rgb c0, Rgb c1, std::int64_t num, std::int64_t den) {
  if (den <= 0) return c0;
  num = std::clamp<std::int64_t>(num, 0, den);
  return {RampChannel(c0.r, c1.r, num, den), RampChannel(c0.g, c1.g, num, den), RampChannel(c0.b, c1.b, num, den)};
}

Outcome<MapPicture> RasterOccupancy(const GridImage& grid, int scale) {
  if (Status s = CheckSize(grid.width, grid.height, scale, "occupancy raster")) return *s;
  if (grid.pixels.size() != static_cast<std::size_t>(grid.width) * grid.height) {
    return Error{"occupancy raster: pixel buffer does not match width x height"};
  }
  MapPicture picture = Blank(grid.width, grid.height, scale, grid.resolution_m, grid.origin_x_m, grid.origin_y_m);
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width; ++col) {
      const std::uint8_t v = grid.pixels[static_cast<std::size_t>(row) * grid.width + col];
      const Rgb colour = v == kPixelUnknown ? colours::kUnknown : Rgb{v, v, v};
      PaintCell(col, grid.height - 1 - row, grid.height, scale, colour, &picture.image);
    }
  }
  return picture;
}

Outcome<MapPicture> RasterTerrain(const terrain::TerrainMap& map, std::int64_t cost_max, int scale) {
  const terrain::Grid2<terrain::TerrainCell>& cells = map.cells;
  if (Status s = CheckSize(cells.width(), cells.height(), scale, "terrain raster")) return *s;
  if (cost_max <= 0) return Error{"terrain raster: cost_max " + std::to_string(cost_max) + " is not positive"};
  MapPicture picture = Blank(cells.width(), cells.height(), scale, cells.cell_m(), cells.origin_x_m(), cells.origin_y_m());
  for (int iy = 0; iy < cells.height(); ++iy) {
    for (int ix = 0; ix < cells.width(); ++ix) {
      const terrain::TerrainCell& cell = cells.At(ix, iy);
      Rgb colour = colours::kUnknown;
      if (cell.state == terrain::CellState::kUntraversable) colour = colours::kUntraversable;
      if (cell.state == terrain::CellState::kTraversable) {
        colour = Ramp(colours::kTerrainCheap, colours::kTerrainDear, cell.cost, cost_max);
      }
      PaintCell(ix, iy, cells.height(), scale, colour, &picture.image);
    }
  }
  return picture;
}

Outcome<MapPicture> RasterCSpace(const plan::CSpace& cspace, std::int64_t heading, int scale) {
  if (Status s = CheckSize(cspace.width, cspace.height, scale, "C-space raster")) return *s;
  if (cspace.layers() <= 0) return Error{"C-space raster: the C-space has no heading layers"};
  if (heading < 0 || heading >= cspace.headings) {
    return Error{"C-space raster: heading " + std::to_string(heading) + " is not in 0.." +
                 std::to_string(cspace.headings - 1)};
  }
  const std::size_t cells = static_cast<std::size_t>(cspace.width) * cspace.height;
  if (cspace.cost.size() != cells * static_cast<std::size_t>(cspace.layers())) {
    return Error{"C-space raster: cost buffer does not match layers x height x width"};
  }
  MapPicture picture = Blank(cspace.width, cspace.height, scale, cspace.cell_m, cspace.origin_x_m, cspace.origin_y_m);
  const std::int64_t norm = std::max<std::int64_t>(cspace.cost_norm, 1);
  for (int iy = 0; iy < cspace.height; ++iy) {
    for (int ix = 0; ix < cspace.width; ++ix) {
      const std::uint32_t cost = cspace.At(heading, ix, iy);
      const Rgb colour = cost == plan::kInfinite ? colours::kCollision
                                                 : Ramp(colours::kCSpaceCheap, colours::kCSpaceDear, cost, norm);
      PaintCell(ix, iy, cspace.height, scale, colour, &picture.image);
    }
  }
  return picture;
}

}  // namespace adit::render
