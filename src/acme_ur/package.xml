<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>acme_ur</name>
  <version>0.1.0</version>
  <description>ACME next to a Universal Robots cobot: a mock UR with ur_robot_driver's interface names and types, and the acme-ur-cell example (the UR places, ACME drills, the UR lifts).</description>
  <maintainer email="maintainers@acme-cell.example.org">ACME cell maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>acme_msgs</exec_depend>
  <exec_depend>acme_common</exec_depend>
  <exec_depend>acme_sequencer</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>ur_msgs</exec_depend>
  <exec_depend>ur_dashboard_msgs</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
