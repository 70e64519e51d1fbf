<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>sim_bridge</name>
  <version>0.1.0</version>
  <description>
    PyBullet simulator of a Husky-style skid-steer robot for shared-control teleoperation research: publishes laser, pose, odometry, camera, map and simulated clock over DDS, loads worlds from scenario files or ROS map YAML files, and injects sensor degradation. Nothing else in the workspace depends on it.
  </description>
  <maintainer email="maintainers@users.noreply.sharedcontrolteleoperation.example">Shared-control maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>teleop_common</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-pybullet-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
