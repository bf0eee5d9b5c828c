"""The interface contract's topic names (relative) and the one joint of ``muscle_state``.

Shared by the nodes (:mod:`pm_muscle_sim.ros.topics`) and the bags
(:mod:`pm_muscle_ident.files.bags`); a module of its own, so that a node does not load the
bag library (rosbags, a quarter of a second) to know its topics' names.
"""

VALVE_VOLTAGE = 'valve_voltage'
MUSCLE_STATE = 'muscle_state'
MUSCLE_PRESSURE = 'muscle_pressure'
TRACKED_REFERENCE = 'tracked_reference'
EXTERNAL_FORCE = 'external_force'
LOAD_MASS = 'load_mass'
JOINT_NAME = 'pm_muscle'
