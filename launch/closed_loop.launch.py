"""The simulator and a controller in closed loop, in real time, with one parameters file.

    ros2 launch pm_muscle closed_loop.launch.py
    ros2 launch pm_muscle closed_loop.launch.py params_file:=/path/to/my_params.yaml

The default parameters file, ``share/pm_muscle/config/closed_loop.yaml``, runs the paper's H∞
law on a 20 ± 5 mm square wave at 4 kg and 5 bar; change ``law`` there to ``pid`` or to a
controller file written by ``pm-muscle design``.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    """Return the launch description: simulator and controller nodes."""
    default_params = os.path.join(get_package_share_directory('pm_muscle'), 'config',
                                  'closed_loop.yaml')
    params_file = LaunchConfiguration('params_file')
    namespace = LaunchConfiguration('namespace')
    return LaunchDescription([
        DeclareLaunchArgument('params_file', default_value=default_params,
                              description='parameters of pm_muscle_sim and '
                                          'pm_muscle_controller'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of both nodes (several muscles)'),
        Node(package='pm_muscle', executable='simulator', name='pm_muscle_sim',
             namespace=namespace, parameters=[params_file], output='screen'),
        Node(package='pm_muscle', executable='controller', name='pm_muscle_controller',
             namespace=namespace, parameters=[params_file], output='screen'),
    ])
