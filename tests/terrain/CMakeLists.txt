adit_add_test(terrain_test
  terrain_map_test.cc
  LIBS adit_terrain)
