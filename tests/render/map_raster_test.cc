// The CPU raster: orientation (row 0 is the largest y), the fixed colour map cell by cell on
// hand-built occupancy, terrain and C-space maps, the overlays (ends, clipping, non-finite
// points), bad sizes, and the PNG bytes of each picture against golden/render/ -- the
// golden catches any change of colour map, orientation, overlay or encoder settings.
#include <catch2/catch.hpp>
#include <cmath>

#include "golden_png.h"
#include "render/chart.h"
#include "render/map_raster.h"
#include "render/overlay.h"
#include "render/png_rgb.h"

namespace adit::render {
namespace {

// 40 x 30 cells of 0.1 m: unknown around, a free room with occupied walls, one grey cell.
GridImage Room() {
  GridImage g;
  g.width = 40;
  g.height = 30;
  g.resolution_m = 0.1;
  g.origin_x_m = -2.0;
  g.origin_y_m = -1.5;
  g.pixels.assign(40 * 30, kPixelUnknown);
  for (int row = 5; row < 25; ++row) {
    for (int col = 5; col < 35; ++col) {
      const bool wall = row == 5 || row == 24 || col == 5 || col == 34;
      g.pixels[row * 40 + col] = wall ? kPixelOccupied : kPixelFree;
    }
  }
  g.pixels[10 * 40 + 20] = 128;
  return g;
}

terrain::TerrainMap Terrain() {
  terrain::TerrainMap map;
  map.cells = terrain::Grid2<terrain::TerrainCell>(8, 6, 0.5, 0.0, 0.0, terrain::TerrainCell{});
  for (int iy = 1; iy < 5; ++iy) {
    for (int ix = 1; ix < 7; ++ix) {
      terrain::TerrainCell& c = map.cells.At(ix, iy);
      c.state = terrain::CellState::kTraversable;
      c.cost = static_cast<std::int32_t>((ix - 1) * 20);
    }
  }
  map.cells.At(6, 4).state = terrain::CellState::kUntraversable;
  map.cells.At(6, 4).cost = 0;
  return map;
}

plan::CSpace CSpace() {
  plan::CSpace c;
  c.headings = 4;
  c.width = 5;
  c.height = 4;
  c.cell_m = 0.25;
  c.cost_norm = 400;
  c.cost.assign(2 * 4 * 5, 0);
  for (int i = 0; i < 20; ++i) {
    c.cost[i] = static_cast<std::uint32_t>(i * 20);       // layer 0
    c.cost[20 + i] = static_cast<std::uint32_t>(400 - i * 20);  // layer 1
  }
  c.cost[3] = plan::kInfinite;
  return c;
}

std::string Png(const RgbImage& image) {
  Outcome<std::string> png = RgbPngBytes(image);
  REQUIRE(png.ok());
  return png.value();
}

TEST_CASE("occupancy raster keeps map_server orientation and the colour map") {
  Outcome<MapPicture> p = RasterOccupancy(Room(), 2);
  REQUIRE(p.ok());
  const RgbImage& im = p.value().image;
  CHECK(im.width == 80);
  CHECK(im.height == 60);
  CHECK(im.At(0, 0) == colours::kUnknown);
  CHECK(im.At(10, 10) == Rgb{0, 0, 0});          // wall corner, grid row 5, col 5
  CHECK(im.At(13, 13) == Rgb{254, 254, 254});    // free
  CHECK(im.At(40, 20) == Rgb{128, 128, 128});    // grid row 10, col 20: grey kept
  CHECK(im.At(41, 21) == Rgb{128, 128, 128});
  CHECK(p.value().frame.pixel_m == Approx(0.05));
  // The map point of grid row 10 col 20's centre lands on that cell's pixels.
  const double x = -2.0 + 20.5 * 0.1, y = -1.5 + (30 - 10 - 0.5) * 0.1;
  CHECK(static_cast<int>(p.value().frame.Col(x)) == 41);
  CHECK(static_cast<int>(p.value().frame.Row(y)) == 21);
}

TEST_CASE("terrain raster: unknown, untraversable, cost ramp; cell (0, 0) bottom-left") {
  Outcome<MapPicture> p = RasterTerrain(Terrain(), 100, 1);
  REQUIRE(p.ok());
  const RgbImage& im = p.value().image;
  REQUIRE(im.width == 8);
  REQUIRE(im.height == 6);
  CHECK(im.At(0, 5) == colours::kUnknown);        // cell (0, 0)
  CHECK(im.At(1, 4) == colours::kTerrainCheap);   // cell (1, 1), cost 0
  CHECK(im.At(6, 4) == colours::kTerrainDear);    // cell (6, 1), cost 100
  CHECK(im.At(6, 1) == colours::kUntraversable);  // cell (6, 4)
  CHECK(im.At(3, 4) == Rgb{133, 179, 64});        // cost 40: 64 + 174*40/100, 168 + 28*40/100, 80 - 40*40/100
}

TEST_CASE("C-space raster: layer folding, collision, ramp") {
  Outcome<MapPicture> p0 = RasterCSpace(CSpace(), 0, 1);
  Outcome<MapPicture> p2 = RasterCSpace(CSpace(), 2, 1);  // heading 2 reads layer 0
  Outcome<MapPicture> p1 = RasterCSpace(CSpace(), 1, 1);
  REQUIRE(p0.ok());
  REQUIRE(p1.ok());
  REQUIRE(p2.ok());
  CHECK(p0.value().image.rgb == p2.value().image.rgb);
  CHECK(p0.value().image.rgb != p1.value().image.rgb);
  CHECK(p0.value().image.At(3, 3) == colours::kCollision);    // cell (3, 0)
  CHECK(p0.value().image.At(0, 3) == colours::kCSpaceCheap);  // cost 0
  CHECK(p1.value().image.At(0, 3) == colours::kCSpaceDear);   // cost 400 = cost_norm
  CHECK_FALSE(RasterCSpace(CSpace(), 4, 1).ok());
  CHECK_FALSE(RasterCSpace(CSpace(), -1, 1).ok());
}

TEST_CASE("raster size errors name the problem") {
  GridImage empty;
  CHECK(RasterOccupancy(empty, 1).error().message.find("no cells") != std::string::npos);
  CHECK(RasterOccupancy(Room(), 0).error().message.find("scale") != std::string::npos);
  GridImage huge = Room();
  huge.width = 1 << 14;
  huge.height = 1 << 14;
  CHECK(RasterOccupancy(huge, 1).error().message.find("exceed") != std::string::npos);
  CHECK_FALSE(RasterTerrain(Terrain(), 0, 1).ok());
}

TEST_CASE("polyline: ends drawn, clipped far outside, non-finite points skipped") {
  MapPicture p = RasterOccupancy(Room(), 1).value();
  const Rgb red{255, 0, 0};
  // A row through cell centres at y = 0.05 (grid row 14 from the top).
  DrawPolyline({{-1.95, 0.05}, {-1.05, 0.05}}, red, 1, &p);
  CHECK(p.image.At(0, 14) == red);
  CHECK(p.image.At(9, 14) == red);
  CHECK(p.image.At(10, 14) != red);
  CHECK(p.image.At(5, 13) != red);
  // From far outside across the whole picture: every column of row 2 is drawn.
  DrawPolyline({{-1e12, 1.25}, {1e12, 1.25}}, red, 1, &p);
  int drawn = 0;
  for (int x = 0; x < p.image.width; ++x) drawn += p.image.At(x, 2) == red;
  CHECK(drawn == p.image.width);
  const std::vector<std::uint8_t> before = p.image.rgb;
  DrawPolyline({{NAN, 0.0}, {0.0, 0.0}, {INFINITY, 1.0}}, red, 3, &p);
  DrawMarker({NAN, NAN}, MarkerShape::kCross, 4, red, &p);
  CHECK(p.image.rgb == before);
}

TEST_CASE("golden PNG bytes of the raster pictures") {
  MapPicture occupancy = RasterOccupancy(Room(), 4).value();
  const std::vector<PointXY> path = {{-1.2, -0.7}, {0.0, -0.7}, {0.4, 0.1}, {1.2, 0.8}};
  DrawPolyline(path, colours::kTrajectory, 3, &occupancy);
  DrawMarker(path.front(), MarkerShape::kDisc, 4, colours::kStart, &occupancy);
  DrawMarker(path.back(), MarkerShape::kSquare, 4, colours::kEnd, &occupancy);
  DrawMarker({0.4, 0.1}, MarkerShape::kCross, 5, colours::kBlocked, &occupancy);
  CHECK(testing::CompareGolden("occupancy_overlay.png", Png(occupancy.image)) == "");
  CHECK(testing::CompareGolden("terrain.png", Png(RasterTerrain(Terrain(), 100, 8).value().image)) == "");
  CHECK(testing::CompareGolden("cspace.png", Png(RasterCSpace(CSpace(), 1, 8).value().image)) == "");
  ChartSeries gas;
  for (int i = 0; i <= 94; ++i) {
    gas.x.push_back(i);
    // A rise to 1.6 % at 77 m and a fall (a parabola: no libm, so the same on every build).
    gas.y.push_back(i < 60 ? 0.02 * i / 1.2 : 1.6 - 0.6 * (i - 77) * (i - 77) / 289.0);
  }
  ChartParams params;
  params.y_levels = {1.0, 1.5};
  Outcome<Chart> chart = LineChart({gas}, params);
  REQUIRE(chart.ok());
  CHECK(chart.value().x_max == 100.0);
  CHECK(chart.value().y_step == Approx(0.5));
  CHECK(testing::CompareGolden("gas_chart.png", Png(chart.value().image)) == "");
}

TEST_CASE("chart: 1-2-5 steps and errors") {
  CHECK(NiceStep(94.0, 10) == Approx(10.0));
  CHECK(NiceStep(1.6, 5) == Approx(0.5));
  CHECK(NiceStep(3.0, 5) == Approx(1.0));
  CHECK(NiceStep(0.07, 5) == Approx(0.02));
  ChartSeries nothing;
  nothing.x = {NAN};
  nothing.y = {1.0};
  CHECK(LineChart({nothing}, ChartParams{}).error().message.find("no finite points") != std::string::npos);
  ChartSeries uneven;
  uneven.x = {1.0, 2.0};
  uneven.y = {1.0};
  CHECK_FALSE(LineChart({uneven}, ChartParams{}).ok());
  ChartParams tiny;
  tiny.width_px = 10;
  CHECK_FALSE(LineChart({}, tiny).ok());
}

}  // namespace
}  // namespace adit::render
