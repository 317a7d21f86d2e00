adit_add_test(mission_test
  state_chart_test.cc
  supervisor_laser_scan_exit_test.cc
  supervisor_test.cc
  LIBS adit_mission)
