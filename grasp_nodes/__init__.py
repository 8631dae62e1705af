"""grasp_nodes: open-vocabulary, part-constrained grasping for a dual-arm ROS 2 cell.

Core modules (everything outside ``grasp_nodes.nodes`` and ``grasp_nodes.conversions``)
never import rclpy or any *_msgs package.
"""

__version__ = "0.1.0"
