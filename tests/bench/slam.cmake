# Pose graph benchmark: adit's Levenberg-Marquardt against Ceres on SE-Sync's 2-D graphs
# (included from the top-level CMakeLists.txt; paths relative to this file). Ceres is a
# benchmark-only comparison, never a dependency of the library: without it (Debian's
# libceres-dev) the benchmark is not built at all.
find_package(Ceres QUIET)
if(Ceres_FOUND)
  add_executable(slam_bench ${CMAKE_CURRENT_LIST_DIR}/slam_bench.cc)
  target_link_libraries(slam_bench PRIVATE adit_slam Ceres::ceres benchmark::benchmark)
  target_compile_definitions(slam_bench PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "Ceres not found: slam_bench (adit vs Ceres) is not built")
endif()

# Robustness to false loop closures (Vertigo protocol on Manhattan): an evaluation run by
# hand, not a Google benchmark; figures in docs/results.md.
add_executable(robust_eval ${CMAKE_CURRENT_LIST_DIR}/robust_eval.cc)
target_link_libraries(robust_eval PRIVATE adit_slam adit_sim)
target_compile_definitions(robust_eval PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
