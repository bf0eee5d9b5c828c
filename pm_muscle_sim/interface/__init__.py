"""The interface contract without ROS: the topic names, the joint name and header stamps."""
