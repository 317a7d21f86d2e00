# adit_terrain: grids and the 2.5-D terrain map built from a tilt sweep's 3-D points
# (docs/navigation.md).
add_library(adit_terrain STATIC
  terrain_map.cc
)
target_link_libraries(adit_terrain PUBLIC adit_base)
