#include "terrain/terrain_map.h"

#include <algorithm>
#include <cmath>

namespace adit::terrain {
namespace {

// Points binned by cell (step 2): the z values of cell i are z_m[begin[i], begin[i + 1]).
struct Bins {
  std::vector<std::int64_t> begin;
  std::vector<double> z_m;
};

Bins BinPoints(const std::vector<Point3>& points, const Grid2<TerrainCell>& grid, std::int64_t* used) {
  Bins bins;
  bins.begin.assign(grid.size() + 1, 0);
  std::vector<std::int64_t> cell_of(points.size(), -1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    int ix = 0;
    int iy = 0;
    if (!grid.CellOf(points[i].x_m, points[i].y_m, &ix, &iy)) continue;
    cell_of[i] = static_cast<std::int64_t>(grid.Index(ix, iy));
    ++bins.begin[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < grid.size(); ++c) bins.begin[c + 1] += bins.begin[c];
  *used = bins.begin[grid.size()];
  bins.z_m.resize(static_cast<std::size_t>(*used));
  std::vector<std::int64_t> next(bins.begin.begin(), bins.begin.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (cell_of[i] >= 0) bins.z_m[next[cell_of[i]]++] = points[i].z_m;
  }
  return bins;
}

// Steps 3-5 for one cell that has points of its own.
void FillCell(int ix, int iy, const Bins& bins, const std::vector<double>& cell_z_min, const TerrainParams& params,
              const VehicleParams& vehicle, Grid2<TerrainCell>* grid) {
  const int r = static_cast<int>(params.region_radius_cells);
  const int x0 = std::max(0, ix - r), x1 = std::min(grid->width() - 1, ix + r);
  const int y0 = std::max(0, iy - r), y1 = std::min(grid->height() - 1, iy + r);
  double z_low = std::numeric_limits<double>::infinity();
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) z_low = std::min(z_low, cell_z_min[grid->Index(x, y)]);
  }
  if (!std::isfinite(z_low)) return;  // step 4: no floor in the region, only roof: unknown
  const double roof_cut = z_low + vehicle.height_m + params.height_margin_m;
  const double ground_cut = z_low + params.step_m_max;
  double z_high = z_low;
  double overhead = std::numeric_limits<double>::infinity();
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const std::size_t c = grid->Index(x, y);
      const bool own = x == ix && y == iy;
      for (std::int64_t k = bins.begin[c]; k < bins.begin[c + 1]; ++k) {
        const double z = bins.z_m[k];
        if (!own && z > ground_cut) continue;  // a neighbour's wall or roof is its own (step 4)
        if (z <= roof_cut) z_high = std::max(z_high, z);
        if (z > ground_cut) overhead = std::min(overhead, z);
      }
    }
  }
  TerrainCell& cell = grid->At(ix, iy);
  cell.z_low_m = z_low;
  cell.z_high_m = z_high;
  cell.ruggedness_m = z_high - z_low;
  cell.clearance_m = overhead - z_low;
  const bool too_rough = cell.ruggedness_m > params.step_m_max;
  const bool too_low = cell.clearance_m < vehicle.height_m + params.height_margin_m;
  if (too_rough || too_low) {
    cell.state = CellState::kUntraversable;
    return;
  }
  cell.state = CellState::kTraversable;
  const double fraction = std::min(1.0, cell.ruggedness_m / params.step_m_max);
  cell.cost = static_cast<std::int32_t>(std::lround(fraction * static_cast<double>(params.cost_max)));
}

// Step 6: an empty cell with at least `neighbours_min` (> 0) measured 8-neighbours.
bool FillsGap(const Grid2<TerrainCell>& grid, int ix, int iy, std::int64_t neighbours_min) {
  if (neighbours_min <= 0) return false;
  std::int64_t measured = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if ((dx != 0 || dy != 0) && grid.Contains(ix + dx, iy + dy) && grid.At(ix + dx, iy + dy).points > 0) ++measured;
    }
  }
  return measured >= neighbours_min;
}

Status CheckSweep(const std::vector<Point3>& points) {
  if (points.empty()) return Error{"terrain map: the sweep has no points"};
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point3& p = points[i];
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.z_m)) {
      return Error{"terrain map: point " + std::to_string(i) + " of the sweep is not finite"};
    }
  }
  return std::nullopt;
}

}  // namespace

bool TerrainParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(cell_m >= 0.01 && cell_m <= 10)) return fail("terrain.cell_m must be in [0.01, 10]");
  if (!(size_x_m >= cell_m && size_y_m >= cell_m)) return fail("terrain.size_x_m and size_y_m must be >= cell_m");
  if (!(size_x_m / cell_m * (size_y_m / cell_m) <= static_cast<double>(cells_max))) {
    return fail("terrain: size_x_m * size_y_m / cell_m^2 exceeds cells_max");
  }
  if (!(cells_max > 0 && cells_max <= 100'000'000)) return fail("terrain.cells_max must be in (0, 1e8]");
  if (!std::isfinite(origin_x_m) || !std::isfinite(origin_y_m)) return fail("terrain.origin must be finite");
  if (!(region_radius_cells >= 0 && region_radius_cells <= 10)) return fail("terrain.region_radius_cells must be in [0, 10]");
  if (!(height_margin_m >= 0 && height_margin_m <= 5)) return fail("terrain.height_margin_m must be in [0, 5]");
  if (!(step_m_max > 0 && step_m_max <= 5)) return fail("terrain.step_m_max must be in (0, 5]");
  if (!(cost_max >= 1 && cost_max <= 1000)) return fail("terrain.cost_max must be in [1, 1000]");
  if (!(floor_z_m_max > -100 && floor_z_m_max < 100)) return fail("terrain.floor_z_m_max must be in (-100, 100)");
  if (!(fill_neighbours_min >= 0 && fill_neighbours_min <= 8)) return fail("terrain.fill_neighbours_min must be in [0, 8]");
  return true;
}

Outcome<TerrainMap> BuildTerrainMap(const std::vector<Point3>& points_map, const TerrainParams& params,
                                    const VehicleParams& vehicle) {
  std::string why;
  if (!params.IsValid(&why) || !vehicle.IsValid(&why)) return Error{"terrain map: " + why};
  // Step 1: a degenerate sweep is a failure, never free space.
  if (Status bad = CheckSweep(points_map)) return *bad;
  TerrainMap map;
  const int width = static_cast<int>(std::lround(params.size_x_m / params.cell_m));
  const int height = static_cast<int>(std::lround(params.size_y_m / params.cell_m));
  map.cells = Grid2<TerrainCell>(width, height, params.cell_m, params.origin_x_m, params.origin_y_m, TerrainCell{});
  // Step 2.
  const Bins bins = BinPoints(points_map, map.cells, &map.points_used);
  map.points_outside = static_cast<std::int64_t>(points_map.size()) - map.points_used;
  if (map.points_used == 0) return Error{"terrain map: no point of the sweep falls inside the map"};
  std::vector<double> cell_z_min(map.cells.size(), std::numeric_limits<double>::infinity());
  for (std::size_t c = 0; c < map.cells.size(); ++c) {
    for (std::int64_t k = bins.begin[c]; k < bins.begin[c + 1]; ++k) {
      if (bins.z_m[k] <= params.floor_z_m_max) cell_z_min[c] = std::min(cell_z_min[c], bins.z_m[k]);  // step 4
    }
    map.cells[c].points = static_cast<std::int32_t>(bins.begin[c + 1] - bins.begin[c]);
  }
  // Steps 3-5, cell by cell; a cell without points of its own stays unknown unless step 6
  // fills it (it reads only the points counts, so the order of cells does not matter).
  for (int iy = 0; iy < height; ++iy) {
    for (int ix = 0; ix < width; ++ix) {
      if (map.cells.At(ix, iy).points > 0 || (params.region_radius_cells > 0 && FillsGap(map.cells, ix, iy, params.fill_neighbours_min))) {
        FillCell(ix, iy, bins, cell_z_min, params, vehicle, &map.cells);
      }
      switch (map.cells.At(ix, iy).state) {
        case CellState::kUnknown: ++map.cells_unknown; break;
        case CellState::kTraversable: ++map.cells_traversable; break;
        case CellState::kUntraversable: ++map.cells_untraversable; break;
      }
    }
  }
  return map;
}

Grid2<std::int32_t> CostGrid(const TerrainMap& map) {
  const Grid2<TerrainCell>& cells = map.cells;
  Grid2<std::int32_t> cost(cells.width(), cells.height(), cells.cell_m(), cells.origin_x_m(), cells.origin_y_m(),
                           kCostBlocked);
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (cells[c].state == CellState::kTraversable) cost[c] = cells[c].cost;
  }
  return cost;
}

}  // namespace adit::terrain
