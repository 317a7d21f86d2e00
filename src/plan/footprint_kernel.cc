#include "plan/footprint_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "base/check.h"

namespace adit::plan {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTolerance_m = 1e-9;  // cells centred on the outline count (step 1)

// Step 3: consecutive cells of one row, of the cells for which `take` holds.
template <class Take>
std::vector<KernelRun> Runs(const std::vector<KernelCell>& cells, Take take) {
  std::vector<KernelRun> runs;
  for (const KernelCell& cell : cells) {
    if (!take(cell)) continue;
    if (!runs.empty() && runs.back().dy == cell.dy && runs.back().dx_end + 1 == cell.dx) {
      runs.back().dx_end = cell.dx;
    } else {
      runs.push_back({cell.dy, cell.dx, cell.dx});
    }
  }
  return runs;
}

}  // namespace

bool FootprintParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(headings >= 32 && headings <= 360 && headings % 2 == 0)) return fail("footprint.headings must be even, in [32, 360]");
  if (!(wheel_width_m > 0 && wheel_width_m <= 5)) return fail("footprint.wheel_width_m must be in (0, 5]");
  if (!(body_weight >= 0 && body_weight <= 1000)) return fail("footprint.body_weight must be in [0, 1000]");
  if (!(wheel_weight >= body_weight && wheel_weight >= 1 && wheel_weight <= 1000)) {
    return fail("footprint.wheel_weight must be in [max(1, body_weight), 1000]");
  }
  return true;
}

double HeadingYaw(std::int64_t heading, std::int64_t headings) {
  return 2.0 * kPi * static_cast<double>(heading) / static_cast<double>(headings);
}

FootprintKernel MakeFootprintKernel(double yaw_rad, const FootprintParams& params, const VehicleParams& vehicle,
                                    double cell_m) {
  ADIT_CHECK(cell_m > 0);
  FootprintKernel kernel;
  kernel.yaw_rad = yaw_rad;
  const double half_length = 0.5 * vehicle.length_m + kTolerance_m;
  const double half_width = 0.5 * vehicle.width_m + kTolerance_m;
  const double wheel_inner = 0.5 * vehicle.width_m - params.wheel_width_m;
  const int reach = static_cast<int>(std::ceil(std::hypot(half_length, half_width) / cell_m)) + 1;
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  // Step 1, rows in increasing dy and cells in increasing dx: the order Runs needs.
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const double x = dx * cell_m;
      const double y = dy * cell_m;
      const double u = c * x + s * y;
      const double v = -s * x + c * y;
      if (std::fabs(u) > half_length || std::fabs(v) > half_width) continue;
      // Step 2.
      const bool wheel = std::fabs(v) >= wheel_inner - kTolerance_m;
      kernel.cells.push_back({dx, dy, wheel});
      kernel.radius_cells = std::max({kernel.radius_cells, std::abs(dx), std::abs(dy)});
    }
  }
  kernel.footprint_runs = Runs(kernel.cells, [](const KernelCell&) { return true; });
  kernel.wheel_runs = Runs(kernel.cells, [](const KernelCell& cell) { return cell.wheel; });
  return kernel;
}

std::vector<FootprintKernel> MakeFootprintKernels(const FootprintParams& params, const VehicleParams& vehicle,
                                                  double cell_m) {
  std::vector<FootprintKernel> kernels;
  for (std::int64_t k = 0; k < params.headings / 2; ++k) {
    kernels.push_back(MakeFootprintKernel(HeadingYaw(k, params.headings), params, vehicle, cell_m));
  }
  return kernels;
}

}  // namespace adit::plan
