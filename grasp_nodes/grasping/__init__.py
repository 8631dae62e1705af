"""Analytic grasp checks: meshes, FCL collision, finger contacts, wrench-space quality and
antipodal sampling. Pure numpy/scipy/fcl (no ROS). Pose convention: grasp_nodes.gripper."""
