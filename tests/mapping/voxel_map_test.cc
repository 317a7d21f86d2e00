// The voxel map (mapping/voxel_map.h) on a box tunnel and on single rays: free along the
// beam, occupied at its end, unknown where no beam went (never filled), hits winning over
// misses within a scan, the same result for any beam order, and keys below zero.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "mapping/cross_section.h"
#include "mapping/voxel_map.h"
#include "tunnel_scans.h"

namespace adit::mapping {
namespace {

using test::kPi;

std::vector<MapBeam> TunnelBeams(const Eigen::Vector3d& origin, const test::BoxTunnel& box, int beams) {
  std::vector<MapBeam> out;
  for (int i = 0; i < beams; ++i) {
    const double a = -0.75 * kPi + 1.5 * kPi * i / (beams - 1);
    const Eigen::Vector3d d(0.0, std::sin(a), std::cos(a));
    out.push_back({origin + box.Range(origin, d) * d, true});
  }
  return out;
}

TEST_CASE("voxels: free inside the tunnel, occupied on its walls, unknown behind them") {
  VoxelMap map(VoxelMapParams{});
  test::BoxTunnel box;  // walls and roof inside voxels, not on their faces
  box.width_m = 4.03;
  box.height_m = 2.23;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d origin(0.05 * i, 0.0, 1.0);
    map.InsertScan(origin, TunnelBeams(origin, box, 271));
  }
  CHECK(map.State(map.KeyOf({2.5, 0.0, 1.5})) == VoxelState::kFree);
  CHECK(map.State(map.KeyOf({2.5, 1.0, 1.9})) == VoxelState::kFree);
  CHECK(map.State(map.KeyOf({2.5, 0.3, 2.23})) == VoxelState::kOccupied);    // roof
  CHECK(map.State(map.KeyOf({2.5, 2.015, 1.2})) == VoxelState::kOccupied);  // left wall
  CHECK(map.State(map.KeyOf({2.5, 2.5, 1.2})) == VoxelState::kUnknown);          // in the rock
  CHECK(map.State(map.KeyOf({2.5, 0.0, 3.0})) == VoxelState::kUnknown);
  CHECK(map.State(map.KeyOf({30.0, 0.0, 1.0})) == VoxelState::kUnknown);        // not driven yet
  const VoxelCounts c = map.Counts();
  CHECK(c.occupied > 0);
  CHECK(c.free > c.occupied);
  CHECK(c.unknown_in_bounds > 0);
  // Free space is at most the tunnel: the rays never carve beyond the walls.
  const double free_m3 = c.free * 1e-3;
  CHECK(free_m3 < 4.0 * 2.2 * 5.2);
  CHECK(free_m3 > 0.5 * 4.0 * 2.2 * 5.0);
}

TEST_CASE("voxels: a beam with nothing in range carves but does not hit, up to free_range_max_m") {
  VoxelMapParams params;
  params.free_range_max_m = 3.0;
  VoxelMap map(params);
  map.InsertScan({0.05, 0.05, 0.05}, {{Eigen::Vector3d(10.05, 0.05, 0.05), false}});
  CHECK(map.State(map.KeyOf({1.0, 0.05, 0.05})) == VoxelState::kFree);
  CHECK(map.State(map.KeyOf({2.95, 0.05, 0.05})) == VoxelState::kFree);
  CHECK(map.State(map.KeyOf({3.55, 0.05, 0.05})) == VoxelState::kUnknown);
  CHECK(map.State(map.KeyOf({10.05, 0.05, 0.05})) == VoxelState::kUnknown);
  CHECK(map.Counts().occupied == 0);
}

TEST_CASE("voxels: a hit wins over a miss in the same scan, and negative keys work") {
  VoxelMap map(VoxelMapParams{});
  const Eigen::Vector3d origin(-0.05, -0.05, -0.05);
  // The second beam passes through the first beam's end voxel.
  map.InsertScan(origin, {{Eigen::Vector3d(-1.05, -0.05, -0.05), true}, {Eigen::Vector3d(-2.05, -0.05, -0.05), true}});
  CHECK(map.State(map.KeyOf({-1.05, -0.05, -0.05})) == VoxelState::kOccupied);
  CHECK(map.State(map.KeyOf({-0.55, -0.05, -0.05})) == VoxelState::kFree);
  CHECK(map.KeyOf({-0.05, 0.0, 0.05}).x == -1);
  CHECK(map.Centre(map.KeyOf({-0.05, 0.0, 0.05})).x() == Approx(-0.05));
  // A later scan through it takes it down one miss at a time: 4 misses cancel one hit.
  for (int i = 0; i < 3; ++i) map.InsertScan(origin, {{Eigen::Vector3d(-2.05, -0.05, -0.05), true}});
  CHECK(map.State(map.KeyOf({-1.05, -0.05, -0.05})) == VoxelState::kOccupied);
  map.InsertScan(origin, {{Eigen::Vector3d(-2.05, -0.05, -0.05), true}});
  CHECK(map.State(map.KeyOf({-1.05, -0.05, -0.05})) == VoxelState::kFree);
}

TEST_CASE("voxels: the order of the beams in a scan does not change the map") {
  const test::BoxTunnel box;
  const Eigen::Vector3d origin(0.37, 0.11, 1.03);
  std::vector<MapBeam> beams = TunnelBeams(origin, box, 181);
  VoxelMap a(VoxelMapParams{}), b(VoxelMapParams{});
  a.InsertScan(origin, beams);
  std::reverse(beams.begin(), beams.end());
  std::rotate(beams.begin(), beams.begin() + 50, beams.end());
  b.InsertScan(origin, beams);
  CHECK(a.OccupiedCentres() == b.OccupiedCentres());
  CHECK(a.Counts().free == b.Counts().free);
}

TEST_CASE("voxels: non-finite and far beams are skipped, not integrated") {
  VoxelMap map(VoxelMapParams{});
  const std::int64_t used = map.InsertScan(
      {0, 0, 0}, {{Eigen::Vector3d(std::nan(""), 0, 0), true}, {Eigen::Vector3d(2e6, 0, 0), true},
                  {Eigen::Vector3d(0, -1.1e5, 0), true},  // beyond 2^20 voxels of 0.1 m
                  {Eigen::Vector3d(1, 0, 0), true}});
  CHECK(used == 1);
  CHECK(map.InsertScan({std::nan(""), 0, 0}, {{Eigen::Vector3d(1, 0, 0), true}}) == 0);
}

}  // namespace
}  // namespace adit::mapping
