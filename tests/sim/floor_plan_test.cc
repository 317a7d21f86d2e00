// Tests sim/floor_plan.h: exact walls from a small synthetic raster, the Bruceton fixture's
// scale (its 25 m scale bar measured by ray casting in the built world, within 2 %), and
// the errors for unreadable images, bad pixels, open worlds and a start on rock.
#include "sim/floor_plan.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/ray_cast.h"

namespace adit::sim {
namespace {

const std::string kBruceton = std::string(ADIT_SOURCE_DIR) + "/fixtures/worlds/bruceton.png";

Image Blank(int w, int h) {
  Image image;
  image.width = w;
  image.height = h;
  image.channels = 1;
  image.pixels.assign(static_cast<std::size_t>(w) * h, 0);
  return image;
}

void SetFree(Image* image, int x0, int y0, int x1, int y1) {  // inclusive, image rows
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) image->pixels[static_cast<std::size_t>(y) * image->width + x] = 255;
}

FloorPlanParams BrucetonParams(int col, int row) {
  FloorPlanParams params;  // defaults: 0.25 m/px, the Bruceton fixture's resolution
  const Point2 start = PixelCenter(params, 1612, col, row);
  params.start_x_m = start.x_m;
  params.start_y_m = start.y_m;
  return params;
}

TEST_CASE("A raster room gives walls on the pixel edges", "[floor_plan]") {
  Image image = Blank(10, 8);
  SetFree(&image, 2, 1, 6, 4);  // columns 2..6, rows 1..4 (rows count down)
  FloorPlanParams params;
  params.resolution_m_per_px = 0.5;
  params.start_x_m = 2.0;  // column 4
  params.start_y_m = 2.0;  // 4 px up = row 3
  for (const double simplify : {0.0, 1.0}) {
    params.simplify_px = simplify;
    Outcome<WorldGeometry> g = FloorPlanGeometry(image, params, "room.png");
    REQUIRE(g.ok());
    CHECK(g.value().walls.size() == 4);  // collinear pixel edges merged into one wall per side
    Outcome<World> world = World::Build(g.value());
    REQUIRE(world.ok());
    // Free x in [1.0, 3.5] m, y in [(8-5)*0.5, (8-1)*0.5] = [1.5, 3.5] m.
    CHECK(CastRay2(world.value(), {2.0, 2.0}, 1, 0, 100).t == Approx(1.5).margin(1e-12));
    CHECK(CastRay2(world.value(), {2.0, 2.0}, -1, 0, 100).t == Approx(1.0).margin(1e-12));
    CHECK(CastRay2(world.value(), {2.0, 2.0}, 0, 1, 100).t == Approx(1.5).margin(1e-12));
    CHECK(CastRay2(world.value(), {2.0, 2.0}, 0, -1, 100).t == Approx(0.5).margin(1e-12));
  }
}

TEST_CASE("Simplification turns a slanted staircase into a few walls within a pixel", "[floor_plan]") {
  Image image = Blank(64, 64);
  for (int k = 4; k < 56; ++k) SetFree(&image, k, k / 2 + 2, k + 4, k / 2 + 6);  // slope 1/2 band
  FloorPlanParams params;
  params.resolution_m_per_px = 1.0;
  params.start_x_m = 30.5;
  params.start_y_m = 64 - (30 / 2 + 4) - 0.5;
  params.simplify_px = 0.0;
  const std::size_t exact = FloorPlanGeometry(image, params, "s.png").value().walls.size();
  params.simplify_px = 1.0;
  Outcome<WorldGeometry> g = FloorPlanGeometry(image, params, "s.png");
  REQUIRE(g.ok());
  CHECK(exact > 50);
  CHECK(g.value().walls.size() < 16);
  REQUIRE(World::Build(g.value()).ok());
}

TEST_CASE("Bruceton world: the 25 m scale bar measures 25 m within 2 %", "[floor_plan][bruceton]") {
  Outcome<World> world = LoadFloorPlan(kBruceton, BrucetonParams(438, 1580));  // SR portal
  if (!world.ok()) FAIL(world.error().message);
  // The bar's pocket: output cols 1650..1750, rows 1234..1262 (fixtures/worlds/bruceton.md).
  const Point2 mid = PixelCenter(FloorPlanParams{}, 1612, 1700, 1248);
  const RayHit2 east = CastRay2(world.value(), mid, 1, 0, 100);
  const RayHit2 west = CastRay2(world.value(), mid, -1, 0, 100);
  REQUIRE(east.hit);
  REQUIRE(west.hit);
  const double length_m = east.t + west.t;
  CHECK(std::abs(length_m - 25.0) <= 0.02 * 25.0);
  // The bar is 51 source px = 7.1 m tall: a check that x and y share the scale.
  const double height_m = CastRay2(world.value(), mid, 0, 1, 100).t + CastRay2(world.value(), mid, 0, -1, 100).t;
  CHECK(std::abs(height_m - 51 * 25.0 / 179) <= 0.5);
  // Both courses build: the Experimental (EX) course from the Main 2 portal.
  CHECK(LoadFloorPlan(kBruceton, BrucetonParams(1340, 1560)).ok());
  // The plan spans ~438 x 403 m (4 px rock margins included).
  CHECK(world.value().walls().size() > 200);
  // Simplification kept the walls simple: no two walls cross (they may share ends).
  const auto& walls = world.value().walls();
  int crossings = 0;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    for (std::size_t j = i + 1; j < walls.size(); ++j) {
      const WallSegment& p = walls[i];
      const WallSegment& q = walls[j];
      auto side = [](const Point2& a, const Point2& b, const Point2& c) {
        return (b.x_m - a.x_m) * (c.y_m - a.y_m) - (b.y_m - a.y_m) * (c.x_m - a.x_m);
      };
      const double d1 = side(p.a, p.b, q.a), d2 = side(p.a, p.b, q.b);
      const double d3 = side(q.a, q.b, p.a), d4 = side(q.a, q.b, p.b);
      if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) ++crossings;
    }
  }
  CHECK(crossings == 0);
}

TEST_CASE("Floor-plan errors name the file and the pixel", "[floor_plan]") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  CHECK(LoadFloorPlan("/nonexistent/plan.png", FloorPlanParams{}).error().message == "/nonexistent/plan.png: cannot open");
  const std::string text_path = (dir / "adit_sim_not_a_png.png").string();
  std::ofstream(text_path) << "this is not a PNG\n";
  CHECK(LoadFloorPlan(text_path, FloorPlanParams{}).error().message == text_path + ": not a PNG file (bad signature)");
  std::remove(text_path.c_str());

  Image image = Blank(8, 8);
  SetFree(&image, 2, 2, 5, 5);
  FloorPlanParams params;
  params.resolution_m_per_px = 1.0;
  params.start_x_m = 3.5;
  params.start_y_m = 4.5;
  REQUIRE(FloorPlanGeometry(image, params, "p.png").ok());
  Image grey = image;
  grey.pixels[3 * 8 + 4] = 128;
  CHECK(FloorPlanGeometry(grey, params, "p.png").error().message ==
        "p.png: pixel (4, 3): value 128 is neither 0 (rock) nor 255 (free)");
  Image open = image;
  SetFree(&open, 5, 3, 7, 3);  // a drift out through the east border
  CHECK(FloorPlanGeometry(open, params, "p.png").error().message ==
        "p.png: pixel (7, 3): free pixel on the image border: the world is not closed");
  params.start_x_m = 0.5;
  CHECK(FloorPlanGeometry(image, params, "p.png").error().message.find("p.png: pixel (0, 3): the start") == 0);
  params.resolution_m_per_px = -1;
  CHECK(FloorPlanGeometry(image, params, "p.png").error().message.find("resolution_m_per_px") != std::string::npos);
}

}  // namespace
}  // namespace adit::sim
