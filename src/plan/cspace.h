// The configuration space (x, y, theta): the terrain cost convolved with the oriented
// footprint kernels of plan/footprint_kernel.h (D. Ferguson et al., NIPS 2003, sec. 3).
//   1. Pad the cost grid by the kernels' radius with blocked cells: whatever lies outside the
//      map is unknown, and unknown is never free.
//   2. A blocked cell (unknown or untraversable) gets the value B = (cells of the largest
//      footprint) * (largest cell cost) + 1; any other cell its cost. So the plain sum over a
//      footprint is >= B exactly when some cell under it is blocked.
//   3. Row prefix sums of the padded values (uint32, wrapping: a difference of two prefixes is
//      exact whenever the true sum fits, which step 2's bound guarantees).
//   4. Per heading layer and cell: S = sum over the kernel's footprint runs, S_wheel = sum over
//      its wheel runs (two reads per run). S >= B: kInfinite. Otherwise
//      cost = body_weight * S + (wheel_weight - body_weight) * S_wheel, which is the weighted
//      sum of every cell under the footprint.
//   5. Clearance per layer and cell: the (3, 4) chamfer distance, in thirds of a cell, to the
//      nearest cell in collision at that heading (cells outside the map count as collision),
//      capped at kClearanceMax. A* charges for states near collision (plan/astar.h step 2),
//      so paths keep off walls and line up before a narrow mouth instead of grazing its
//      corner at the C-space's 0.1 m resolution (Nav2's inflation layer does this for 2-D
//      costmaps). Chamfer, not exact Euclidean: diagonal 4/3 vs sqrt(2) is within 6 %, in
//      two integer passes.
// Integers throughout, so the C-space is exact and the same on every compiler; the runs'
// inner loops run along x and vectorise.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "base/error.h"
#include "base/vehicle.h"
#include "plan/footprint_kernel.h"
#include "terrain/grid2.h"

namespace adit::plan {

constexpr std::uint32_t kInfinite = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint8_t kClearanceMax = 255;  // step 5's cap: 85 cells

struct CSpace {
  std::int64_t headings = 0;  // K; heading k reads layer k % (K / 2) (footprint_kernel.h step 4)
  int width = 0;
  int height = 0;
  double cell_m = 1.0;
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  std::uint32_t cost_norm = 1;       // the largest finite cost: every cell at the largest cost
  std::vector<std::uint32_t> cost;   // [layer][y][x], kInfinite in collision
  std::vector<std::uint8_t> clearance;  // [layer][y][x], step 5: thirds of a cell, 0 in collision

  std::int64_t layers() const { return headings / 2; }
  bool Contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width && iy < height; }
  std::uint32_t At(std::int64_t heading, int ix, int iy) const {
    const std::int64_t layer = heading % layers();
    return cost[(static_cast<std::size_t>(layer) * height + iy) * width + ix];
  }
  // Step 5's distance to collision in metres.
  double ClearanceM(std::int64_t heading, int ix, int iy) const {
    const std::int64_t layer = heading % layers();
    return clearance[(static_cast<std::size_t>(layer) * height + iy) * width + ix] * (cell_m / 3.0);
  }
};

// The C-space of `cost_grid` (terrain/terrain_map.h CostGrid: kCostBlocked or a cost >= 0),
// or an error when the params are invalid or the sums could overflow 32 bits.
Outcome<CSpace> BuildCSpace(const terrain::Grid2<std::int32_t>& cost_grid, const FootprintParams& params,
                            const VehicleParams& vehicle);

}  // namespace adit::plan
