"""What a run through the nodes needs: an isolated ROS domain, node processes, RosSession."""
