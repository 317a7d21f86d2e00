adit_add_test(core_test
  core_test.cc
  core_params_test.cc
  command_odometry_test.cc
  start_homing_test.cc
  LIBS adit_core)
