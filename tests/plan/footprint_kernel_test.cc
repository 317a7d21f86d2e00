// Footprint kernels: the cells at 0 deg are the 2.0 x 1.2 m rectangle (boundary included)
// with the wheel bands at its sides; at 90 deg they are the transpose; at every heading the
// cell count matches the footprint's area, every interior cell is counted (not only the
// outline, Nav2 #5329), and the runs cover exactly the cells.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "plan/footprint_kernel.h"

namespace adit::plan {
namespace {

constexpr double kCell_m = 0.1;

std::set<std::tuple<int, int, bool>> CellSet(const FootprintKernel& kernel, bool transpose) {
  std::set<std::tuple<int, int, bool>> cells;
  for (const KernelCell& c : kernel.cells) {
    cells.insert(transpose ? std::make_tuple(c.dy, c.dx, c.wheel) : std::make_tuple(c.dx, c.dy, c.wheel));
  }
  return cells;
}

std::size_t RunCells(const std::vector<KernelRun>& runs) {
  std::size_t n = 0;
  for (const KernelRun& run : runs) n += static_cast<std::size_t>(run.dx_end - run.dx_begin + 1);
  return n;
}

}  // namespace

TEST_CASE("the kernel at 0 deg is the rectangle with a wheel band on each side") {
  const FootprintKernel kernel = MakeFootprintKernel(0.0, FootprintParams{}, VehicleParams{}, kCell_m);
  CHECK(kernel.cells.size() == 21 * 13);  // |dx| <= 10, |dy| <= 6
  CHECK(kernel.radius_cells == 10);
  std::size_t wheel = 0;
  for (const KernelCell& c : kernel.cells) {
    CHECK(std::abs(c.dx) <= 10);
    CHECK(std::abs(c.dy) <= 6);
    CHECK(c.wheel == (std::abs(c.dy) >= 3));  // 0.6 m - 0.3 m wheel band
    wheel += c.wheel ? 1 : 0;
  }
  CHECK(wheel == 8 * 21);
  CHECK(RunCells(kernel.footprint_runs) == kernel.cells.size());
  CHECK(RunCells(kernel.wheel_runs) == wheel);
  CHECK(kernel.footprint_runs.size() == 13);  // one run per row
  CHECK(kernel.wheel_runs.size() == 8);
}

TEST_CASE("rotating by 90 deg transposes the footprint") {
  const FootprintParams params;
  const VehicleParams vehicle;
  const FootprintKernel k0 = MakeFootprintKernel(HeadingYaw(0, 32), params, vehicle, kCell_m);
  const FootprintKernel k8 = MakeFootprintKernel(HeadingYaw(8, 32), params, vehicle, kCell_m);
  CHECK(CellSet(k8, false) == CellSet(k0, true));
  CHECK(CellSet(k8, false) != CellSet(k0, false));  // not square: the test can tell
  const FootprintKernel k1 = MakeFootprintKernel(HeadingYaw(1, 32), params, vehicle, kCell_m);
  const FootprintKernel k9 = MakeFootprintKernel(HeadingYaw(9, 32), params, vehicle, kCell_m);
  // At a generic yaw, +90 deg maps each cell (dx, dy) to (-dy, dx).
  std::set<std::tuple<int, int, bool>> rotated;
  for (const KernelCell& c : k1.cells) rotated.insert({-c.dy, c.dx, c.wheel});
  CHECK(CellSet(k9, false) == rotated);
  CHECK(CellSet(k9, false) != CellSet(k1, false));
}

TEST_CASE("at every heading the cell count matches the area and the interior is all counted") {
  const FootprintParams params;
  const VehicleParams vehicle;
  const std::vector<FootprintKernel> kernels = MakeFootprintKernels(params, vehicle, kCell_m);
  REQUIRE(kernels.size() == 16);
  const double area_cells = vehicle.length_m * vehicle.width_m / (kCell_m * kCell_m);  // 240
  for (const FootprintKernel& kernel : kernels) {
    INFO("yaw " << kernel.yaw_rad << " cells " << kernel.cells.size());
    const double n = static_cast<double>(kernel.cells.size());
    CHECK(n >= 0.95 * area_cells);
    CHECK(n <= 1.05 * 21 * 13);  // (L / cell + 1)(W / cell + 1): the outline rows at 0 deg
    CHECK(RunCells(kernel.footprint_runs) == kernel.cells.size());
    // Brute force: each cell whose centre is a cell deep inside is in the kernel; none whose
    // centre is a cell outside is.
    const std::set<std::tuple<int, int, bool>> cells = CellSet(kernel, false);
    std::set<std::pair<int, int>> positions;
    for (const auto& [dx, dy, wheel] : cells) positions.insert({dx, dy});
    const double c = std::cos(kernel.yaw_rad), s = std::sin(kernel.yaw_rad);
    for (int dy = -15; dy <= 15; ++dy) {
      for (int dx = -15; dx <= 15; ++dx) {
        const double u = c * dx * kCell_m + s * dy * kCell_m;
        const double v = -s * dx * kCell_m + c * dy * kCell_m;
        const bool deep = std::fabs(u) < 1.0 - kCell_m && std::fabs(v) < 0.6 - kCell_m;
        const bool outside = std::fabs(u) > 1.0 + kCell_m || std::fabs(v) > 0.6 + kCell_m;
        if (deep) CHECK(positions.count({dx, dy}) == 1);
        if (outside) CHECK(positions.count({dx, dy}) == 0);
      }
    }
  }
}

TEST_CASE("footprint params reject fewer than 32 or an odd number of headings") {
  FootprintParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.headings = 16;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("headings") != std::string::npos);
  params.headings = 33;
  CHECK_FALSE(params.IsValid(&why));
  params.headings = 32;
  params.wheel_weight = 0;
  CHECK_FALSE(params.IsValid(&why));
}

}  // namespace adit::plan
