adit_add_test(mapping_test
  tunnel_scans.cc
  voxel_map_test.cc
  section_mesh_test.cc
  void_volume_test.cc
  plan_void_test.cc
  ply_test.cc
  volumetric_map_test.cc
  LIBS adit_mapping)
