# Tests mirror src/: tests/<layer>/<name>_test.cc. One Catch2 binary per layer, so a
# layer's tests link only what that layer may use.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(adit_catch_main STATIC catch_main.cc)
target_link_libraries(adit_catch_main PUBLIC Catch2::Catch2)
target_compile_definitions(adit_catch_main PUBLIC ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# tests/support/: helpers shared by tests and benchmarks ("support/segment_scan.h").
target_include_directories(adit_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# adit_add_test(NAME sources... LIBS libs...)
function(adit_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE adit_catch_main ${ARG_LIBS})
  catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TEST_PREFIX "${name}:")
endfunction()

foreach(layer base io import rosbag slam terrain plan control nav mission core sim run mapping render cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    # A layer's tests build only when its library does (rosbag is optional).
    if(NOT layer STREQUAL "cli" AND NOT TARGET adit_${layer})
      continue()
    endif()
    add_subdirectory(${layer})
  endif()
endforeach()

include(slam/scan_matching_tests.cmake)
include(slam/data_association_tests.cmake OPTIONAL)
include(slam/vertical_slam_tests.cmake OPTIONAL)

# Benchmarks are built (so they keep compiling) but never run as tests: they are run by
# hand and their figures go to docs/benchmarks.md.
if(ADIT_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
  foreach(part sim scan_matching slam plan)
    include(bench/${part}.cmake)
  endforeach()
  foreach(part data_association vertical_slam mapping render)
    include(bench/${part}.cmake OPTIONAL)
  endforeach()
endif()

# The golden harness (ci/golden.sh): every case in fixtures/ against golden/, byte for byte.
if(ADIT_ROSBAG)
  add_test(NAME golden COMMAND bash ${PROJECT_SOURCE_DIR}/ci/golden.sh $<TARGET_FILE:adit>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # At -O0 a closed-loop scenario with the planner takes ~45 s a run, twice: the whole
  # catalogue would be ~20 min of CI. The Release builds (g++ and clang++) pin every
  # scenario's bytes; Debug shows -O0 agrees on the real logs and two planner scenarios.
  if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    set_tests_properties(golden PROPERTIES ENVIRONMENT
      "GOLDEN_SKIP=mathies bruceton dead_end flooded_dip gas_pocket laser_dropout no_odometry rails roof_fall")
  endif()
endif()
