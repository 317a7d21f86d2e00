# The `adit` command line: the only layer with clocks (progress, wall-clock speed on the
# terminal), files and printing.
find_package(CLI11 REQUIRED)
add_executable(adit
  import_command.cc
  log_commands.cc
  main.cc
  optimize_command.cc
  params_command.cc
  params_file.cc
  replay_command.cc
)
target_link_libraries(adit PRIVATE adit_core adit_import adit_io adit_slam CLI11::CLI11)
if(ADIT_ROSBAG)
  target_link_libraries(adit PRIVATE adit_rosbag)
  target_compile_definitions(adit PRIVATE ADIT_HAVE_ROSBAG)
endif()
