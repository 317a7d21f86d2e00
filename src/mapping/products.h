// The files of the volumetric map, as bytes (written by the caller with io/file.h):
// cloud.ply, mesh.ply, sections.csv, elevation.csv, and the fields `adit map` adds to
// summary.json. A product that cannot be made (an empty cloud, a mesh with no faces) is
// absent with the reason in `missing`, never a crash and never an empty file.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mapping/void_volume.h"
#include "mapping/volumetric_map.h"
#include "mapping/voxel_map.h"

namespace adit::mapping {

struct MapProducts {
  std::optional<std::string> cloud_ply;
  std::optional<std::string> mesh_ply;
  std::string sections_csv;
  std::string elevation_csv;
  VoidVolume volume;          // the section sum (single drifts; junctions double-count)
  double void_volume_m3 = 0.0;  // the plan grid's union of the slabs (mapping/plan_void.h): reported
  double void_area_m2 = 0.0;    // its plan area
  VoxelCounts voxels;
  std::vector<std::string> missing;  // "mesh.ply: mesh has no faces ..."
  // One JSON object (no newline): counts, the void volume (void_volume_m3: the plan grid;
  // void_section_sum_m3: the section sum, as before) and the voxel volume, and
  // pose_source naming where the poses came from.
  std::string summary_json;
};

MapProducts MakeProducts(const VolumetricMap& map, const std::string& pose_source);

}  // namespace adit::mapping
