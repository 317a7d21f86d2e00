// The 2.5-D terrain map of a stationary tilt sweep, after the Groundhog navigator (D.
// Ferguson, A. Morris, D. Hähnel et al., "An autonomous robotic system for mapping abandoned
// mines", NIPS 2003, sec. 3; C. Baker et al., "A campaign in autonomous mine mapping", ICRA
// 2004): the vehicle plans only on what it has measured, over the heights under its body.
//   1. Reject a degenerate sweep: no points, a non-finite coordinate, no point inside the map.
//   2. Bin the points into cells (a counting sort, so the order is the input order per cell).
//   3. For each cell with points, its region is the cell and its region_radius_cells
//      neighbours each way; regions of neighbouring cells overlap, so a rail or step that
//      falls on a cell border (or fills a cell exactly) still shows in some region.
//   4. Per region: z_low = the lowest z at or below floor_z_m_max (higher points are roof
//      or wall seen from below: over water that returns nothing the tilt laser sees only the
//      roof, and a roof-only cell taken as floor was "flat" -- flooded_dip drove in);
//      no such point: the cell stays unknown; z_high = the highest z with z - z_low <= vehicle
//      height + height_margin_m (points above that are a roof); ruggedness = z_high - z_low;
//      clearance = (lowest z more than step_m_max above z_low) - z_low, +inf when none.
//      A neighbour's points count only up to z_low + step_m_max: the overlap is there for
//      low things on a border (a rail, a step's foot); a wall or a roof marks its own cells,
//      and does not widen by a cell on every side (which left a 1.2 m vehicle no room in a
//      1.5 m passage: 1.1 m of free cells).
//   5. A cell is untraversable when ruggedness > step_m_max or clearance < vehicle height +
//      height_margin_m (a low roof or a hanging beam); unknown when it has no points of its
//      own -- never free; otherwise traversable with cost round(cost_max * ruggedness /
//      step_m_max).
//   6. Gaps between scan lines: an unknown cell with at least fill_neighbours_min of its 8
//      neighbours measured gets steps 4-5 from its region (which holds their points). Far
//      from the laser the tilt lines land more than a cell apart on the floor (0.25 m at
//      6 m for the default sweep), leaving stripes one or two cells wide with no points;
//      every footprint would touch one, and nothing could be planned beyond 4 m. The inside
//      of a real unseen area (a pool that returns nothing, a shadow) has no measured
//      neighbours and stays unknown; only its rim cells are filled, from the rim.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/vehicle.h"
#include "terrain/grid2.h"

namespace adit::terrain {

// A point of the sweep in the map frame.
struct Point3 {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
};

struct TerrainParams {
  double size_x_m = 20.0;            // the default map: 20 x 20 m around the vehicle
  double size_y_m = 20.0;
  double cell_m = 0.1;               // 0.1 m: a rail is ~0.1 m wide, the tilt laser's spacing at 5 m
  double origin_x_m = -10.0;         // map-frame corner of cell (0, 0); the caller centres it
  double origin_y_m = -10.0;
  std::int64_t region_radius_cells = 1;  // 3 x 3 regions (0.3 m), step 3; 0 turns overlap off
  double height_margin_m = 0.1;      // safety margin over the vehicle height (step 4, 5)
  double step_m_max = 0.2;           // highest step the wheels climb (Groundhog's ~0.35 m wheels)
  std::int64_t cost_max = 100;       // cost of a cell at ruggedness step_m_max (step 5)
  std::int64_t cells_max = 4'000'000;  // bounds the grid (2000 x 2000)
  double floor_z_m_max = 0.8;        // step 4: map z; the vehicle stands at 0 (8 % up over the 10 m half-map)
  std::int64_t fill_neighbours_min = 3;  // step 6: the cells of a 2-cell stripe have 3; 0 turns it off

  template <class V>
  void VisitFields(V& v) {
    v.Field("size_x_m", size_x_m, "m", "map extent along x");
    v.Field("size_y_m", size_y_m, "m", "map extent along y");
    v.Field("cell_m", cell_m, "m", "cell edge; a rail is ~0.1 m wide");
    v.Field("origin_x_m", origin_x_m, "m", "map-frame x of the grid's corner");
    v.Field("origin_y_m", origin_y_m, "m", "map-frame y of the grid's corner");
    v.Field("region_radius_cells", region_radius_cells, "cells", "region half-width; regions overlap");
    v.Field("height_margin_m", height_margin_m, "m", "safety margin over the vehicle height");
    v.Field("step_m_max", step_m_max, "m", "largest ruggedness the wheels climb");
    v.Field("cost_max", cost_max, "", "cost of a cell at ruggedness step_m_max");
    v.Field("cells_max", cells_max, "", "largest grid built, in cells");
    v.Field("floor_z_m_max", floor_z_m_max, "m", "no floor higher than this (map z, the vehicle at 0): higher points are roof");
    v.Field("fill_neighbours_min", fill_neighbours_min, "", "an empty cell with this many measured neighbours is measured by its region (0: off)");
  }
  bool IsValid(std::string* why) const;
};

enum class CellState : std::uint8_t { kUnknown, kTraversable, kUntraversable };

struct TerrainCell {
  CellState state = CellState::kUnknown;
  std::int32_t points = 0;     // points in the cell itself (not its region); 0 and known: filled (step 6)
  std::int32_t cost = 0;       // [0, cost_max] when traversable, else 0
  double z_low_m = 0.0;        // region minimum (step 4)
  double z_high_m = 0.0;       // region maximum below the roof cut (step 4)
  double ruggedness_m = 0.0;   // z_high_m - z_low_m
  double clearance_m = std::numeric_limits<double>::infinity();  // overhead gap above z_low_m
};

struct TerrainMap {
  Grid2<TerrainCell> cells;
  std::int64_t points_used = 0;     // inside the map
  std::int64_t points_outside = 0;  // dropped: outside the map
  std::int64_t cells_traversable = 0;
  std::int64_t cells_untraversable = 0;
  std::int64_t cells_unknown = 0;
};

// The terrain map of `points_map`, or an error naming why the sweep is unusable (step 1, or
// invalid params). Never returns a map with every cell unknown.
Outcome<TerrainMap> BuildTerrainMap(const std::vector<Point3>& points_map, const TerrainParams& params,
                                    const VehicleParams& vehicle);

// The per-cell cost the C-space convolves: the cell's cost when traversable, kCostBlocked
// when unknown or untraversable.
constexpr std::int32_t kCostBlocked = -1;
Grid2<std::int32_t> CostGrid(const TerrainMap& map);

}  // namespace adit::terrain
