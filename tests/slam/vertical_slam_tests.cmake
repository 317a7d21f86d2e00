# Vertical SLAM tests (src/slam/vertical_slam.cmake), on scans the simulator casts in worlds
# built in code (vertical_slam_sim.h). Included after tests/CMakeLists.txt has defined
# adit_add_test; paths are relative to this file.
adit_add_test(vertical_slam_test
  ${CMAKE_CURRENT_LIST_DIR}/vertical_slam_test.cc
  LIBS adit_vertical_slam adit_sim)
# Vertical SLAM over a log and its wiring into `adit map` (runs the adit binary on a simulated
# ramp log written to the temporary folder).
if(TARGET adit)
  adit_add_test(vertical_slam_track_test
    ${CMAKE_CURRENT_LIST_DIR}/vertical_slam_track_test.cc
    LIBS adit_vertical_slam adit_io adit_sim)
  add_dependencies(vertical_slam_track_test adit)
  target_compile_definitions(vertical_slam_track_test PRIVATE ADIT_BINARY="$<TARGET_FILE:adit>")
endif()
