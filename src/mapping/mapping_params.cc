#include "mapping/mapping_params.h"

#include <cmath>

namespace adit::mapping {
namespace {

bool Fail(std::string* why, const char* text) {
  if (why != nullptr) *why = text;
  return false;
}

bool Positive(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

bool VoxelMapParams::IsValid(std::string* why) const {
  if (!Positive(voxel_m) || voxel_m < 0.005) return Fail(why, "voxels.voxel_m must be >= 0.005 m");
  if (!Positive(free_range_max_m) || free_range_max_m > 1000.0) {
    return Fail(why, "voxels.free_range_max_m must be in (0, 1000] m");
  }
  if (free_range_max_m / voxel_m > 1.0e5) return Fail(why, "voxels.free_range_max_m / voxel_m must be <= 1e5 steps");
  if (hit_step < 1 || hit_step > 100) return Fail(why, "voxels.hit_step must be in [1, 100]");
  if (miss_step < 0 || miss_step > 100) return Fail(why, "voxels.miss_step must be in [0, 100]");
  if (clamp < 1 || clamp > 126) return Fail(why, "voxels.clamp must be in [1, 126] (int8 log-odds)");
  return true;
}

bool SectionMeshParams::IsValid(std::string* why) const {
  if (!Positive(ring_spacing_m)) return Fail(why, "mesh.ring_spacing_m must be > 0");
  if (!Positive(edge_max_m)) return Fail(why, "mesh.edge_max_m must be > 0");
  if (!Positive(ring_gap_max_m) || ring_gap_max_m < ring_spacing_m) {
    return Fail(why, "mesh.ring_gap_max_m must be >= mesh.ring_spacing_m");
  }
  if (!Positive(plane_angle_max_rad) || plane_angle_max_rad > 1.5708) {
    return Fail(why, "mesh.plane_angle_max_rad must be in (0, pi/2]");
  }
  return true;
}

bool ProductParams::IsValid(std::string* why) const {
  if (!Positive(profile_step_m)) return Fail(why, "products.profile_step_m must be > 0");
  if (!Positive(elevation_step_m)) return Fail(why, "products.elevation_step_m must be > 0");
  if (!Positive(revisit_cell_m)) return Fail(why, "products.revisit_cell_m must be > 0");
  if (revisit_sections < 1) return Fail(why, "products.revisit_sections must be >= 1");
  if (!(std::isfinite(cloud_spacing_m) && cloud_spacing_m >= 0.0)) {
    return Fail(why, "products.cloud_spacing_m must be >= 0");
  }
  return true;
}

bool MappingParams::IsValid(std::string* why) const {
  return voxels.IsValid(why) && mesh.IsValid(why) && products.IsValid(why);
}

}  // namespace adit::mapping
