<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>teleop_common</name>
  <version>0.1.0</version>
  <description>
    The ground floor of the shared-control workspace, without the simulator: the ROS interface contract (every topic's type and QoS), node runner, parameter declaration, config lookup, ROS and numpy conversions, the scenario schema and loader, map I/O, the planning grid and geodesic distance fields, and the robot's geometry. Installs the workspace's config/.
  </description>
  <maintainer email="maintainers@users.noreply.sharedcontrolteleoperation.example">Shared-control maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-pydantic</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- rosdep has no key for scikit-fmm: scripts/setup.sh installs them from the
       workspace's requirements.txt (pinned). -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
