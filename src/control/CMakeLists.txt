# adit_control: turns what the mission wants into a safe actuator command -- the temporary
# explore and retract behaviours, command limits, and the safety reflex that has the last word.
add_library(adit_control STATIC
  command_limits.cc
  gap_follower.cc
  route_follower.cc
  safety_reflex.cc
  scan_points.cc
  wall_centring.cc
)
target_link_libraries(adit_control PUBLIC adit_base Eigen3::Eigen)
