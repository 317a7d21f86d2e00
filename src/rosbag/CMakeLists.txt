# adit_rosbag: filled in by its layer's work
