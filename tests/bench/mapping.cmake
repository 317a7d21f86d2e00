# Volumetric map (issue 6), included from tests/CMakeLists.txt under ADIT_BENCH; paths are
# relative to this file. mapping_bench: the map update per scan (Google Benchmark);
# mapping_eval: the figures against the simulator's ground truth (docs/mapping.md).
if(TARGET adit_mapping)
  add_executable(mapping_bench ${CMAKE_CURRENT_LIST_DIR}/mapping_bench.cc)
  target_link_libraries(mapping_bench PRIVATE adit_mapping adit_sim benchmark::benchmark)
  if(TARGET adit_run)
    add_executable(mapping_eval ${CMAKE_CURRENT_LIST_DIR}/mapping_eval.cc)
    target_link_libraries(mapping_eval PRIVATE adit_mapping adit_run adit_sim adit_io)
  endif()
endif()
