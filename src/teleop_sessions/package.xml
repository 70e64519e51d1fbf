<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>teleop_sessions</name>
  <version>0.1.0</version>
  <description>
    Sessions: the session recorder (crash-safe rosbag2 MCAP bags), bag reading and repair, replay over DDS, offline evaluation of intent filter and MI variants on recorded inputs, metrics, plots and the reproduction of the thesis experiment tables. Uses the ROS-free cores of intent_inference and mi_control.
  </description>
  <maintainer email="maintainers@users.noreply.sharedcontrolteleoperation.example">Shared-control maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>teleop_common</exec_depend>
  <exec_depend>intent_inference</exec_depend>
  <exec_depend>mi_control</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- rosdep has no key for mcap, rosbags, pyfuzzylite (bench_mi compares against it):
       scripts/setup.sh installs them from the
       workspace's requirements.txt (pinned). -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
