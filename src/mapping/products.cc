#include "mapping/products.h"

#include "io/json_writer.h"
#include "mapping/ply.h"

namespace adit::mapping {

MapProducts MakeProducts(const VolumetricMap& map, const std::string& pose_source) {
  MapProducts p;
  Outcome<std::string> cloud = CloudPlyBytes(map.cloud());
  if (cloud.ok()) {
    p.cloud_ply = std::move(cloud.value());
  } else {
    p.missing.push_back("cloud.ply: " + cloud.error().message);
  }
  Outcome<std::string> mesh = MeshPlyBytes(map.mesh());
  if (mesh.ok()) {
    p.mesh_ply = std::move(mesh.value());
  } else {
    p.missing.push_back("mesh.ply: " + mesh.error().message);
  }
  const MappingParams& params = map.params();
  p.volume = ComputeVoidVolume(map.sections(), params.mesh, params.products);
  p.void_volume_m3 = map.plan_void().Volume_m3();
  p.void_area_m2 = map.plan_void().Area_m2();
  p.sections_csv = SectionsCsv(SectionProfiles(map.sections(), params.products.profile_step_m));
  p.elevation_csv = ElevationCsv(map.elevation());
  p.voxels = map.voxels().Counts();
  const double voxel_m3 = params.voxels.voxel_m * params.voxels.voxel_m * params.voxels.voxel_m;
  std::string json = JsonLine()
                         .Str("pose_source", pose_source)
                         .Int("scans", map.stats().scans)
                         .Int("beams", map.stats().beams)
                         .Int("sections", map.stats().sections)
                         .Int("cloud_points", static_cast<std::int64_t>(map.cloud().points_m.size()))
                         .Int("mesh_vertices", static_cast<std::int64_t>(map.mesh().vertices_m.size()))
                         .Int("mesh_faces", static_cast<std::int64_t>(map.mesh().faces.size()))
                         .Num("void_volume_m3", p.void_volume_m3)
                         .Num("void_plan_area_m2", p.void_area_m2)
                         .Num("void_section_sum_m3", p.volume.volume_m3)
                         .Num("void_integrated_m", p.volume.integrated_m)
                         .Num("void_revisit_m", p.volume.revisit_m)
                         .Num("void_gap_m", p.volume.gap_m)
                         .Num("voxel_m", params.voxels.voxel_m)
                         .Int("voxels_occupied", p.voxels.occupied)
                         .Int("voxels_free", p.voxels.free)
                         .Int("voxels_unknown_in_bounds", p.voxels.unknown_in_bounds)
                         .Num("voxel_free_volume_m3", static_cast<double>(p.voxels.free) * voxel_m3)
                         .Finish();
  json.pop_back();  // the newline: this object is embedded in summary.json
  p.summary_json = std::move(json);
  return p;
}

}  // namespace adit::mapping
