# adit_rosbag: the ROS 1 bag importer, and the only folder that sees ROS.
#
# The reader itself parses the bag format and the three message types it needs by hand
# (bag_format.cc, ros_messages.cc) and needs only libbz2 and ROS's roslz4 for compressed
# chunks: librosbag_storage crashes (SIGSEGV) on bags with a damaged index, see
# docs/import.md. librosbag-storage-dev is still used to *write* bags (tools/cut_bag, the
# tests) and as the oracle the tests compare the reader with. Debian's package is not a
# CMake package one can simply link: its headers include pluginlib/, class_loader/,
# rcpputils/, rcutils/ and ament_index_cpp/ headers as top-level names, so each of those
# folders of the system include directory goes on the include path, and a user links the
# ROS libraries below itself. The interface target adit_ros carries all of that.
find_path(ADIT_ROSBAG_INCLUDE_DIR rosbag/bag.h REQUIRED)
set(adit_ros_include_dirs ${ADIT_ROSBAG_INCLUDE_DIR})
foreach(dir pluginlib class_loader rcpputils rcutils ament_index_cpp)
  list(APPEND adit_ros_include_dirs ${ADIT_ROSBAG_INCLUDE_DIR}/${dir})
endforeach()
set(adit_ros_libraries)
foreach(lib rosbag_storage roscpp_serialization rostime roslz4 console_bridge cpp_common)
  find_library(ADIT_ROS_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND adit_ros_libraries ${ADIT_ROS_${lib}_LIBRARY})
endforeach()

# SYSTEM: warnings inside ROS headers are not ours to fix.
add_library(adit_ros INTERFACE)
target_include_directories(adit_ros SYSTEM INTERFACE ${adit_ros_include_dirs})
target_link_libraries(adit_ros INTERFACE ${adit_ros_libraries} BZip2::BZip2)

add_library(adit_rosbag STATIC
  bag_convert.cc
  bag_format.cc
  bag_reader.cc
  ros_messages.cc
)
target_link_libraries(adit_rosbag PUBLIC adit_import PRIVATE ${ADIT_ROS_roslz4_LIBRARY} BZip2::BZip2 Eigen3::Eigen)
