"""Nonlinear pneumatic-muscle plant (pure core) and its ROS 2 simulator node."""
