# adit_plan: footprint kernels, the C-space (x, y, theta) and A* with a growing goal region
# (docs/navigation.md).
add_library(adit_plan STATIC
  astar.cc
  cspace.cc
  footprint_kernel.cc
)
target_link_libraries(adit_plan PUBLIC adit_terrain adit_base)
