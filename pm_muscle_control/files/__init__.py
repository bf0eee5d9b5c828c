"""The controller file and the YAML reading shared by the package's files (no ROS)."""
