adit_add_test(nav_test
  cheapest_lane_test.cc
  corridor_direction_test.cc
  navigator_test.cc
  path_follower_test.cc
  path_smoothing_test.cc
  sweep_cloud_test.cc
  LIBS adit_nav)
