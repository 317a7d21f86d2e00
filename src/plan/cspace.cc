#include "plan/cspace.h"

#include <algorithm>

#include "terrain/terrain_map.h"

namespace adit::plan {
namespace {

// Steps 1-3: row prefix sums of the padded grid; row r, column i at prefix[r * (pw + 1) + i].
std::vector<std::uint32_t> PaddedRowPrefix(const terrain::Grid2<std::int32_t>& grid, int pad, std::uint32_t blocked) {
  const int pw = grid.width() + 2 * pad;
  const int ph = grid.height() + 2 * pad;
  std::vector<std::uint32_t> prefix(static_cast<std::size_t>(ph) * (pw + 1), 0);
  for (int r = 0; r < ph; ++r) {
    std::uint32_t* row = &prefix[static_cast<std::size_t>(r) * (pw + 1)];
    const int iy = r - pad;
    for (int i = 0; i < pw; ++i) {
      const int ix = i - pad;
      std::uint32_t value = blocked;
      if (grid.Contains(ix, iy) && grid.At(ix, iy) != terrain::kCostBlocked) value = static_cast<std::uint32_t>(grid.At(ix, iy));
      row[i + 1] = row[i] + value;  // wraps by design (step 3)
    }
  }
  return prefix;
}

// sum[i] += the run's sum for the output cells x = x0 + i, i < span, of row y (step 4);
// padded column px0 = pad + x0; stride = padded width + 1.
void AddRuns(const std::vector<KernelRun>& runs, const std::vector<std::uint32_t>& prefix, int y, int px0, int pad,
             int span, std::size_t stride, std::uint32_t* sum) {
  for (const KernelRun& run : runs) {
    const std::uint32_t* row = &prefix[static_cast<std::size_t>(y + pad + run.dy) * stride];
    const std::uint32_t* hi = row + px0 + run.dx_end + 1;
    const std::uint32_t* lo = row + px0 + run.dx_begin;
    for (int i = 0; i < span; ++i) sum[i] += hi[i] - lo[i];
  }
}

// Step 5 for one layer: two raster passes of the (3, 4) chamfer. Outside the map is collision
// (distance 0), so a cell on the border is at most 3 from it. The passes read the row before
// (after) through a pointer; only the first and last column and the first and last row look
// outside, and they see 0 there.
void ChamferClearance(const std::uint32_t* cost, int width, int height, std::uint8_t* clearance) {
  const std::size_t cells = static_cast<std::size_t>(width) * height;
  for (std::size_t i = 0; i < cells; ++i) clearance[i] = cost[i] == kInfinite ? 0 : kClearanceMax;
  auto pass = [&](int y, int dir, const std::uint8_t* near) {  // near: the row already done, or null
    std::uint8_t* row = clearance + static_cast<std::size_t>(y) * width;
    const int x_first = dir > 0 ? 0 : width - 1, x_end = dir > 0 ? width : -1;
    int previous = 0;  // the cell before in this row (outside: 0)
    for (int x = x_first; x != x_end; x += dir) {
      int best = row[x];
      if (best != 0) {
        best = std::min(best, previous + 3);
        if (near == nullptr) {
          best = std::min(best, 3);
        } else {
          const int back = x - dir, ahead = x + dir;
          best = std::min(best, near[x] + 3);
          best = std::min(best, (back >= 0 && back < width ? near[back] : 0) + 4);
          best = std::min(best, (ahead >= 0 && ahead < width ? near[ahead] : 0) + 4);
        }
        row[x] = static_cast<std::uint8_t>(best);
      }
      previous = row[x];
    }
  };
  for (int y = 0; y < height; ++y) pass(y, +1, y > 0 ? clearance + static_cast<std::size_t>(y - 1) * width : nullptr);
  for (int y = height - 1; y >= 0; --y) {
    pass(y, -1, y + 1 < height ? clearance + static_cast<std::size_t>(y + 1) * width : nullptr);
  }
}

}  // namespace

Outcome<CSpace> BuildCSpace(const terrain::Grid2<std::int32_t>& cost_grid, const FootprintParams& params,
                            const VehicleParams& vehicle) {
  std::string why;
  if (!params.IsValid(&why) || !vehicle.IsValid(&why)) return Error{"c-space: " + why};
  const std::vector<FootprintKernel> kernels = MakeFootprintKernels(params, vehicle, cost_grid.cell_m());
  std::uint64_t cells_max = 0;
  int pad = 0;
  for (const FootprintKernel& kernel : kernels) {
    cells_max = std::max<std::uint64_t>(cells_max, kernel.cells.size());
    pad = std::max(pad, kernel.radius_cells);
  }
  std::int32_t cost_max_cell = 0;
  for (std::size_t c = 0; c < cost_grid.size(); ++c) cost_max_cell = std::max(cost_max_cell, cost_grid[c]);
  const std::uint64_t cost_max = static_cast<std::uint64_t>(cost_max_cell);
  // Step 2, and the bounds that keep every sum of step 4 exact in 32 bits.
  const std::uint64_t blocked = cells_max * cost_max + 1;
  const std::uint64_t finite_max = static_cast<std::uint64_t>(params.wheel_weight) * cells_max * cost_max;
  if (cells_max * blocked >= kInfinite || finite_max >= kInfinite) {
    return Error{"c-space: footprint of " + std::to_string(cells_max) + " cells at cost " + std::to_string(cost_max) +
                 " overflows 32-bit sums"};
  }
  CSpace cspace;
  cspace.headings = params.headings;
  cspace.width = cost_grid.width();
  cspace.height = cost_grid.height();
  cspace.cell_m = cost_grid.cell_m();
  cspace.origin_x_m = cost_grid.origin_x_m();
  cspace.origin_y_m = cost_grid.origin_y_m();
  cspace.cost_norm = static_cast<std::uint32_t>(std::max<std::uint64_t>(1, finite_max));
  cspace.cost.assign(kernels.size() * cost_grid.size(), kInfinite);
  const std::vector<std::uint32_t> prefix = PaddedRowPrefix(cost_grid, pad, static_cast<std::uint32_t>(blocked));
  const std::uint32_t body = static_cast<std::uint32_t>(params.body_weight);
  const std::uint32_t wheel_extra = static_cast<std::uint32_t>(params.wheel_weight - params.body_weight);
  std::vector<std::uint32_t> sum(cspace.width), sum_wheel(cspace.width);
  const std::size_t stride = static_cast<std::size_t>(cspace.width + 2 * pad + 1);
  for (int y = 0; y < cspace.height; ++y) {
    // The centre cell is under every footprint: a blocked centre is a collision at every
    // heading, so only the span between the row's first and last unblocked cells is summed.
    int x_begin = 0, x_end = cspace.width;
    while (x_begin < x_end && cost_grid.At(x_begin, y) == terrain::kCostBlocked) ++x_begin;
    while (x_end > x_begin && cost_grid.At(x_end - 1, y) == terrain::kCostBlocked) --x_end;
    const int span = x_end - x_begin;
    if (span == 0) continue;
    for (std::size_t layer = 0; layer < kernels.size(); ++layer) {
      std::fill(sum.begin(), sum.begin() + span, 0u);
      std::fill(sum_wheel.begin(), sum_wheel.begin() + span, 0u);
      AddRuns(kernels[layer].footprint_runs, prefix, y, pad + x_begin, pad, span, stride, sum.data());
      AddRuns(kernels[layer].wheel_runs, prefix, y, pad + x_begin, pad, span, stride, sum_wheel.data());
      std::uint32_t* out = &cspace.cost[(layer * cspace.height + y) * cspace.width + x_begin];
      for (int x = 0; x < span; ++x) {
        out[x] = sum[x] >= blocked ? kInfinite : body * sum[x] + wheel_extra * sum_wheel[x];
      }
    }
  }
  cspace.clearance.assign(cspace.cost.size(), 0);
  const std::size_t layer_cells = cost_grid.size();
  for (std::size_t layer = 0; layer < kernels.size(); ++layer) {
    ChamferClearance(&cspace.cost[layer * layer_cells], cspace.width, cspace.height, &cspace.clearance[layer * layer_cells]);
  }
  return cspace;
}

}  // namespace adit::plan
