# Vertical SLAM tests (src/slam/vertical_slam.cmake), on scans the simulator casts in worlds
# built in code (vertical_slam_sim.h). Included after tests/CMakeLists.txt has defined
# adit_add_test; paths are relative to this file.
adit_add_test(vertical_slam_test
  ${CMAKE_CURRENT_LIST_DIR}/vertical_slam_test.cc
  LIBS adit_vertical_slam adit_sim)
