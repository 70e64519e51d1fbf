<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>mi_control</name>
  <version>0.1.0</version>
  <description>
    Mixed-Initiative control: the expert planner, the autonomous navigator, the threshold and (intent-aware) Mamdani fuzzy MI controllers and the control mixer that decides who drives.
  </description>
  <maintainer email="maintainers@users.noreply.sharedcontrolteleoperation.example">Shared-control maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>teleop_common</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- rosdep has no key for pyfuzzylite: scripts/setup.sh installs them from the
       workspace's requirements.txt (pinned). -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
