# Developer tools. The top-level CMakeLists.txt adds this folder only with ADIT_ROSBAG,
# because cut_bag needs ROS (the adit_ros interface target of src/rosbag/).
add_executable(cut_bag cut_bag.cc)
target_link_libraries(cut_bag PRIVATE adit_ros)
