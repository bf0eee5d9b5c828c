<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pm_muscle</name>
  <version>0.1.0</version>
  <description>
    Pneumatic muscle actuator: nonlinear simulator, PRBS identification, H-infinity
    loop-shaping and PID control, after the paper in Trans. CSME 37(3), 2013.
  </description>
  <maintainer email="pm_muscle@example.com">pm_muscle developers</maintainer>
  <license>Apache-2.0</license>

  <!-- two C extensions: the plant core's steps (pm_muscle_sim/model/_plant_steps.c) and the
       fits' filter (pm_muscle_ident/core/_linear_filter.c) -->
  <build_depend>python3-dev</build_depend>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <!-- python-control, slycot and rosbags have no rosdep keys: pip install them
       (see requirements.txt and the README). -->

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
