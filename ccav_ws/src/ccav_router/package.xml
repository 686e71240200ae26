<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ccav_router</name>
  <version>0.1.0</version>
  <description>CCAV router node: communication-constrained routes (two-layer scheme and baselines) over GetRoute.</description>
  <maintainer email="ccav-team@example.com">CCAV team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>ccav_msgs</exec_depend>
  <exec_depend>ccav_core</exec_depend>
  <exec_depend>ccav_ros</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
