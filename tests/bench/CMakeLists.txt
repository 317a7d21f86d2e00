# Benchmarks (Google Benchmark), built with ADIT_BENCH. Run them from a Release build;
# docs/benchmarks.md gives the commands, the machine and the figures. They may read
# ../shared/data (next to the repository) and skip with a message where it is absent.
find_package(benchmark REQUIRED)

# Import and frame-log read (issue 2): needs the bag reader.
if(ADIT_ROSBAG)
  add_executable(import_bench import_bench.cc)
  target_link_libraries(import_bench PRIVATE adit_rosbag adit_import adit_io benchmark::benchmark_main)
  target_compile_definitions(import_bench PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
