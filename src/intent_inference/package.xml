<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>intent_inference</name>
  <version>0.1.0</version>
  <description>
    Operator-intent inference: a recursive Bayesian filter over the known goals from angle, geodesic path-length progress and click observations (profiles progress, boir, thesis), with the intent_filter node.
  </description>
  <maintainer email="maintainers@users.noreply.sharedcontrolteleoperation.example">Shared-control maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>teleop_common</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
