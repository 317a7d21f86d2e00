# 3-D view benchmarks, issue 6 (included from tests/CMakeLists.txt; paths relative to this
# file): an OSMesa view of 1 M points at 1920 x 1080 (goal <= 2 s) and of a mesh.
add_executable(render_bench ${CMAKE_CURRENT_LIST_DIR}/render_bench.cc)
target_link_libraries(render_bench PRIVATE adit_render benchmark::benchmark)
