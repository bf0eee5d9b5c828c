"""The ROS plumbing every node shares, and the ``simulator`` node.

Topic names and QoS, the parameter tables, the node runner, the diagnostics keys and the
messages published as patched bytes.
"""
