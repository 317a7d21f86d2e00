# adit: autonomy and mapping core for robots that explore and map underground mines.
# One static library per folder of src/, so the layering of docs/architecture.md is
# enforced by the linker: a layer can only call what it links.
cmake_minimum_required(VERSION 3.25)
project(adit LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ADIT_ROSBAG "Build the ROS 1 bag reader (needs librosbag-storage-dev)" ON)
option(ADIT_TESTS "Build the tests" ON)
option(ADIT_BENCH "Build the benchmarks in tests/bench" ON)
option(ADIT_FUZZ "Build libFuzzer targets (clang only; instruments everything)" OFF)

# Determinism (docs/determinism.md): no fused multiply-add contraction on any compiler
# (clang 14 contracts by default, g++ does on FMA targets), no fast-math, no -march=native.
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra -Wno-unused-parameter)

if(ADIT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)

include_directories(${PROJECT_SOURCE_DIR}/src)

add_subdirectory(src/base)
add_subdirectory(src/io)
add_subdirectory(src/import)
if(ADIT_ROSBAG)
  add_subdirectory(src/rosbag)
endif()
add_subdirectory(src/slam)
add_subdirectory(src/terrain)
add_subdirectory(src/plan)
include(src/slam/scan_matching.cmake)  # adit_scan_matching: its own library, see the file
# Issue 4/6 parts with their own library file (see each file).
include(src/slam/data_association.cmake OPTIONAL)
include(src/slam/vertical_slam.cmake OPTIONAL)
add_subdirectory(src/control)
add_subdirectory(src/mission)
add_subdirectory(src/nav)
add_subdirectory(src/core)
add_subdirectory(src/sim)
add_subdirectory(src/run)
# 3-D maps and pictures (issue 6): volumetric map and mesh, then the raster and OSMesa views.
foreach(dir mapping render)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${dir}/CMakeLists.txt)
    add_subdirectory(src/${dir})
  endif()
endforeach()
add_subdirectory(src/cli)

if(ADIT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ADIT_FUZZ)
  add_subdirectory(fuzz)
endif()
if(ADIT_ROSBAG AND EXISTS ${PROJECT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()
