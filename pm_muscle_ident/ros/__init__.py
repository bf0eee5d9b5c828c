"""The identification's ROS wiring: ``ident_recorder``, the closed-loop recorder, the valve driver.

The valve driver is the one of ``pm-muscle step``.
"""
