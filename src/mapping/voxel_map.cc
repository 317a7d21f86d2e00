#include "mapping/voxel_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adit::mapping {
namespace {

// Floor division by a power of two for negative keys too.
std::int32_t BlockIndex(std::int32_t k) { return k >> VoxelMap::kBlockBits; }
int LocalIndex(std::int32_t k) { return k & (VoxelMap::kBlockEdge - 1); }

int Offset(const VoxelKey& key) {
  return (LocalIndex(key.x) * VoxelMap::kBlockEdge + LocalIndex(key.y)) * VoxelMap::kBlockEdge + LocalIndex(key.z);
}

VoxelKey BlockOf(const VoxelKey& key) { return {BlockIndex(key.x), BlockIndex(key.y), BlockIndex(key.z)}; }

// Block-major packing: 18 bits per block index (offset by 2^17), 3 bits per voxel in block.
constexpr std::int64_t kBlockOffset = std::int64_t{1} << 17;

std::uint64_t Pack(const VoxelKey& k) {
  const std::uint64_t bx = static_cast<std::uint64_t>(BlockIndex(k.x) + kBlockOffset);
  const std::uint64_t by = static_cast<std::uint64_t>(BlockIndex(k.y) + kBlockOffset);
  const std::uint64_t bz = static_cast<std::uint64_t>(BlockIndex(k.z) + kBlockOffset);
  return (((bx << 36) | (by << 18) | bz) << 9) | static_cast<std::uint64_t>(Offset(k));
}

VoxelKey UnpackBlock(std::uint64_t packed) {
  const std::uint64_t b = packed >> 9;
  const std::uint64_t mask = (std::uint64_t{1} << 18) - 1;
  return {static_cast<std::int32_t>(static_cast<std::int64_t>(b >> 36) - kBlockOffset),
          static_cast<std::int32_t>(static_cast<std::int64_t>((b >> 18) & mask) - kBlockOffset),
          static_cast<std::int32_t>(static_cast<std::int64_t>(b & mask) - kBlockOffset)};
}

void SortUnique(std::vector<std::uint64_t>* keys) {
  std::sort(keys->begin(), keys->end());
  keys->erase(std::unique(keys->begin(), keys->end()), keys->end());
}

}  // namespace

bool VoxelMap::Usable(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return false;
  const double a = p.cwiseAbs().maxCoeff();
  return a <= kVoxelCoordMax_m && a / params_.voxel_m < static_cast<double>(kVoxelIndexMax);
}

VoxelKey VoxelMap::KeyOf(const Eigen::Vector3d& p_m) const {
  const double inv = 1.0 / params_.voxel_m;
  return {static_cast<std::int32_t>(std::floor(p_m.x() * inv)), static_cast<std::int32_t>(std::floor(p_m.y() * inv)),
          static_cast<std::int32_t>(std::floor(p_m.z() * inv))};
}

Eigen::Vector3d VoxelMap::Centre(const VoxelKey& key) const {
  return Eigen::Vector3d(key.x + 0.5, key.y + 0.5, key.z + 0.5) * params_.voxel_m;
}

std::int8_t VoxelMap::LogOdds(const VoxelKey& key) const {
  auto it = blocks_.find(BlockOf(key));
  return it == blocks_.end() ? kUnknown : it->second[Offset(key)];
}

VoxelState VoxelMap::State(const VoxelKey& key) const {
  const std::int8_t v = LogOdds(key);
  if (v == kUnknown) return VoxelState::kUnknown;
  return v > 0 ? VoxelState::kOccupied : VoxelState::kFree;
}

std::int8_t* VoxelMap::Voxel(std::uint64_t packed) {
  const VoxelKey block = UnpackBlock(packed);
  if (cached_block_ == nullptr || block != cached_block_key_) {
    auto it = blocks_.find(block);
    if (it == blocks_.end()) {
      Block fresh;
      fresh.fill(kUnknown);
      it = blocks_.emplace(block, fresh).first;
    }
    cached_block_key_ = block;
    cached_block_ = &it->second;  // std::map nodes never move
  }
  return &(*cached_block_)[packed & 511u];
}

// Step 3: the voxels a beam passes through (the DDA), up to free_range_max_m, and its end.
void VoxelMap::Walk(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& end_m, bool hit) {
  const VoxelKey end_key = KeyOf(end_m);
  const Eigen::Vector3d d = end_m - origin_m;
  const double length_m = d.norm();
  if (hit) hits_.push_back(Pack(end_key));
  if (!(length_m > 0.0)) return;
  const double carve_m = std::min(length_m, params_.free_range_max_m);
  const Eigen::Vector3d dir = d / length_m;
  VoxelKey key = KeyOf(origin_m);
  std::int32_t* k[3] = {&key.x, &key.y, &key.z};
  int step[3];
  double t_max[3], t_delta[3];
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (dir[i] > 0.0) {
      step[i] = 1;
      t_max[i] = ((*k[i] + 1) * params_.voxel_m - origin_m[i]) / dir[i];
      t_delta[i] = params_.voxel_m / dir[i];
    } else if (dir[i] < 0.0) {
      step[i] = -1;
      t_max[i] = (*k[i] * params_.voxel_m - origin_m[i]) / dir[i];
      t_delta[i] = -params_.voxel_m / dir[i];
    } else {
      step[i] = 0;
      t_max[i] = inf;
      t_delta[i] = inf;
    }
  }
  // Each step crosses one voxel face; a segment of carve_m crosses at most 3 carve_m/voxel + 3.
  const std::int64_t steps_max = static_cast<std::int64_t>(3.0 * carve_m / params_.voxel_m) + 3;
  double t = 0.0;
  for (std::int64_t n = 0; n < steps_max && t < carve_m && key != end_key; ++n) {
    misses_.push_back(Pack(key));
    const int i = (t_max[0] < t_max[1]) ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    t = t_max[i];
    t_max[i] += t_delta[i];
    *k[i] += step[i];
  }
}

std::int64_t VoxelMap::InsertScan(const Eigen::Vector3d& origin_m, const std::vector<MapBeam>& beams) {
  if (!Usable(origin_m)) return 0;
  misses_.clear();
  hits_.clear();
  std::int64_t used = 0;
  for (const MapBeam& beam : beams) {
    if (!Usable(beam.end_m)) continue;
    Walk(origin_m, beam.end_m, beam.hit);
    ++used;
  }
  SortUnique(&hits_);
  SortUnique(&misses_);
  const int hit = static_cast<int>(params_.hit_step), miss = static_cast<int>(params_.miss_step);
  const int clamp = static_cast<int>(params_.clamp);
  std::size_t h = 0;
  for (const std::uint64_t key : misses_) {
    while (h < hits_.size() && hits_[h] < key) ++h;
    if (h < hits_.size() && hits_[h] == key) continue;  // hits win within a scan
    std::int8_t* v = Voxel(key);
    const int old = (*v == kUnknown) ? 0 : *v;
    *v = static_cast<std::int8_t>(std::max(-clamp, old - miss));
  }
  for (const std::uint64_t key : hits_) {
    std::int8_t* v = Voxel(key);
    const int old = (*v == kUnknown) ? 0 : *v;
    *v = static_cast<std::int8_t>(std::min(clamp, old + hit));
  }
  return used;
}

VoxelCounts VoxelMap::Counts() const {
  VoxelCounts c;
  bool any = false;
  for (const auto& [block, voxels] : blocks_) {
    for (int i = 0; i < static_cast<int>(voxels.size()); ++i) {
      if (voxels[i] == kUnknown) continue;
      (voxels[i] > 0 ? c.occupied : c.free) += 1;
      const VoxelKey key{block.x * kBlockEdge + i / (kBlockEdge * kBlockEdge), block.y * kBlockEdge + (i / kBlockEdge) % kBlockEdge,
                         block.z * kBlockEdge + i % kBlockEdge};
      if (!any) {
        c.min_key = c.max_key = key;
        any = true;
      }
      c.min_key = {std::min(c.min_key.x, key.x), std::min(c.min_key.y, key.y), std::min(c.min_key.z, key.z)};
      c.max_key = {std::max(c.max_key.x, key.x), std::max(c.max_key.y, key.y), std::max(c.max_key.z, key.z)};
    }
  }
  if (any) {
    const std::int64_t box = static_cast<std::int64_t>(c.max_key.x - c.min_key.x + 1) *
                             (c.max_key.y - c.min_key.y + 1) * (c.max_key.z - c.min_key.z + 1);
    c.unknown_in_bounds = box - c.occupied - c.free;
  }
  return c;
}

std::vector<Eigen::Vector3d> VoxelMap::OccupiedCentres() const {
  std::vector<Eigen::Vector3d> out;
  for (const auto& [block, voxels] : blocks_) {
    for (int i = 0; i < static_cast<int>(voxels.size()); ++i) {
      if (voxels[i] == kUnknown || voxels[i] <= 0) continue;
      const VoxelKey key{block.x * kBlockEdge + i / (kBlockEdge * kBlockEdge), block.y * kBlockEdge + (i / kBlockEdge) % kBlockEdge,
                         block.z * kBlockEdge + i % kBlockEdge};
      out.push_back(Centre(key));
    }
  }
  return out;
}

}  // namespace adit::mapping
