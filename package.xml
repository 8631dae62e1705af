<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>grasp_nodes</name>
  <version>0.1.0</version>
  <description>Open-vocabulary, part-constrained grasping for a dual-arm ROS 2 cell: instruction parsing, part grounding, part-guided SE(3) grasp diffusion, dual-arm pair selection and Baxter IK.</description>
  <maintainer email="grasp-nodes@example.com">grasp_nodes maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>grasp_msgs</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
