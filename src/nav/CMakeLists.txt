# adit_nav: from a stationary tilt sweep to a path, and along it -- the sweep's cloud in the
# odometry frame, the corridor direction, the plan cycle (terrain map, C-space, A*) and the
# PD path follower (docs/navigation.md, "In the loop").
add_library(adit_nav STATIC
  corridor_direction.cc
  cheapest_lane.cc
  navigator.cc
  path_follower.cc
  path_smoothing.cc
  sweep_cloud.cc
)
target_link_libraries(adit_nav PUBLIC adit_base adit_terrain adit_plan adit_control Eigen3::Eigen)
