# libFuzzer targets (docs/fuzzing.md). Built only with -DADIT_FUZZ=ON and clang++.
# Each target asserts invariants, not just "no crash"; corpora live in fuzz/corpus/<name>/.
function(adit_add_fuzzer name)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cc)
    add_executable(${name}_fuzz ${name}_fuzz.cc)
    target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

adit_add_fuzzer(frame_log adit_io)
adit_add_fuzzer(carmen adit_import)
adit_add_fuzzer(params adit_core)
adit_add_fuzzer(core adit_core)
adit_add_fuzzer(g2o adit_slam)
if(TARGET adit_run)
  adit_add_fuzzer(scenario adit_run)
endif()
