"""ros2 launch grasp_nodes grasp_nodes.launch.py  — the graph of grasp_nodes.bringup.GRAPH on a
full ROS 2 install, with the same parameters file (config/cell.yaml)."""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from grasp_nodes.bringup import GRAPH


def generate_launch_description():
    share = get_package_share_directory("grasp_nodes")
    params = LaunchConfiguration("params_file")
    nodes = [Node(package="grasp_nodes", executable=exe, namespace=ns or None, parameters=[params],
                  output="screen") for exe, ns in GRAPH]
    return LaunchDescription([
        DeclareLaunchArgument("params_file", default_value=os.path.join(share, "config", "cell.yaml")),
        *nodes,
    ])
