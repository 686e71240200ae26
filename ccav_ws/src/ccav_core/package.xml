<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ccav_core</name>
  <version>0.1.0</version>
  <description>CCAV functional core: road networks, radio model, gamma-rate cells, routing, CCTC (Lemmas 1 and 2), metrics. Plain Python, no ROS imports.</description>
  <maintainer email="ccav-team@example.com">CCAV team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-networkx</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-cryptography</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-dask-distributed-pip</exec_depend>
  <exec_depend>python3-sumolib-pip</exec_depend>
  <exec_depend>python3-eclipse-sumo-pip</exec_depend>
  <exec_depend>python3-libsumo-pip</exec_depend>
  <exec_depend>python3-traci-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
