// A voxel occupancy map with ordered keys, after OctoMap (A. Hornung et al., "OctoMap: an
// efficient probabilistic 3D mapping framework based on octrees", Autonomous Robots 2013,
// sec. 3-4) but flat and integer:
//   1. A voxel's key is its integer index (floor(x / voxel_m), ...). Voxels live in dense
//      8 x 8 x 8 blocks held in a std::map keyed by block index, so iteration order is the
//      key order on every platform (docs/determinism.md) and a ray walks mostly inside one
//      cached block, touching the map only when it crosses a block.
//   2. Each voxel holds an int8 log-odds; -128 means "never observed" (unknown). Unknown is a
//      state of its own: it is never counted as free or filled in.
//   3. A scan is integrated as one update (OctoMap sec. 4.1): every beam walks its voxels
//      from the sensor by a 3-D DDA (J. Amanatides, A. Woo, "A fast voxel traversal
//      algorithm for ray tracing", Eurographics 1987), collecting "passed through" keys up
//      to free_range_max_m; a beam with a return collects its end voxel as "hit". The two
//      sets are sorted and made unique, hits win over misses within the scan (a grazing
//      neighbour beam must not erase the wall it just saw), then -miss_step / +hit_step are
//      applied and clamped. Integers, sorted sets: the same scans give the same bytes.
//      The sets are sorted as one 64-bit word per voxel, block-major (block x, y, z, then the
//      voxel in the block), so applying them looks each block up once per scan.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "mapping/mapping_params.h"

namespace adit::mapping {

struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  bool operator<(const VoxelKey& o) const {
    if (x != o.x) return x < o.x;
    if (y != o.y) return y < o.y;
    return z < o.z;
  }
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator!=(const VoxelKey& o) const { return !(*this == o); }
};

enum class VoxelState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

// One beam of a scan in the map frame. `hit` false: nothing returned within range (the
// beam still shows the space before end_m to be free).
struct MapBeam {
  Eigen::Vector3d end_m = Eigen::Vector3d::Zero();
  bool hit = true;
};

struct VoxelCounts {
  std::int64_t occupied = 0;
  std::int64_t free = 0;
  std::int64_t unknown_in_bounds = 0;  // never observed, inside the box of the observed voxels
  VoxelKey min_key, max_key;           // that box (both zero when nothing was observed)
};

// Keys are packed into 21 bits per axis: a voxel index must lie in [-2^20, 2^20), i.e.
// +-104 km from the map origin at 0.1 m voxels (+-5 km at 5 mm). Points beyond it (or beyond
// 1e6 m) are not integrated.
constexpr double kVoxelCoordMax_m = 1.0e6;
constexpr std::int32_t kVoxelIndexMax = (1 << 20) - 2;

class VoxelMap {
 public:
  static constexpr int kBlockBits = 3;  // 8 voxels per block edge
  static constexpr int kBlockEdge = 1 << kBlockBits;
  static constexpr std::int8_t kUnknown = -128;
  using Block = std::array<std::int8_t, kBlockEdge * kBlockEdge * kBlockEdge>;

  explicit VoxelMap(const VoxelMapParams& params) : params_(params) {}
  // The block cache points into blocks_: a copy would point into the original.
  VoxelMap(const VoxelMap&) = delete;
  VoxelMap& operator=(const VoxelMap&) = delete;
  VoxelMap(VoxelMap&&) = default;
  VoxelMap& operator=(VoxelMap&&) = default;

  // Integrates one scan taken from origin_m (map frame). Beams with a non-finite or far
  // (> kVoxelCoordMax_m) coordinate are skipped; returns how many beams were integrated.
  std::int64_t InsertScan(const Eigen::Vector3d& origin_m, const std::vector<MapBeam>& beams);

  VoxelKey KeyOf(const Eigen::Vector3d& p_m) const;
  Eigen::Vector3d Centre(const VoxelKey& key) const;
  VoxelState State(const VoxelKey& key) const;
  std::int8_t LogOdds(const VoxelKey& key) const;  // kUnknown when never observed

  VoxelCounts Counts() const;
  // Centres of the occupied voxels, in key order of their blocks then voxel index.
  std::vector<Eigen::Vector3d> OccupiedCentres() const;
  double voxel_m() const { return params_.voxel_m; }
  std::size_t blocks() const { return blocks_.size(); }

 private:
  void Walk(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& end_m, bool hit);
  std::int8_t* Voxel(std::uint64_t packed);  // allocates the block (unknown) when missing

  VoxelMapParams params_;
  std::map<VoxelKey, Block> blocks_;  // keyed by block index
  bool Usable(const Eigen::Vector3d& p_m) const;

  std::vector<std::uint64_t> misses_, hits_;  // scratch of one scan: packed keys
  VoxelKey cached_block_key_;
  Block* cached_block_ = nullptr;
};

}  // namespace adit::mapping
