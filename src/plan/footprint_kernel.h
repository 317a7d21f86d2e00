// Oriented footprint kernels for the C-space (x, y, theta), after the Groundhog navigator (D.
// Ferguson et al., "An autonomous robotic system for mapping abandoned mines", NIPS 2003,
// sec. 3: "two rectangles of high cost under the wheels enclosing a rectangle of lower cost").
//   1. Heading k of K is yaw_k = 2 pi k / K. A cell offset (dx, dy), in cells, is under the
//      footprint when its centre, rotated into the vehicle frame (u forward, v left), has
//      |u| <= length / 2 and |v| <= width / 2 (boundary included, 1e-9 m tolerance): every
//      cell under the footprint counts, the interior as much as the outline (Nav2 #5329 checks
//      only the outline and drives over what lies inside it).
//   2. A cell with |v| >= width / 2 - wheel_width_m lies under a wheel: weight wheel_weight;
//      every other cell under the body: body_weight (lower), so a rail between the wheels is
//      cheap and a rail under a wheel is costly.
//   3. Each kernel row is stored as runs of consecutive cells (a convex shape meets a row in
//      one interval), so the C-space sums a run with two reads of a row prefix sum.
//   4. The footprint is symmetric about both vehicle axes (the vehicle drives either way), so
//      heading k + K/2 has exactly the kernel of heading k: only K/2 kernels are built.
// Why K = 32 by default: the issue asks for >= 32. Between two headings the true yaw is at
// most half a bin (5.6 deg) from a kernel's; that moves the footprint's corner (1.17 m from
// the centre for 2.0 x 1.2 m) by 0.11 m, about one 0.1 m cell, so the kernel errs by at most
// a cell at the corners. 64 headings would halve that and double the C-space's time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/vehicle.h"

namespace adit::plan {

struct FootprintParams {
  std::int64_t headings = 32;     // K, even and >= 32: see the header
  double wheel_width_m = 0.3;     // lateral band under each wheel (Groundhog's tyres ~0.3 m)
  std::int64_t wheel_weight = 8;  // a rough cell under a wheel tips or stalls the vehicle
  std::int64_t body_weight = 1;   // under the body a rough cell only has to pass below it

  template <class V>
  void VisitFields(V& v) {
    v.Field("headings", headings, "", "headings of the C-space, even and >= 32");
    v.Field("wheel_width_m", wheel_width_m, "m", "lateral band under each wheel");
    v.Field("wheel_weight", wheel_weight, "", "kernel weight of a cell under a wheel");
    v.Field("body_weight", body_weight, "", "kernel weight of a cell between the wheels");
  }
  bool IsValid(std::string* why) const;
};

struct KernelCell {
  int dx = 0;  // cells, grid x
  int dy = 0;  // cells, grid y
  bool wheel = false;
};

// Cells dx_begin..dx_end (inclusive) of kernel row dy.
struct KernelRun {
  int dy = 0;
  int dx_begin = 0;
  int dx_end = 0;
};

struct FootprintKernel {
  double yaw_rad = 0.0;
  std::vector<KernelCell> cells;       // sorted by (dy, dx)
  std::vector<KernelRun> footprint_runs;  // every cell under the footprint
  std::vector<KernelRun> wheel_runs;      // the cells under a wheel
  int radius_cells = 0;                // max |dx|, |dy|
};

// The kernel of one yaw (steps 1-3); cell_m is the grid's cell edge.
FootprintKernel MakeFootprintKernel(double yaw_rad, const FootprintParams& params, const VehicleParams& vehicle,
                                    double cell_m);

// Kernels of headings 0 .. K/2 - 1 (step 4); heading k uses kernel k % (K / 2).
std::vector<FootprintKernel> MakeFootprintKernels(const FootprintParams& params, const VehicleParams& vehicle,
                                                  double cell_m);

double HeadingYaw(std::int64_t heading, std::int64_t headings);

}  // namespace adit::plan
