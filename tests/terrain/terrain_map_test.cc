// The terrain map on hand-built clouds: a flat floor, a 0.3 m step, a 0.1 m rail filling one
// cell column (found only because regions overlap: with region_radius_cells = 0 it vanishes),
// a beam 0.8 m over the floor, a cell with no points, and degenerate sweeps (empty, NaN,
// nothing inside the map), which must fail with a reason rather than give free space.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "base/params.h"
#include "terrain/terrain_map.h"

namespace adit::terrain {
namespace {

// A small 4 x 4 m map at 0.1 m with corner (0, 0), so cell (i, j) spans [0.1 i, 0.1 (i + 1)).
TerrainParams SmallMap() {
  TerrainParams params;
  params.size_x_m = 4.0;
  params.size_y_m = 4.0;
  params.origin_x_m = 0.0;
  params.origin_y_m = 0.0;
  return params;
}

// Points every 2.5 cm (cell-centred, so none lies on a border) over [0, 4) x [0, 4), at the
// height `z_of(x, y)`; a NaN height skips the point.
template <class Z>
std::vector<Point3> Sample(Z z_of) {
  std::vector<Point3> points;
  for (int j = 0; j < 160; ++j) {
    for (int i = 0; i < 160; ++i) {
      const double x = 0.0125 + 0.025 * i;
      const double y = 0.0125 + 0.025 * j;
      const double z = z_of(x, y);
      if (!std::isnan(z)) points.push_back({x, y, z});
    }
  }
  return points;
}

TerrainMap Build(const std::vector<Point3>& points, const TerrainParams& params = SmallMap()) {
  Outcome<TerrainMap> map = BuildTerrainMap(points, params, VehicleParams{});
  REQUIRE(map.ok());
  return std::move(map).value();
}

}  // namespace

TEST_CASE("a flat floor is traversable at zero cost everywhere") {
  const TerrainMap map = Build(Sample([](double, double) { return -0.4; }));
  CHECK(map.cells_traversable == 40 * 40);
  CHECK(map.cells_unknown == 0);
  const TerrainCell& cell = map.cells.At(20, 20);
  CHECK(cell.z_low_m == -0.4);
  CHECK(cell.ruggedness_m == 0.0);
  CHECK(cell.cost == 0);
  CHECK(std::isinf(cell.clearance_m));
}

TEST_CASE("a 0.3 m step shows as ruggedness at its edge only, on its high side") {
  const TerrainMap map = Build(Sample([](double x, double) { return x < 2.0 ? 0.0 : 0.3; }));
  // Cells 19 and 20 straddle the edge at x = 2.0 m (cell 20 starts there). The high cell sees
  // the low floor in its region; the low cell does not count its neighbour's 0.3 m points
  // (above step_m_max: the step is the high cell's own), so the step is one cell wide.
  CHECK(map.cells.At(19, 10).ruggedness_m == Approx(0.0));
  CHECK(map.cells.At(20, 10).ruggedness_m == Approx(0.3));
  CHECK(map.cells.At(19, 10).state == CellState::kTraversable);
  CHECK(map.cells.At(20, 10).state == CellState::kUntraversable);
  CHECK(map.cells.At(17, 10).state == CellState::kTraversable);
  CHECK(map.cells.At(22, 10).state == CellState::kTraversable);
  CHECK(map.cells.At(22, 10).z_low_m == Approx(0.3));
}

TEST_CASE("a 0.1 m rail filling one cell column is not missed thanks to overlapping regions") {
  auto rail = [](double x, double) { return (x >= 2.0 && x < 2.1) ? 0.1 : 0.0; };
  const TerrainMap map = Build(Sample(rail));
  for (int ix = 19; ix <= 21; ++ix) {
    CHECK(map.cells.At(ix, 10).ruggedness_m == Approx(0.1));
    CHECK(map.cells.At(ix, 10).state == CellState::kTraversable);  // 0.1 m < step_m_max
    CHECK(map.cells.At(ix, 10).cost == 50);                        // half of step_m_max
  }
  CHECK(map.cells.At(17, 10).ruggedness_m == 0.0);
  // Without overlap every cell is flat in itself: the rail vanishes.
  TerrainParams no_overlap = SmallMap();
  no_overlap.region_radius_cells = 0;
  const TerrainMap flat = Build(Sample(rail), no_overlap);
  CHECK(flat.cells.At(20, 10).ruggedness_m == 0.0);
  CHECK(flat.cells.At(19, 10).ruggedness_m == 0.0);
}

TEST_CASE("a beam 0.8 m above the floor blocks a 1 m tall vehicle; a 2.5 m roof does not") {
  std::vector<Point3> points = Sample([](double, double) { return 0.0; });
  for (const Point3& p : Sample([](double x, double) { return (x >= 1.0 && x < 1.3) ? 0.8 : std::nan(""); })) {
    points.push_back(p);  // the beam's underside, seen from below
  }
  for (const Point3& p : Sample([](double x, double) { return x >= 3.0 ? 2.5 : std::nan(""); })) {
    points.push_back(p);  // a roof well above the vehicle
  }
  const TerrainMap map = Build(points);
  CHECK(map.cells.At(11, 10).clearance_m == Approx(0.8));
  CHECK(map.cells.At(11, 10).state == CellState::kUntraversable);
  CHECK(map.cells.At(35, 10).clearance_m == Approx(2.5));
  CHECK(map.cells.At(35, 10).ruggedness_m == 0.0);  // the roof is above the cut of step 4
  CHECK(map.cells.At(35, 10).state == CellState::kTraversable);
  CHECK(map.cells.At(20, 10).state == CellState::kTraversable);
  // The same beam at 1.5 m leaves room for a 1 m vehicle.
  for (Point3& p : points) {
    if (p.z_m == 0.8) p.z_m = 1.5;
  }
  CHECK(Build(points).cells.At(11, 10).state == CellState::kTraversable);
}

TEST_CASE("a cell without points is unknown and blocked in the cost grid, never free") {
  TerrainParams no_fill = SmallMap();
  no_fill.fill_neighbours_min = 0;
  const TerrainMap map = Build(Sample([](double x, double y) {
    return (x >= 1.0 && x < 1.1 && y >= 1.0 && y < 1.1) ? std::nan("") : 0.0;
  }), no_fill);
  CHECK(map.cells.At(10, 10).state == CellState::kUnknown);
  CHECK(map.cells.At(10, 10).points == 0);
  CHECK(map.cells_unknown == 1);
  CHECK(map.cells.At(11, 10).state == CellState::kTraversable);  // its neighbours are measured
  const Grid2<std::int32_t> cost = CostGrid(map);
  CHECK(cost.At(10, 10) == kCostBlocked);
  CHECK(cost.At(11, 10) == 0);
}

TEST_CASE("step 6: a gap between scan lines is measured by its region; the inside of an unseen area is not") {
  // A stripe two cells wide with no points (x in [1.0, 1.2)), as between far tilt lines,
  // and a 5 x 5-cell unseen pool (x, y in [3.0, 3.5)).
  const auto surface = [](double x, double y) {
    if (x >= 1.0 && x < 1.2) return std::nan("");
    if (x >= 3.0 && x < 3.5 && y >= 1.0 && y < 1.5) return std::nan("");
    return 0.0;
  };
  const TerrainMap map = Build(Sample(surface));
  CHECK(map.cells.At(10, 5).points == 0);
  CHECK(map.cells.At(10, 5).state == CellState::kTraversable);
  CHECK(map.cells.At(11, 5).state == CellState::kTraversable);
  CHECK(map.cells.At(32, 12).state == CellState::kUnknown);  // the pool's centre
  CHECK(map.cells.At(31, 12).state == CellState::kUnknown);  // one cell in from the rim
  CHECK(map.cells.At(30, 12).state == CellState::kTraversable);  // its rim, from the rim's points
  // Off, the stripe is unknown.
  TerrainParams no_fill = SmallMap();
  no_fill.fill_neighbours_min = 0;
  CHECK(Build(Sample(surface), no_fill).cells.At(10, 5).state == CellState::kUnknown);
}

TEST_CASE("degenerate sweeps fail with a reason") {
  const VehicleParams vehicle;
  Outcome<TerrainMap> empty = BuildTerrainMap({}, SmallMap(), vehicle);
  REQUIRE_FALSE(empty.ok());
  CHECK(empty.error().message.find("no points") != std::string::npos);

  std::vector<Point3> points = Sample([](double, double) { return 0.0; });
  points[7].z_m = std::numeric_limits<double>::quiet_NaN();
  Outcome<TerrainMap> nan = BuildTerrainMap(points, SmallMap(), vehicle);
  REQUIRE_FALSE(nan.ok());
  CHECK(nan.error().message.find("point 7") != std::string::npos);
  points[7].z_m = 0.0;
  points[9].x_m = std::numeric_limits<double>::infinity();
  CHECK_FALSE(BuildTerrainMap(points, SmallMap(), vehicle).ok());

  Outcome<TerrainMap> outside = BuildTerrainMap({{50.0, 50.0, 0.0}}, SmallMap(), vehicle);
  REQUIRE_FALSE(outside.ok());
  CHECK(outside.error().message.find("inside the map") != std::string::npos);

  TerrainParams bad = SmallMap();
  bad.cell_m = 0.0;
  CHECK_FALSE(BuildTerrainMap(points, bad, vehicle).ok());
}

TEST_CASE("the default map is 20 x 20 m at 0.1 m and the grid maps points to cells") {
  const TerrainMap map = Build({{0.0, 0.0, 0.0}}, TerrainParams{});
  CHECK(map.cells.width() == 200);
  CHECK(map.cells.height() == 200);
  CHECK(map.cells.At(100, 100).points == 1);
  CHECK(map.cells_traversable == 1);
  int ix = -1, iy = -1;
  CHECK_FALSE(map.cells.CellOf(10.0, 0.0, &ix, &iy));
  CHECK(map.cells.CellOf(-10.0, 9.99, &ix, &iy));
  CHECK(ix == 0);
  CHECK(iy == 199);
}

}  // namespace adit::terrain

namespace adit::terrain {

TEST_CASE("terrain params: defaults are valid, every field is described, bad values say why") {
  TerrainParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  CHECK(DescribeParams(params, "terrain").fields.size() == 12);
  params.step_m_max = 0.0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("step_m_max") != std::string::npos);
  params = TerrainParams{};
  params.size_x_m = 3000.0;  // 30 000 x 200 cells
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("cells_max") != std::string::npos);
}

TEST_CASE("step 4: a region whose only points are above floor_z_m_max has no floor: unknown") {
  // A pool 1 m wide (x in [2.0, 3.0)) that returns nothing: over it only the roof at 2.0 m
  // is seen. Beside it the floor at 0 and the same roof.
  TerrainParams params = SmallMap();
  std::vector<Point3> points = Sample([](double x, double) { return (x >= 2.0 && x < 3.0) ? std::nan("") : 0.0; });
  const std::vector<Point3> roof = Sample([](double, double) { return 2.0; });
  points.insert(points.end(), roof.begin(), roof.end());
  const TerrainMap map = Build(points, params);
  CHECK(map.cells.At(25, 20).state == CellState::kUnknown);  // mid-pool: roof only
  CHECK(map.cells.At(25, 20).points > 0);
  CHECK(map.cells.At(10, 20).state == CellState::kTraversable);
  CHECK(map.cells.At(10, 20).z_low_m == 0.0);
  // With the rule off (a limit above the roof) the roof is taken as a flat floor: the bug.
  params.floor_z_m_max = 3.0;
  CHECK(Build(points, params).cells.At(25, 20).state == CellState::kTraversable);
}

}  // namespace adit::terrain
