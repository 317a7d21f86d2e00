# Scan matcher benchmark on the Intel Research Lab CARMEN log (../shared/data). Paths are
# relative to this file:
#   include(${PROJECT_SOURCE_DIR}/tests/bench/scan_matching.cmake)
find_package(benchmark REQUIRED)
find_package(ZLIB REQUIRED)
add_executable(scan_matcher_bench ${CMAKE_CURRENT_LIST_DIR}/scan_matcher_bench.cc)
target_link_libraries(scan_matcher_bench PRIVATE adit_scan_matching benchmark::benchmark ZLIB::ZLIB)
target_compile_definitions(scan_matcher_bench PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
