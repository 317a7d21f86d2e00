# Scan matcher tests (src/slam/scan_matching.cmake). Included after tests/CMakeLists.txt has
# defined adit_add_test; paths are relative to this file:
#   include(${PROJECT_SOURCE_DIR}/tests/slam/scan_matching_tests.cmake)
adit_add_test(scan_matcher_test
  ${CMAKE_CURRENT_LIST_DIR}/scan_matcher_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/scan_matcher_failure_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/scan_matcher_log_test.cc
  LIBS adit_scan_matching ZLIB::ZLIB)
