# adit_vertical_slam: height and pitch from the vertical laser, combined with the horizontal
# 2-D estimate into (x, y, z, yaw, pitch), and the filters by which each laser cleans the
# other's scans (docs/vertical-slam.md). Needs only the scan matcher and Eigen, so the core
# can use it without CHOLMOD. Paths are relative to this file:
#   include(${PROJECT_SOURCE_DIR}/src/slam/vertical_slam.cmake)
add_library(adit_vertical_slam STATIC
  ${CMAKE_CURRENT_LIST_DIR}/vertical_slam.cc
  ${CMAKE_CURRENT_LIST_DIR}/vertical_slam_filters.cc
  ${CMAKE_CURRENT_LIST_DIR}/vertical_plane_matcher.cc
  ${CMAKE_CURRENT_LIST_DIR}/vertical_slam_track.cc
)
# adit_io for StampedPose (io/map_writers.h), the 2-D trajectory vertical_slam_track.h takes.
target_link_libraries(adit_vertical_slam PUBLIC adit_scan_matching adit_io adit_base Eigen3::Eigen)
