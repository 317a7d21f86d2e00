# Vertical SLAM (src/slam/vertical_slam.cmake): the per-scan update benchmark and the
# elevation evaluation over a simulated 300 m, 5 % grade (run by hand; figures in
# docs/vertical-slam.md). Paths are relative to this file.
find_package(benchmark REQUIRED)
add_executable(vertical_slam_bench ${CMAKE_CURRENT_LIST_DIR}/vertical_slam_bench.cc)
target_include_directories(vertical_slam_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../slam)
target_link_libraries(vertical_slam_bench PRIVATE adit_vertical_slam adit_sim benchmark::benchmark)

add_executable(vertical_slam_eval ${CMAKE_CURRENT_LIST_DIR}/vertical_slam_eval.cc)
target_include_directories(vertical_slam_eval PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../slam)
target_link_libraries(vertical_slam_eval PRIVATE adit_vertical_slam adit_slam adit_sim)
