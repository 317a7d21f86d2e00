add_library(adit_core STATIC
  core.cc
  command_odometry.cc
  core_params.cc
  odometry_tracker.cc
  start_homing.cc
)
target_link_libraries(adit_core PUBLIC adit_base adit_io adit_control adit_mission adit_nav adit_slam)
