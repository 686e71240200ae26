<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ccav_sumo</name>
  <version>0.1.0</version>
  <description>CCAV SUMO co-simulation: the simulated fleet's trips driven by SUMO (libsumo, or sumo-gui over TraCI) in lock step, among SUMO background traffic; same reports, AV states and trip results as ccav_sim.</description>
  <maintainer email="ccav-team@example.com">CCAV team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>ccav_msgs</exec_depend>
  <exec_depend>ccav_core</exec_depend>
  <exec_depend>ccav_ros</exec_depend>
  <exec_depend>ccav_sim</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-eclipse-sumo-pip</exec_depend>
  <exec_depend>python3-libsumo-pip</exec_depend>
  <exec_depend>python3-traci-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
