# adit_scan_matching: the 2-D scan matcher of src/slam (scan_matcher.h and its helpers),
# a library of its own so it builds apart from the pose graph. Paths are relative to this
# file, so it can be included from any directory:
#   include(${PROJECT_SOURCE_DIR}/src/slam/scan_matching.cmake)
add_library(adit_scan_matching STATIC
  ${CMAKE_CURRENT_LIST_DIR}/correlative_search.cc
  ${CMAKE_CURRENT_LIST_DIR}/point_cloud2.cc
  ${CMAKE_CURRENT_LIST_DIR}/point_kdtree.cc
  ${CMAKE_CURRENT_LIST_DIR}/scan_matcher.cc
)
target_link_libraries(adit_scan_matching PUBLIC adit_base Eigen3::Eigen)
