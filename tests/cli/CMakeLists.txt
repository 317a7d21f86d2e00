# The command line's exit codes and messages, end to end (cli_test.sh). It imports a
# fixture bag, so it needs the ROS bag reader.
if(ADIT_ROSBAG)
  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:adit> ${PROJECT_SOURCE_DIR})
endif()
