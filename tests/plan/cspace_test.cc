// The C-space: each cell of each layer equals the brute-force weighted sum of the cost grid
// under its kernel (an oracle on a patterned grid), blocked or off-map cells under the
// footprint give kInfinite, and a rail between the wheels costs body_weight per cell while
// the same rail under a wheel costs wheel_weight per cell.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>

#include "plan/cspace.h"
#include "terrain/terrain_map.h"

namespace adit::plan {
namespace {

using terrain::Grid2;
using terrain::kCostBlocked;

Grid2<std::int32_t> FlatGrid(int width, int height) { return Grid2<std::int32_t>(width, height, 0.1, 0.0, 0.0, 0); }

// Brute force: the weighted sum under `kernel` at (ix, iy), or kInfinite.
std::uint32_t Oracle(const Grid2<std::int32_t>& grid, const FootprintKernel& kernel, const FootprintParams& params,
                     int ix, int iy) {
  std::uint64_t sum = 0;
  for (const KernelCell& c : kernel.cells) {
    const int x = ix + c.dx, y = iy + c.dy;
    if (!grid.Contains(x, y) || grid.At(x, y) == kCostBlocked) return kInfinite;
    sum += static_cast<std::uint64_t>(c.wheel ? params.wheel_weight : params.body_weight) * grid.At(x, y);
  }
  return static_cast<std::uint32_t>(sum);
}

CSpace Build(const Grid2<std::int32_t>& grid, const FootprintParams& params = FootprintParams{}) {
  Outcome<CSpace> cspace = BuildCSpace(grid, params, VehicleParams{});
  REQUIRE(cspace.ok());
  return std::move(cspace).value();
}

}  // namespace

TEST_CASE("every C-space cell equals the brute-force sum under its kernel") {
  Grid2<std::int32_t> grid = FlatGrid(48, 40);
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      const std::uint32_t hash = (static_cast<std::uint32_t>(ix) * 73856093u) ^ (static_cast<std::uint32_t>(iy) * 19349663u);
      grid.At(ix, iy) = static_cast<std::int32_t>(hash % 101);
      if (hash % 1009 == 0) grid.At(ix, iy) = kCostBlocked;
    }
  }
  const FootprintParams params;
  const CSpace cspace = Build(grid, params);
  const std::vector<FootprintKernel> kernels = MakeFootprintKernels(params, VehicleParams{}, 0.1);
  std::size_t cells_max = 0;
  for (const FootprintKernel& kernel : kernels) cells_max = std::max(cells_max, kernel.cells.size());
  CHECK(cells_max >= 273);
  std::int32_t grid_max = 0;
  for (std::size_t c = 0; c < grid.size(); ++c) grid_max = std::max(grid_max, grid[c]);
  CHECK(cspace.cost_norm == 8u * cells_max * static_cast<std::uint32_t>(grid_max));
  std::int64_t finite = 0;
  for (std::int64_t k = 0; k < cspace.headings; ++k) {
    for (int iy = 0; iy < grid.height(); ++iy) {
      for (int ix = 0; ix < grid.width(); ++ix) {
        const std::uint32_t expected = Oracle(grid, kernels[k % 16], params, ix, iy);
        if (cspace.At(k, ix, iy) != expected) FAIL("heading " << k << " cell " << ix << "," << iy);
        finite += expected != kInfinite ? 1 : 0;
      }
    }
  }
  CHECK(finite > 0);  // the oracle saw finite cells, not only collisions
}

TEST_CASE("a rail between the wheels is cheap, the same rail under a wheel is costly") {
  Grid2<std::int32_t> grid = FlatGrid(60, 40);
  for (int ix = 0; ix < grid.width(); ++ix) grid.At(ix, 20) = 50;  // a rail along x at row 20
  const CSpace cspace = Build(grid);
  // Heading 0 drives along the rail; the footprint is 21 cells long.
  const std::uint32_t between = cspace.At(0, 30, 20);  // rail under the body's centre line
  const std::uint32_t under_wheel = cspace.At(0, 30, 15);  // rail 0.5 m to the side: wheel band
  CHECK(between == 1u * 21u * 50u);
  CHECK(under_wheel == 8u * 21u * 50u);
  CHECK(between < under_wheel);
  CHECK(cspace.At(0, 30, 30) == 0u);  // rail 1.0 m away: outside the footprint
  // Crossing the rail at 90 deg puts 13 cells of it under the vehicle: 8 wheel + 5 body.
  CHECK(cspace.At(8, 30, 20) == 8u * 8u * 50u + 1u * 5u * 50u);
}

TEST_CASE("blocked and off-map cells under the footprint are collisions, wherever they lie") {
  Grid2<std::int32_t> grid = FlatGrid(60, 40);
  grid.At(30, 20) = kCostBlocked;  // one unknown cell
  const CSpace cspace = Build(grid);
  CHECK(cspace.At(0, 30, 20) == kInfinite);  // under the body's centre: interior counts
  CHECK(cspace.At(0, 40, 26) == kInfinite);  // under the footprint's corner
  CHECK(cspace.At(0, 41, 20) == 0u);         // just beyond the front
  CHECK(cspace.At(0, 30, 27) == 0u);         // just beyond the side
  CHECK(cspace.At(0, 9, 10) == kInfinite);   // the rear overhangs x < 0: off the map is unknown
  CHECK(cspace.At(0, 10, 10) == 0u);
  CHECK(cspace.At(0, 30, 34) == kInfinite);  // the side overhangs y >= 40
  CHECK(cspace.At(0, 30, 33) == 0u);
  CHECK(cspace.At(16, 30, 20) == cspace.At(0, 30, 20));  // k + K/2 shares layer k
}

TEST_CASE("c-space rejects invalid footprint params") {
  FootprintParams params;
  params.headings = 8;
  Outcome<CSpace> cspace = BuildCSpace(FlatGrid(30, 30), params, VehicleParams{});
  REQUIRE_FALSE(cspace.ok());
  CHECK(cspace.error().message.find("headings") != std::string::npos);
}

TEST_CASE("clearance is the (3, 4) chamfer distance to the nearest collision at each heading") {
  // A 40 x 30 grid with a blocked block and a blocked diagonal line: collisions of every shape.
  Grid2<std::int32_t> grid = FlatGrid(40, 30);
  for (int iy = 12; iy < 16; ++iy) {
    for (int ix = 18; ix < 21; ++ix) grid.At(ix, iy) = kCostBlocked;
  }
  for (int i = 0; i < 8; ++i) grid.At(5 + i, 20 + i / 2) = kCostBlocked;
  FootprintParams params;
  params.headings = 32;
  VehicleParams small;
  small.length_m = 0.6;
  small.width_m = 0.4;
  Outcome<CSpace> built = BuildCSpace(grid, params, small);
  REQUIRE(built.ok());
  const CSpace& cs = built.value();
  REQUIRE(cs.clearance.size() == cs.cost.size());
  int checked = 0, free_cells = 0;
  for (std::int64_t layer = 0; layer < cs.layers(); layer += 3) {
    for (int iy = 0; iy < cs.height; ++iy) {
      for (int ix = 0; ix < cs.width; ++ix) {
        // Brute force: every collision cell of the layer, and the cells just off the map.
        int best = kClearanceMax;
        for (int y = -1; y <= cs.height; ++y) {
          for (int x = -1; x <= cs.width; ++x) {
            if (cs.Contains(x, y) && cs.At(layer, x, y) != kInfinite) continue;
            const int dx = std::abs(x - ix), dy = std::abs(y - iy);
            best = std::min(best, 3 * std::max(dx, dy) + std::min(dx, dy));
          }
        }
        const std::size_t i = (static_cast<std::size_t>(layer) * cs.height + iy) * cs.width + ix;
        CHECK(static_cast<int>(cs.clearance[i]) == best);
        if (best > 0) ++free_cells;
        ++checked;
      }
    }
  }
  CHECK(checked == 6 * 40 * 30);
  CHECK(free_cells > checked / 2);
  CHECK(cs.ClearanceM(0, 20, 5) == Approx(0.1 * cs.clearance[5 * 40 + 20] / 3.0));
}

}  // namespace adit::plan
