# The bag tests build messages and write small bags with librosbag_storage, and compare the
# reader with it, so they see ROS too (adit_ros, from src/rosbag/CMakeLists.txt).
adit_add_test(rosbag_test
  bag_convert_test.cc
  bag_fixture_test.cc
  bag_format_test.cc
  bag_reader_test.cc
  ros_messages_test.cc
  LIBS adit_rosbag adit_ros)
