adit_add_test(control_test
  command_limits_test.cc
  gap_follower_test.cc
  route_follower_test.cc
  safety_reflex_test.cc
  scan_points_test.cc
  wall_centring_test.cc
  LIBS adit_control)
