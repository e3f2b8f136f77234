<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>acme_sequencer</name>
  <version>0.1.0</version>
  <description>Drilling-sequence action server of ACME, poses files, hole journal and the drill command.</description>
  <maintainer email="maintainers@acme-cell.example.org">ACME cell maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>acme_recorder</exec_depend>
  <exec_depend>acme_avc</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>acme_msgs</exec_depend>
  <exec_depend>acme_common</exec_depend>
  <exec_depend>acme_kinematics</exec_depend>
  <exec_depend>acme_hw_bridge</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>acme_description</exec_depend>
  <exec_depend>unique_identifier_msgs</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <!-- acme_hmi (the panel acme-cell starts on request) is not declared: it depends on this package. -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
