# The `adit` command line: the only layer with clocks (progress, wall-clock speed on the
# terminal), files and printing.
find_package(CLI11 REQUIRED)
add_executable(adit
  eval_command.cc
  import_command.cc
  log_commands.cc
  main.cc
  map_command.cc
  optimize_command.cc
  params_command.cc
  params_file.cc
  replay_command.cc
)
target_link_libraries(adit PRIVATE adit_core adit_import adit_io adit_slam CLI11::CLI11)
# `adit run` and `adit certify` need the closed loop (src/run), once the top level adds it.
if(TARGET adit_run)
  find_package(Threads REQUIRED)  # `adit certify --jobs`: runs on threads (the core never uses them)
  target_sources(adit PRIVATE certify_command.cc run_command.cc)
  target_link_libraries(adit PRIVATE adit_run Threads::Threads)
  target_compile_definitions(adit PRIVATE ADIT_HAVE_RUN)
endif()
# The commit goes into the reproduction line `adit run` prints (never into its output files,
# so golden files do not change with every commit). Read at configure time.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE ADIT_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE adit_git_result)
if(NOT adit_git_result EQUAL 0 OR ADIT_GIT_COMMIT STREQUAL "")
  set(ADIT_GIT_COMMIT unknown)
endif()
set_source_files_properties(run_command.cc PROPERTIES COMPILE_DEFINITIONS ADIT_GIT_COMMIT="${ADIT_GIT_COMMIT}")
# `adit render` (issue 6) once src/render exists; render_command.cc declares it.
if(TARGET adit_render AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render_command.cc)
  target_sources(adit PRIVATE render_command.cc)
  target_link_libraries(adit PRIVATE adit_render)
  target_compile_definitions(adit PRIVATE ADIT_HAVE_RENDER)
endif()
if(TARGET adit_mapping)
  target_link_libraries(adit PRIVATE adit_mapping)
  target_compile_definitions(adit PRIVATE ADIT_HAVE_MAPPING)
endif()
# `adit map` places the 3-D products with vertical SLAM's pose when the log has a vertical laser.
if(TARGET adit_vertical_slam)
  target_link_libraries(adit PRIVATE adit_vertical_slam)
  target_compile_definitions(adit PRIVATE ADIT_HAVE_VERTICAL_SLAM)
endif()
if(ADIT_ROSBAG)
  target_link_libraries(adit PRIVATE adit_rosbag)
  target_compile_definitions(adit PRIVATE ADIT_HAVE_ROSBAG)
endif()
