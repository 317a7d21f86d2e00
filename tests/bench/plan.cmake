# Plan cycle benchmark, issue 5 (included from tests/CMakeLists.txt; paths relative to this
# file): terrain map + C-space + A* on a synthetic 20 x 20 m corridor sweep.
add_executable(plan_bench ${CMAKE_CURRENT_LIST_DIR}/plan_bench.cc)
target_link_libraries(plan_bench PRIVATE adit_plan benchmark::benchmark)
# Homing's match near the start (issue 5): core/start_homing.h.
add_executable(homing_bench ${CMAKE_CURRENT_LIST_DIR}/homing_bench.cc)
target_link_libraries(homing_bench PRIVATE adit_core benchmark::benchmark)
target_include_directories(homing_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR}/..)
