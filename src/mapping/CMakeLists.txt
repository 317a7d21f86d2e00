# adit_mapping (issue 6): the volumetric map -- voxels with ordered keys, the cross-section
# mesh, the void volume, profiles, and PLY/CSV products (docs/mapping.md). Eigen only: no
# new dependency.
add_library(adit_mapping STATIC
  cross_section.cc
  plan_void.cc
  mapping_params.cc
  ply.cc
  products.cc
  section_mesh.cc
  void_volume.cc
  volumetric_map.cc
  voxel_map.cc
)
target_link_libraries(adit_mapping PUBLIC adit_base adit_io Eigen3::Eigen)
