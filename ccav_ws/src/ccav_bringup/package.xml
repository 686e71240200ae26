<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ccav_bringup</name>
  <version>0.1.0</version>
  <description>CCAV bring-up: launcher, component container, MCAP recorder, the ccav CLI, parameter files and scenarios.</description>
  <maintainer email="ccav-team@example.com">CCAV team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>ccav_msgs</exec_depend>
  <exec_depend>action_msgs</exec_depend>  <!-- the web view: /ccav/track_route status -->
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>ccav_core</exec_depend>
  <exec_depend>ccav_ros</exec_depend>
  <exec_depend>ccav_ratemap</exec_depend>
  <exec_depend>ccav_router</exec_depend>
  <exec_depend>ccav_cell_controller</exec_depend>
  <exec_depend>ccav_sim</exec_depend>
  <exec_depend>ccav_sumo</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-mcap-ros2-support-pip</exec_depend>  <!-- older recordings' layouts -->
  <exec_depend>python3-tornado</exec_depend>  <!-- the web view's HTTP + WebSocket server -->
  <exec_depend>python3-foxglove-sdk-pip</exec_depend>  <!-- the live Foxglove WebSocket server -->
  <exec_depend>python3-pytest</exec_depend>  <!-- ccav test -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-rosbags-pip</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
