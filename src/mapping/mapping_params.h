// Parameters of the volumetric map (mapping/volumetric_map.h): the voxel map, the
// cross-section mesh and the products (docs/mapping.md). Each field carries its unit and
// the reason for its default.
#pragma once

#include <cstdint>
#include <string>

namespace adit::mapping {

struct VoxelMapParams {
  double voxel_m = 0.1;           // 0.1 m: a rail or a rock bolt plate still shows; 8.8 m^3/m drift = 8800 voxels/m
  double free_range_max_m = 10.0; // rays carve free space only this far: a drift is < 10 m across, longer rays cost time
  std::int64_t hit_step = 4;      // log-odds added on a hit (integers: same bytes on every compiler)
  std::int64_t miss_step = 1;     // log-odds removed per ray passing through: 4 misses cancel a hit
  std::int64_t clamp = 40;        // |log-odds| bound, so a voxel can change its mind after ~10 hits

  template <class V>
  void VisitFields(V& v) {
    v.Field("voxel_m", voxel_m, "m", "edge of a voxel");
    v.Field("free_range_max_m", free_range_max_m, "m", "rays mark free space only this far from the sensor");
    v.Field("hit_step", hit_step, "", "integer log-odds added to the voxel a beam ends in");
    v.Field("miss_step", miss_step, "", "integer log-odds removed from each voxel a beam passes through");
    v.Field("clamp", clamp, "", "bound on the integer log-odds of a voxel");
  }
  bool IsValid(std::string* why) const;
};

struct SectionMeshParams {
  double ring_spacing_m = 0.1;     // keep a cross-section every 10 cm of travel: 75 Hz at 0.5 m/s gives 7 mm, too dense to mesh
  double edge_max_m = 0.5;         // a triangle edge longer than this spans a hole or a depth jump: never bridged
  double ring_gap_max_m = 1.0;     // consecutive kept sections farther apart than this are not joined (a dropout)
  double plane_angle_max_rad = 0.1745;  // a cross-section laser's plane normal is within 10 deg of the vehicle's x axis

  template <class V>
  void VisitFields(V& v) {
    v.Field("ring_spacing_m", ring_spacing_m, "m", "travel between kept cross-sections");
    v.Field("edge_max_m", edge_max_m, "m", "longest triangle edge; longer means a hole, left open");
    v.Field("ring_gap_max_m", ring_gap_max_m, "m", "sections farther apart are not joined or integrated");
    v.Field("plane_angle_max_rad", plane_angle_max_rad, "rad",
            "a laser whose scan plane is within this of the vehicle's cross plane gives sections");
  }
  bool IsValid(std::string* why) const;
};

struct ProductParams {
  double profile_step_m = 5.0;     // a cross-section profile every 5 m of route, as mine surveys tabulate
  double elevation_step_m = 1.0;   // an elevation sample every metre of route
  double revisit_cell_m = 0.5;     // plan cell for "this drift was already integrated" (the section centroid's cell)
  std::int64_t revisit_sections = 50;  // a cell last integrated more than this many sections ago is a revisit
  double cloud_spacing_m = 0.1;    // a point-cloud scan is kept every 10 cm of travel (tilt lines always)

  template <class V>
  void VisitFields(V& v) {
    v.Field("profile_step_m", profile_step_m, "m", "route distance between cross-section profiles");
    v.Field("elevation_step_m", elevation_step_m, "m", "route distance between elevation samples");
    v.Field("revisit_cell_m", revisit_cell_m, "m", "plan cell of the revisit test of the void volume");
    v.Field("revisit_sections", revisit_sections, "", "sections after which a cell counts as revisited");
    v.Field("cloud_spacing_m", cloud_spacing_m, "m", "travel between scans kept in the point cloud");
  }
  bool IsValid(std::string* why) const;
};

struct MappingParams {
  VoxelMapParams voxels;
  SectionMeshParams mesh;
  ProductParams products;

  template <class V>
  void VisitFields(V& v) {
    v.Group("voxels", voxels, "the voxel map");
    v.Group("mesh", mesh, "the cross-section mesh");
    v.Group("products", products, "volume, profiles, cloud");
  }
  bool IsValid(std::string* why) const;
};

}  // namespace adit::mapping
