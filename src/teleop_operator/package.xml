<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>teleop_operator</name>
  <version>0.1.0</version>
  <description>
    Operator tools: the simulated operator (drives like a person, publishes its true goal for evaluation) keyboard teleoperation in a terminal, and the operator console: a web page (camera, map, belief, LOA, clicks, hold-to-drive) served by a node.
  </description>
  <maintainer email="maintainers@users.noreply.sharedcontrolteleoperation.example">Shared-control maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>teleop_common</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-aiohttp</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <!-- The console's benchmark (bench_console) and browser tests: Debian's chromium driven
       by Playwright for Python (PyPI playwright, installed from requirements.txt). -->
  <exec_depend>chromium</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
