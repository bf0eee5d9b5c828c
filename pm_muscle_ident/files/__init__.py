"""The identification's files (no ROS): models and case files, rosbag2 bags and their records."""
