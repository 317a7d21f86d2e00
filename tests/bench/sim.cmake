# Simulator benchmarks (included from tests/bench/CMakeLists.txt; paths are relative to
# this file so it works from any including directory).
add_executable(sim_bench ${CMAKE_CURRENT_LIST_DIR}/sim_bench.cc)
target_link_libraries(sim_bench PRIVATE adit_sim benchmark::benchmark)
target_compile_definitions(sim_bench PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
